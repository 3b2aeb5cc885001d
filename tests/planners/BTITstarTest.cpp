// BTIT* through OMPL on the kinodynamic adapter: on a fixed sample set it matches Dijkstra on
// the same graph; within a batch budget it solves the wall-gap problem with every component
// setting, and its solutions pass an independent re-check; bad parameters are refused.
#include <gtest/gtest.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

#include "algorithms/PlanningRun.h"
#include "algorithms/Problem.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/BTITstar.h"
#include "algorithms/planners/GraphStrategies.h"
#include "algorithms/planners/PlannerCommon.h"
#include "common/Error.h"
#include "common/Text.h"
#include "tests/algorithms/TestSupport.h"
#include "tests/planners/PlannerTestSupport.h"

namespace btit::planners {
namespace {

namespace ob = ompl::base;
using algorithms::kinodynamic::AdapterOptions;
using algorithms::kinodynamic::KinodynamicSetup;

using testing::kDetourDi;
using testing::kLabDir;
using testing::kWalledGoal;
using testing::kWallGapDi;
using testing::kWallGapLq;

std::shared_ptr<BTITstar> makeBtit(const KinodynamicSetup& setup,
                                   const std::map<std::string, std::string>& params) {
  return testing::makeSetUp<BTITstar>(setup, params);
}

// The roots of BTIT*'s graph (start 0, goal 1): the oracles join them directly, as BTIT*
// searches the direct start-goal edge before its first batch.
bool isRoot(std::size_t i) {
  return i < 2;
}

// The directed optimum from start (0) to goal (1): steering costs and the motion validator.
double dijkstraOnPlannerGraph(const BTITstar& planner, const ob::SpaceInformationPtr& si,
                              const ob::OptimizationObjectivePtr& objective) {
  return testing::directedOptimum(planner, isRoot, si, objective);
}

struct OracleCase {
  std::string problem;
  unsigned int samples;
  std::uint32_t seed;
  bool solvable;  // whether this sample set connects start and goal (Dijkstra's verdict)
};

void PrintTo(const OracleCase& c, std::ostream* out) {
  *out << c.problem << " with " << c.samples << " samples, seed " << c.seed;
}

class BTITstarOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(BTITstarOracle, SoundPoliciesEqualDijkstraAndTheOthersAreNeverCheaper) {
  const OracleCase& param = GetParam();
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(param.problem));
  int solvedInstances = 0, soundPolicies = 0, unsoundPolicies = 0;
  for (const std::string& policy : btitstar::terminationPolicyNames()) {
    const bool sound = btitstar::makeTerminationPolicy(policy)->isSound();
    (sound ? soundPolicies : unsoundPolicies) += 1;
    for (const char* update : {"on", "off"}) {
      AdapterOptions options;
      options.sampler.seed = param.seed;
      KinodynamicSetup setup(problem, options);
      const auto planner = makeBtit(setup, {{"termination", policy},
                                            {"heuristic_update", update},
                                            {"samples_per_batch", std::to_string(param.samples)},
                                            {"max_batches", "1"}});
      planner->solve(ob::PlannerTerminationCondition([] { return false; }));
      const double oracle =
          dijkstraOnPlannerGraph(*planner, setup.spaceInformation(), setup.objective());
      const double cost = planner->bestCost();
      SCOPED_TRACE(policy + " heuristic_update=" + update);
      if (sound) {
        if (std::isfinite(oracle)) {
          EXPECT_NEAR(cost, oracle, 1e-9 * oracle);
        } else {
          EXPECT_FALSE(std::isfinite(cost));
        }
      } else {
        EXPECT_GE(cost, oracle * (1 - 1e-9));
      }
      if (std::isfinite(oracle)) ++solvedInstances;
      if (policy == "exhaustive" && std::string(update) == "on") {
        const double direct =
            setup.objective()->motionCost(planner->vertexState(0), planner->vertexState(1)).value();
        std::printf("%s seed %u: %zu vertices, r = %.3f, oracle %.6f (direct edge %.6f)\n",
                    param.problem.c_str(), param.seed, planner->vertexCount(),
                    planner->lastRadius(), oracle, direct);
      }
    }
  }
  // Guards against a vacuous test: the instance is the one it claims to be, and both kinds of
  // policy were checked.
  EXPECT_EQ(solvedInstances > 0, param.solvable);
  EXPECT_GT(soundPolicies, 0);    // held to Dijkstra: exhaustive, meet-safe, mm built in
  EXPECT_GT(unsoundPolicies, 0);  // held to valid paths never cheaper
}

INSTANTIATE_TEST_SUITE_P(WallGap, BTITstarOracle,
                         ::testing::Values(OracleCase{kWallGapDi, 150, 1, true},
                                           OracleCase{kWalledGoal, 300, 1, false},
                                           OracleCase{kDetourDi, 300, 2, true},
                                           OracleCase{kDetourDi, 500, 3, true},
                                           OracleCase{kLabDir, 1500, 1, true},
                                           // 10D: with the adapter's rest-biased sampling
                                           // one batch of 800 connects the wall's two sides
                                           // (Dijkstra: 8.37; uniform draws did not).
                                           OracleCase{kWallGapLq, 800, 1, true}));

TEST(BTITstarKNearest, SoundPoliciesEqualDijkstraOnTheSymmetrisedKNearestGraph) {
  // With connection = k-nearest both searches must see one graph: y is a neighbour of x when
  // either is among the other's k nearest. The oracle builds that graph by a linear scan and
  // runs a directed Dijkstra on it (plus the direct root edge, searched before any batch).
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kDetourDi));
  int compared = 0, mismatches = 0;
  const std::vector<std::string> soundPolicies = btitstar::soundTerminationPolicyNames();
  ASSERT_FALSE(soundPolicies.empty());
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    for (const std::string& policy : soundPolicies) {
      AdapterOptions options;
      options.sampler.seed = seed;
      KinodynamicSetup setup(problem, options);
      const auto planner = makeBtit(setup, {{"termination", policy},
                                            {"connection", "k-nearest"},
                                            {"samples_per_batch", "150"},
                                            {"max_batches", "1"}});
      planner->solve(ob::PlannerTerminationCondition([] { return false; }));
      const auto si = setup.spaceInformation();
      const auto& objective = setup.objective();
      const std::size_t n = planner->vertexCount();
      const auto state = [&](std::size_t i) { return planner->vertexState(i); };
      const auto near = testing::symmetricKNearest(n, state, planner->lastK(), si);
      const double oracle =
          testing::graphDijkstra(
              n, state,
              [&](std::size_t v, std::size_t y) { return (isRoot(v) && isRoot(y)) || near[v][y]; },
              0, 1,
              [&](std::size_t v, std::size_t y) {
                return objective->motionCost(state(v), state(y)).value();
              },
              [&](std::size_t v, std::size_t y) { return si->checkMotion(state(v), state(y)); })
              .cost;
      SCOPED_TRACE(std::string(policy) + " seed " + std::to_string(seed));
      if (!std::isfinite(oracle)) {
        EXPECT_FALSE(std::isfinite(planner->bestCost()));
        continue;
      }
      ++compared;
      EXPECT_NEAR(planner->bestCost(), oracle, 1e-9 * oracle) << "k = " << planner->lastK();
      if (std::abs(planner->bestCost() - oracle) > 1e-9 * oracle) ++mismatches;
    }
  }
  std::printf("k-nearest: %d solvable instances, %d differ from the symmetrised oracle\n", compared,
              mismatches);
  EXPECT_GE(compared, 12);
}

class BTITstarBudget : public ::testing::TestWithParam<std::string> {};

TEST_P(BTITstarBudget, SolvesTheDetourWithinTwentyBatchesAndPassesRecheck) {
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kDetourDi));
  for (const char* update : {"on", "off"}) {
    AdapterOptions options;
    options.sampler.seed = 7;
    KinodynamicSetup setup(problem, options);
    const auto planner = makeBtit(
        setup, {{"termination", GetParam()}, {"heuristic_update", update}, {"max_batches", "20"}});
    const algorithms::RunOutcome outcome = algorithms::runPlanner(
        setup, planner, ob::PlannerTerminationCondition([] { return false; }));
    SCOPED_TRACE(GetParam() + " heuristic_update=" + update);
    ASSERT_TRUE(outcome.solved);
    const auto check = algorithms::testing::recheckSolution(problem, outcome.waypoints, 1000);
    EXPECT_TRUE(check.ok) << check.failure;
    EXPECT_NEAR(check.cost, planner->bestCost(), 1e-6 * check.cost);
    // Anytime: no cost the planner reported is above the one before (on what it reported, not
    // on PlanningRun's running minimum, which decreases by construction; `reported` holds the
    // callback's costs and the polled "best cost" property, which repeats them, hence <=).
    ASSERT_FALSE(outcome.reported.empty());
    for (std::size_t i = 1; i < outcome.reported.size(); ++i) {
      EXPECT_LE(outcome.reported[i].cost, outcome.reported[i - 1].cost);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryPolicy, BTITstarBudget,
                         ::testing::ValuesIn(btitstar::terminationPolicyNames()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

TEST(BTITstarAnytime, IncumbentNeverIncreasesAndEveryNewInformedSampleCanImproveIt) {
  // Twenty batches on the DI lab, one at a time: after each, the incumbent is no higher than
  // before, and every sample the next batch adds has h_S + h_G < the incumbent it was drawn
  // against (C3: informed sampling, the exact set).
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kLabDir));
  AdapterOptions options;
  options.sampler.seed = 3;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeBtit(setup, {{"samples_per_batch", "200"}});
  const auto& objective = setup.objective();
  const ob::State* start = setup.problemDefinition()->getStartState(0);
  double previous = std::numeric_limits<double>::infinity();
  std::set<const ob::State*> known;
  int improvedBatches = 0;
  for (unsigned int batch = 1; batch <= 20; ++batch) {
    planner->setMaxBatches(batch);
    planner->solve(ob::PlannerTerminationCondition([] { return false; }));
    const double incumbent = planner->bestCost();
    EXPECT_LE(incumbent, previous) << "batch " << batch;
    const ob::State* goalState = planner->vertexState(1);
    for (std::size_t i = 2; i < planner->vertexCount(); ++i) {
      const ob::State* s = planner->vertexState(i);
      if (s == nullptr || known.count(s) != 0) continue;  // pruned, or not new
      const double through = objective->motionCostHeuristic(start, s).value() +
                             objective->motionCostHeuristic(s, goalState).value();
      EXPECT_LT(through, previous) << "batch " << batch << " added a sample that cannot improve";
      known.insert(s);
    }
    if (incumbent < previous) ++improvedBatches;
    previous = incumbent;
  }
  EXPECT_TRUE(std::isfinite(previous));
  EXPECT_GE(improvedBatches, 2);
}

TEST(BTITstarAsymmetry, DirectedEdgesGiveTheTrueOptimumWhereSymmetricCostsMislead) {
  // On a fixed DI lab graph, a search that prices a reversed arc y -> v with c*(v, y) (treating
  // edges as symmetric, as a backward search without directed costs would) finds a path whose
  // claimed cost is not its true cost; BTIT* (exhaustive) returns the directed optimum.
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kLabDir));
  AdapterOptions options;
  options.sampler.seed = 1;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeBtit(
      setup, {{"termination", "exhaustive"}, {"samples_per_batch", "1500"}, {"max_batches", "1"}});
  planner->solve(ob::PlannerTerminationCondition([] { return false; }));
  const auto si = setup.spaceInformation();
  const auto& objective = setup.objective();
  const double directed = dijkstraOnPlannerGraph(*planner, si, objective);
  ASSERT_TRUE(std::isfinite(directed));
  EXPECT_NEAR(planner->bestCost(), directed, 1e-9 * directed);

  // Symmetric mistake: Dijkstra from the goal over reversed arcs priced and checked as if
  // c*(v, y) and v -> y were the motion y -> v.
  const auto mistaken = testing::symmetricMistake(*planner, isRoot, si, objective);
  ASSERT_TRUE(std::isfinite(mistaken.claimed));
  std::printf(
      "directed optimum %.6f; symmetric search claims %.6f for a path that costs %.6f (%s)\n",
      directed, mistaken.claimed, mistaken.trueCost, mistaken.valid ? "valid" : "INVALID");
  EXPECT_GT(std::abs(mistaken.trueCost - mistaken.claimed), 1e-3 * directed)
      << "the symmetric claim is not wrong here";
  EXPECT_GE(mistaken.trueCost, directed * (1 - 1e-9));
}

TEST(BTITstarParameters, BadValuesNameTheParameterAndTheAllowedValues) {
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kWallGapDi));
  KinodynamicSetup setup(problem, AdapterOptions{});
  BTITstar planner(setup.spaceInformation());
  const auto expectRefused = [&](const std::string& name, const std::string& value,
                                 const std::string& fragment) {
    testing::expectRefused(planner, name, value, fragment);
  };
  expectRefused("termination", "meat", "termination: unknown termination policy 'meat' (known: ");
  expectRefused("heuristic_update", "maybe", "heuristic_update: must be 'on' or 'off'");
  expectRefused("sampling", "sobol",
                "sampling: unknown sampling strategy 'sobol' (known: informed, uniform)");
  expectRefused("connection", "k-nn",
                "connection: unknown connection strategy 'k-nn' (known: r-disc, k-nearest)");
  expectRefused("samples_per_batch", "0", "samples_per_batch: must be >= 1");
  expectRefused("rewire_factor", "0.5", "rewire_factor: must be a finite number >= 1");
  expectRefused("collision_states", "0", "collision_states: must be >= 1");
  expectRefused("radius", "small", "radius: must be 'prm-star' or 'reference', got 'small'");
  expectRefused("tree_reuse", "keep", "tree_reuse: must be one of restart, persist, got 'keep'");
  expectRefused("edge_evaluation", "lazier",
                "edge_evaluation: must be one of eager, lazy, got 'lazier'");
  expectRefused("inflation", "0.5", "inflation: must be a finite number >= 1, got 0.5");
  EXPECT_THROW(planner.setInflation(std::numeric_limits<double>::infinity()), InputError);
  expectRefused("inflation_factor_parameter", "-1",
                "inflation_factor_parameter: must be a finite number >= 0, got -1");
}

TEST(BTITstarParameters, StringParametersListTheirAllowedValues) {
  // --list-params prints the range suggestion: for a string parameter its allowed values.
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kWallGapDi));
  KinodynamicSetup setup(problem, AdapterOptions{});
  BTITstar planner(setup.spaceInformation());
  const auto& params = planner.params().getParams();
  EXPECT_EQ(params.at("tree_reuse")->getRangeSuggestion(), "restart,persist");
  EXPECT_EQ(params.at("edge_evaluation")->getRangeSuggestion(), "eager,lazy");
  EXPECT_EQ(params.at("sampling")->getRangeSuggestion(),
            joined(planners::samplingStrategies().names(), ","));
  EXPECT_EQ(params.at("connection")->getRangeSuggestion(),
            joined(planners::connectionStrategies().names(), ","));
  EXPECT_EQ(params.at("radius")->getRangeSuggestion(), "prm-star,reference");
  EXPECT_EQ(params.at("heuristic_update")->getRangeSuggestion(), "on,off");
  std::string policies;
  for (const auto& name : btitstar::terminationPolicyNames()) {
    policies += (policies.empty() ? "" : ",") + name;
  }
  EXPECT_EQ(params.at("termination")->getRangeSuggestion(), policies);
}

TEST(BTITstarInflation, ABatchCostsAtMostTheFactorTimesItsOptimumAndDecaysLikeABITstar) {
  // With inflation e and a sound policy, each batch's incumbent is at most e times the best of
  // the previous incumbent and the batch graph's optimum, and never below that optimum.
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kDetourDi));
  int inflatedBatches = 0;
  for (const std::uint32_t seed : {1u, 2u, 3u}) {
    for (const char* policy : {"exhaustive", "mm"}) {
      AdapterOptions options;
      options.sampler.seed = seed;
      KinodynamicSetup setup(problem, options);
      const double e = 1.5;
      const auto planner = makeBtit(
          setup, {{"termination", policy}, {"inflation", "1.5"}, {"samples_per_batch", "60"}});
      const auto si = setup.spaceInformation();
      double previous = std::numeric_limits<double>::infinity();
      for (unsigned int batch = 1; batch <= 4; ++batch) {
        planner->setMaxBatches(batch);
        planner->solve(ob::PlannerTerminationCondition([] { return false; }));
        const double oracle = dijkstraOnPlannerGraph(*planner, si, setup.objective());
        const double cost = planner->bestCost();
        SCOPED_TRACE(std::string(policy) + " seed " + std::to_string(seed) + " batch " +
                     std::to_string(batch));
        const double best = std::min(previous, oracle);
        if (std::isfinite(best)) {
          EXPECT_LE(cost, std::min(previous, e * oracle) * (1 + 1e-9));
          EXPECT_GE(cost, best * (1 - 1e-9));
          if (cost > best * (1 + 1e-9)) ++inflatedBatches;
        }
        previous = std::min(previous, cost);
      }
    }
  }
  std::printf("inflation 1.5: %d batches above the optimum (within the bound)\n", inflatedBatches);
  // The decay: with p > 0 the factor of a search on q samples is min(e, 1 + p / q).
  const auto setupProblem = algorithms::loadProblem(algorithms::testing::sourcePath(kDetourDi));
  AdapterOptions options;
  options.sampler.seed = 1;
  KinodynamicSetup setup(setupProblem, options);
  const auto planner = makeBtit(setup, {{"inflation", "3"},
                                        {"inflation_factor_parameter", "100"},
                                        {"samples_per_batch", "50"},
                                        {"max_batches", "2"}});
  planner->solve(ob::PlannerTerminationCondition([] { return false; }));
  const double q = static_cast<double>(planner->liveVertexCount());
  EXPECT_DOUBLE_EQ(planner->batchInflation(), std::min(3.0, 1.0 + 100.0 / q));
}

TEST(BTITstarParameters, CollisionStatesIsTheNumberOfStatesCheckedPerEdge) {
  // wall_gap_di is solved by its valid direct edge before any batch: with collision_states = N
  // that edge costs exactly N state checks, whatever the adapter's own resolution (200).
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kWallGapDi));
  for (const unsigned int states : {37u, 200u, 311u}) {
    KinodynamicSetup setup(problem, AdapterOptions{});
    const auto planner =
        makeBtit(setup, {{"collision_states", std::to_string(states)}, {"max_batches", "1"}});
    const auto& validator = setup.motionValidator();
    const std::uint64_t before = validator->stateChecks();
    planner->solve(ob::PlannerTerminationCondition([] { return false; }));
    ASSERT_TRUE(std::isfinite(planner->bestCost())) << states;
    const double direct =
        setup.objective()->motionCost(planner->vertexState(0), planner->vertexState(1)).value();
    EXPECT_NEAR(planner->bestCost(), direct, 1e-9 * direct);
    const auto& progress = planner->getPlannerProgressProperties();
    EXPECT_EQ(progress.at("collision checks INTEGER")(), "1") << states;
    EXPECT_EQ(validator->stateChecks() - before, states);
  }
}

TEST(BTITstarSampling, UniformRadiusCountsEveryDrawnSampleNotOnlyThePrunedSet) {
  // Uniform sampling prices the radius with the whole space's measure, so its n is every
  // sample drawn (plus the roots), also after pruning has removed some; informed sampling uses
  // the kept samples with the informed measure.
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kDetourDi));
  AdapterOptions options;
  options.sampler.seed = 7;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeBtit(setup, {{"sampling", "uniform"}, {"max_batches", "8"}});
  planner->solve(ob::PlannerTerminationCondition([] { return false; }));
  ASSERT_TRUE(std::isfinite(planner->bestCost()));
  const double drawn =
      std::stod(planner->getPlannerProgressProperties().at("samples INTEGER")()) + 2.0;
  ASSERT_LT(static_cast<double>(planner->liveVertexCount()), drawn) << "no pruning happened";
  const auto& si = setup.spaceInformation();
  // The last batch's graph had every sample of the last batch too: the radius of n = drawn.
  EXPECT_DOUBLE_EQ(planner->lastRadius(),
                   rdiscRadius(1.001, si->getStateDimension(), si->getSpaceMeasure(), drawn));
}

// The "first solution ..." progress properties freeze the counters when the first solution is
// registered: the batch they name is the first whose search connects start and goal (one batch
// fewer finds nothing on the same samples), and its samples are exactly that run's samples.
TEST(BTITstarProgress, FirstSolutionCountersNameTheBatchThatConnectedStartAndGoal) {
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kLabDir));
  const auto run = [&](std::uint32_t seed, unsigned int batches) {
    AdapterOptions options;
    options.sampler.seed = seed;
    auto setup = std::make_unique<KinodynamicSetup>(problem, options);
    auto planner =
        makeBtit(*setup, {{"samples_per_batch", "100"}, {"max_batches", std::to_string(batches)}});
    planner->solve(ob::PlannerTerminationCondition([] { return false; }));
    return std::make_pair(std::move(setup), planner);
  };
  const auto counter = [](const BTITstar& planner, const std::string& name) {
    return std::stoull(planner.getPlannerProgressProperties().at(name + " INTEGER")());
  };
  int connectedLater = 0;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    const auto [setup, planner] = run(seed, 30);
    ASSERT_TRUE(std::isfinite(planner->bestCost()));
    const auto batch = counter(*planner, "first solution batches");
    ASSERT_GE(batch, 1u) << "the lab's direct edge is blocked: batch 0 cannot solve";
    ASSERT_LE(batch, counter(*planner, "batches"));
    EXPECT_LE(counter(*planner, "first solution collision checks"),
              counter(*planner, "collision checks"));
    EXPECT_LE(counter(*planner, "first solution steering evaluations"),
              counter(*planner, "steering evaluations"));
    const auto [setupAt, plannerAt] = run(seed, static_cast<unsigned int>(batch));
    ASSERT_TRUE(std::isfinite(plannerAt->bestCost()));
    EXPECT_EQ(counter(*plannerAt, "first solution batches"), batch);
    EXPECT_EQ(counter(*plannerAt, "first solution samples"), counter(*plannerAt, "samples"));
    EXPECT_EQ(counter(*plannerAt, "first solution samples"),
              counter(*planner, "first solution samples"));
    if (batch > 1) {
      const auto [setupBefore, plannerBefore] = run(seed, static_cast<unsigned int>(batch - 1));
      EXPECT_FALSE(std::isfinite(plannerBefore->bestCost()));
      EXPECT_EQ(counter(*plannerBefore, "first solution batches"), 0u);
      ++connectedLater;
    }
  }
  EXPECT_GE(connectedLater, 3) << "too few seeds needed more than one batch to test anything";
}

TEST(BTITstarParameters, ComponentsAreParametersWithThePaperDefaults) {
  const auto problem = algorithms::loadProblem(algorithms::testing::sourcePath(kWallGapDi));
  KinodynamicSetup setup(problem, AdapterOptions{});
  BTITstar planner(setup.spaceInformation());
  std::map<std::string, std::string> values;
  planner.params().getParams(values);
  EXPECT_EQ(values.at("termination"), "first-intersection-then-meet");
  EXPECT_EQ(values.at("heuristic_update"), "on");
  EXPECT_EQ(values.at("sampling"), "informed");
  EXPECT_EQ(values.at("connection"), "r-disc");
  EXPECT_EQ(values.at("samples_per_batch"), "200");  // the paper's DI batch, as btit run's
  EXPECT_EQ(values.at("prune"), "1");
  EXPECT_EQ(values.at("collision_states"), "200");
  // The paper's algorithm (issue 10, item 8): persistent trees, eager checks, no inflation.
  EXPECT_EQ(values.at("tree_reuse"), "persist");
  EXPECT_EQ(values.at("edge_evaluation"), "eager");
  EXPECT_EQ(values.at("inflation"), "1");
  EXPECT_EQ(values.at("inflation_factor_parameter"), "0");
  const auto& progress = planner.getPlannerProgressProperties();
  for (const char* property :
       {"best cost DOUBLE", "iterations INTEGER", "batches INTEGER", "samples INTEGER",
        "vertex expansions INTEGER", "edges evaluated INTEGER", "collision checks INTEGER",
        "steering evaluations INTEGER", "termination checks INTEGER", "termination seconds DOUBLE",
        "lazy repairs INTEGER"}) {
    EXPECT_NE(progress.find(property), progress.end()) << property;
  }
}

}  // namespace
}  // namespace btit::planners
