// EIT* through OMPL on the kinodynamic adapter: on a fixed sample set it matches a directed
// Dijkstra on the same graph; within fixed batch budgets it solves the DI problems and its
// solutions pass an independent re-check; the planner-level properties of EIT_SPEC Sec. 6;
// bad parameters are refused.
#include <gtest/gtest.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/PlanningRun.h"
#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/EITstar.h"
#include "common/Error.h"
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

const ob::PlannerTerminationCondition kNever([] { return false; });

algorithms::Problem load(const std::string& relative) {
  return algorithms::loadProblem(algorithms::testing::sourcePath(relative));
}

std::shared_ptr<EITstar> makeEit(const KinodynamicSetup& setup,
                                 std::map<std::string, std::string> params) {
  params.try_emplace("use_k_nearest", "0");  // btit's registry default (r-disc)
  return testing::makeSetUp<EITstar>(setup, params);
}

// The directed optimum on the planner's graph: its live vertices, r-disc neighbours by the
// space distance within the last radius, plus the start-goal pair (EIT* searches it before
// any batch).
double directedOptimum(const EITstar& planner, const ob::SpaceInformationPtr& si,
                       const ob::OptimizationObjectivePtr& objective) {
  const auto root = [&](std::size_t i) { return planner.isStart(i) || planner.isGoal(i); };
  return testing::directedOptimum(planner, root, si, objective);
}

struct OracleCase {
  std::string name;
  std::function<algorithms::Problem()> problem;
  unsigned int samples;
  std::uint32_t seed;
  bool solvable;
};

void PrintTo(const OracleCase& c, std::ostream* out) {
  *out << c.name << " with " << c.samples << " samples, seed " << c.seed;
}

class EITstarOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(EITstarOracle, FixedSampleSetRunToExhaustionEqualsDirectedDijkstra) {
  const OracleCase& param = GetParam();
  const auto problem = param.problem();
  AdapterOptions options;
  options.sampler.seed = param.seed;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeEit(setup, {{"batch_size", std::to_string(param.samples)},
                                       {"max_batches", "1"},
                                       {"use_graph_pruning", "0"}});
  planner->solve(kNever);
  const double oracle = directedOptimum(*planner, setup.spaceInformation(), setup.objective());
  std::printf("%s seed %u: %zu vertices, r = %.3f, oracle %.6f, eitstar %.6f, restarts %zu\n",
              param.name.c_str(), param.seed, planner->vertexCount(), planner->lastRadius(), oracle,
              planner->bestCost(), planner->search().restarts().size());
  // One batch, or none when the direct edge is already optimal (wall_gap_di).
  EXPECT_LE(planner->batches(), 1u);
  EXPECT_EQ(std::isfinite(oracle), param.solvable);
  if (std::isfinite(oracle)) {
    EXPECT_NEAR(planner->bestCost(), oracle, 1e-9 * oracle);
  } else {
    EXPECT_FALSE(std::isfinite(planner->bestCost()));
  }
}

INSTANTIATE_TEST_SUITE_P(
    DoubleIntegrator, EITstarOracle,
    ::testing::Values(OracleCase{"free_space", testing::freeSpaceDi, 150, 1, true},
                      OracleCase{"wall_gap_di", [] { return load(kWallGapDi); }, 150, 1, true},
                      OracleCase{"detour", [] { return load(kDetourDi); }, 300, 2, true},
                      OracleCase{"detour", [] { return load(kDetourDi); }, 500, 3, true},
                      OracleCase{"walled_goal", [] { return load(kWalledGoal); }, 200, 1, false},
                      OracleCase{"lab_dir", [] { return load(kLabDir); }, 800, 1, true}),
    [](const auto& info) { return info.param.name + "_" + std::to_string(info.param.seed); });

TEST(EITstarAsymmetry, SymmetricEdgesMisleadWhereDirectedEITstarDoesNot) {
  // On a fixed lab graph, a search that prices a reversed arc y -> v with c*(v, y) and checks
  // the reversed motion (edges treated as symmetric) claims a cost its path does not have;
  // EIT* returns the directed optimum.
  const auto problem = load(kLabDir);
  AdapterOptions options;
  options.sampler.seed = 1;
  KinodynamicSetup setup(problem, options);
  const auto planner =
      makeEit(setup, {{"batch_size", "800"}, {"max_batches", "1"}, {"use_graph_pruning", "0"}});
  planner->solve(kNever);
  const auto si = setup.spaceInformation();
  const auto& objective = setup.objective();
  const double directed = directedOptimum(*planner, si, objective);
  ASSERT_TRUE(std::isfinite(directed));
  EXPECT_NEAR(planner->bestCost(), directed, 1e-9 * directed);
  const auto root = [&](std::size_t i) { return planner->isStart(i) || planner->isGoal(i); };
  const auto mistaken = testing::symmetricMistake(*planner, root, si, objective);
  ASSERT_TRUE(std::isfinite(mistaken.claimed));
  std::printf(
      "directed optimum %.6f; symmetric search claims %.6f for a path that costs %.6f (%s)\n",
      directed, mistaken.claimed, mistaken.trueCost, mistaken.valid ? "valid" : "INVALID");
  EXPECT_TRUE(std::abs(mistaken.trueCost - mistaken.claimed) > 1e-3 * directed || !mistaken.valid);
  EXPECT_GE(mistaken.trueCost, directed * (1 - 1e-9));
}

struct BudgetCase {
  std::string name;
  const char* problem;
  std::uint32_t seed;
  unsigned int batches;
};

void PrintTo(const BudgetCase& c, std::ostream* out) {
  *out << c.name;
}

class EITstarBudget : public ::testing::TestWithParam<BudgetCase> {};

TEST_P(EITstarBudget, SolvesWithinTheBatchBudgetAndEverySolutionPassesRecheck) {
  const BudgetCase& param = GetParam();
  const auto problem = load(param.problem);
  AdapterOptions options;
  options.sampler.seed = param.seed;
  KinodynamicSetup setup(problem, options);
  auto planner = std::dynamic_pointer_cast<EITstar>(algorithms::makePlanner(
      "eitstar", setup.spaceInformation(),
      {{"max_batches", std::to_string(param.batches)}, {"batch_size", "200"}}));
  ASSERT_TRUE(planner);
  planner->setProblemDefinition(setup.problemDefinition());
  planner->setup();
  // Every intermediate solution passes the independent re-check and costs what it claims.
  std::vector<double> costs;
  const auto pdef = setup.problemDefinition();
  const algorithms::RunOutcome outcome = algorithms::runPlanner(setup, planner, kNever);
  ASSERT_TRUE(outcome.solved) << param.name;
  for (const auto& solution : pdef->getSolutions()) {
    std::vector<Eigen::VectorXd> waypoints;
    for (const ob::State* s : solution.path_->as<ompl::geometric::PathGeometric>()->getStates()) {
      const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
      waypoints.emplace_back(Eigen::Map<const Eigen::VectorXd>(x, 4));
    }
    const auto check = algorithms::testing::recheckSolution(problem, waypoints, 1000);
    EXPECT_TRUE(check.ok) << check.failure;
    EXPECT_NEAR(check.cost, solution.cost_.value(), 1e-6 * check.cost);
    std::set<std::vector<double>> distinct;
    for (const auto& w : waypoints) distinct.insert(std::vector<double>(w.data(), w.data() + 4));
    EXPECT_EQ(distinct.size(), waypoints.size()) << "a state repeats in the path";
    costs.push_back(solution.cost_.value());
  }
  const auto check = algorithms::testing::recheckSolution(problem, outcome.waypoints, 1000);
  EXPECT_TRUE(check.ok) << check.failure;
  EXPECT_NEAR(check.cost, planner->bestCost(), 1e-6 * check.cost);
  // No cost the planner reported is above the one before (on what it reported, not on
  // PlanningRun's running minimum, which decreases by construction; `reported` holds the
  // callback's costs and the polled "best cost" property, which repeats them, hence <=).
  ASSERT_FALSE(outcome.reported.empty());
  for (std::size_t i = 1; i < outcome.reported.size(); ++i) {
    EXPECT_LE(outcome.reported[i].cost, outcome.reported[i - 1].cost);
  }
  std::printf("%s: %zu improvements, final %.4f after %lu batches\n", param.name.c_str(),
              outcome.improvements.size(), planner->bestCost(),
              static_cast<unsigned long>(planner->batches()));
}

INSTANTIATE_TEST_SUITE_P(DoubleIntegrator, EITstarBudget,
                         ::testing::Values(BudgetCase{"wall_gap_di", kWallGapDi, 7, 10},
                                           BudgetCase{"detour", kDetourDi, 7, 10},
                                           BudgetCase{"lab_dir", kLabDir, 3, 15}),
                         [](const auto& info) { return info.param.name; });

TEST(EITstarMonotoneCost, CostsNeverIncreaseAcrossSolvesAndAClearedSolutionIsRegisteredAgain) {
  const auto problem = load(kDetourDi);
  AdapterOptions options;
  options.sampler.seed = 5;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeEit(setup, {{"batch_size", "150"}});
  const auto pdef = setup.problemDefinition();
  const auto& objective = setup.objective();
  double previous = std::numeric_limits<double>::infinity();
  int improved = 0;
  for (unsigned int batch = 1; batch <= 12; ++batch) {
    planner->setMaxBatches(batch);
    planner->solve(kNever);
    const double cost = planner->bestCost();
    EXPECT_LE(cost, previous) << "batch " << batch;
    if (cost < previous) ++improved;
    previous = cost;
    if (!std::isfinite(cost)) continue;
    ASSERT_TRUE(pdef->hasExactSolution());
    // bestCost() is the registered path's cost recomputed from c*.
    const auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    double recomputed = 0.0;
    for (std::size_t i = 1; i < path->getStateCount(); ++i) {
      recomputed += objective->motionCost(path->getState(i - 1), path->getState(i)).value();
    }
    EXPECT_NEAR(recomputed, cost, 1e-9 * cost);
  }
  EXPECT_GE(improved, 2);
  ASSERT_TRUE(std::isfinite(previous));
  pdef->clearSolutionPaths();
  planner->setMaxBatches(12);  // nothing left to do: solve() only re-registers
  EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_TRUE(pdef->hasExactSolution());
  EXPECT_NEAR(pdef->getSolutionPath()->cost(objective).value(), previous, 1e-9 * previous);
}

TEST(EITstarClear, ForgetsEverythingAndSolvesAgain) {
  const auto problem = load(kDetourDi);
  AdapterOptions options;
  options.sampler.seed = 6;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeEit(setup, {{"batch_size", "150"}, {"max_batches", "4"}});
  ASSERT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(planner->search().epsilon(), 1.0);
  planner->clear();
  setup.problemDefinition()->clearSolutionPaths();
  EXPECT_EQ(planner->vertexCount(), 0u);
  EXPECT_FALSE(std::isfinite(planner->bestCost()));
  EXPECT_EQ(planner->batches(), 0u);
  ASSERT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(planner->batches(), 4u);
  EXPECT_TRUE(setup.problemDefinition()->hasExactSolution());
}

TEST(EITstarPruning, AfterASolutionNoStateThatCannotBeatItSurvivesOrIsAdded) {
  const auto problem = load(kLabDir);
  AdapterOptions options;
  options.sampler.seed = 3;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeEit(setup, {{"batch_size", "200"}});
  const auto& objective = setup.objective();
  const ob::State* start = setup.problemDefinition()->getStartState(0);
  int checkedBatches = 0;
  for (unsigned int batch = 1; batch <= 12; ++batch) {
    const double before = planner->bestCost();
    planner->setMaxBatches(batch);
    planner->solve(kNever);
    if (!std::isfinite(before)) continue;
    // The batch just committed was drawn and pruned against `before` (or better).
    ++checkedBatches;
    const ob::State* goal = planner->vertexState(1);
    for (std::size_t i = 0; i < planner->vertexCount(); ++i) {
      const ob::State* s = planner->vertexState(i);
      if (s == nullptr || planner->isStart(i) || planner->isGoal(i)) continue;
      const double through = objective->motionCostHeuristic(start, s).value() +
                             objective->motionCostHeuristic(s, goal).value();
      EXPECT_LE(through, before * (1 + 1e-12)) << "batch " << batch << " vertex " << i;
    }
  }
  EXPECT_GE(checkedBatches, 3);
}

TEST(EITstarTermination, ValidOptimalDirectEdgeSolvesWithoutSampling) {
  Eigen::VectorXd start(4), goal(4);
  start << 2.0, 4.0, 0.0, 0.0;
  goal << 4.0, 4.5, 0.0, 0.0;
  const auto problem = algorithms::testing::makeProblem(
      "double_integrator_2d", algorithms::testing::emptyWorld2d(14.0, 8.0), start, goal);
  KinodynamicSetup setup(problem, AdapterOptions{});
  const auto planner = makeEit(setup, {});
  EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(planner->batches(), 0u);
  EXPECT_EQ(planner->vertexCount(), 2u);
  EXPECT_NEAR(planner->bestCost(),
              setup.objective()
                  ->motionCost(setup.problemDefinition()->getStartState(0), planner->vertexState(1))
                  .value(),
              1e-12);
}

TEST(EITstarTermination, NoValidStatesReturnsRightAfterTheConditionFires) {
  // Every sample is invalid (the checker accepts no state but the start and goal) and the direct
  // edge is blocked. The condition fires after 2000 evaluations; afterwards no state is drawn.
  const auto problem = load(kDetourDi);
  KinodynamicSetup setup(problem, AdapterOptions{});
  const auto si = setup.spaceInformation();
  const auto pdef = setup.problemDefinition();
  std::vector<double> start(4), goal(4);
  for (int i = 0; i < 4; ++i) {
    start[i] = pdef->getStartState(0)->as<ob::RealVectorStateSpace::StateType>()->values[i];
  }
  int validityCalls = 0, callsWhenFired = -1;
  si->setStateValidityChecker([&](const ob::State* s) {
    ++validityCalls;
    const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return std::equal(x, x + 4, start.begin()) ||
           (x[0] == 8.0 && x[1] == 2.0 && x[2] == 0 && x[3] == 0);
  });
  const auto planner = makeEit(setup, {{"find_approximate_solutions", "0"}});
  int evaluations = 0;
  const ob::PlannerTerminationCondition ptc([&] {
    if (++evaluations >= 2000 && callsWhenFired < 0) callsWhenFired = validityCalls;
    return evaluations >= 2000;
  });
  EXPECT_EQ(planner->solve(ptc), ob::PlannerStatus::TIMEOUT);
  ASSERT_GE(callsWhenFired, 0);
  EXPECT_EQ(validityCalls, callsWhenFired);
  EXPECT_GT(validityCalls, 100);  // it did sample (and rejected) before the condition fired
  EXPECT_FALSE(std::isfinite(planner->bestCost()));
}

TEST(EITstarApproximate, WithoutAnExactSolutionTheTreeVertexNearestTheGoalIsReported) {
  const auto problem = load(kWalledGoal);
  AdapterOptions options;
  options.sampler.seed = 2;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeEit(setup, {{"find_approximate_solutions", "1"}, {"max_batches", "2"}});
  EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::APPROXIMATE_SOLUTION);
  const auto pdef = setup.problemDefinition();
  ASSERT_TRUE(pdef->hasApproximateSolution());
  EXPECT_FALSE(pdef->hasExactSolution());
  EXPECT_GT(pdef->getSolutionDifference(), 0.0);
  const auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
  EXPECT_TRUE(setup.spaceInformation()->equalStates(path->getState(0), pdef->getStartState(0)));
  // Every edge of the approximate path is a validated steering edge.
  for (std::size_t i = 1; i < path->getStateCount(); ++i) {
    EXPECT_TRUE(setup.spaceInformation()->checkMotion(path->getState(i - 1), path->getState(i)));
  }
}

TEST(EITstarGeometric, RunsInAPlainOmplProgramThroughTheInterpolationFallback) {
  // R^2 with a disc obstacle between start and goal, OMPL's own motion validator and the path
  // length objective: EIT* checks edges by interpolate + isValid at k / N, N the space's
  // validSegmentCount of the edge (GeometricTest.cpp checks the resolution itself).
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const auto free = [](const ob::State* s) {
    const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return std::hypot(x[0] - 0.5, x[1] - 0.5) > 0.2;
  };
  si->setStateValidityChecker(free);
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = 0.1;
  start[1] = 0.5;
  goal[0] = 0.9;
  goal[1] = 0.5;
  pdef->setStartAndGoalStates(start, goal);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  auto planner = std::make_shared<EITstar>(si);
  planner->setBatchSize(100);
  planner->setMaxBatches(5);
  planner->setProblemDefinition(pdef);
  planner->setup();
  EXPECT_EQ(planner->statesPerEdge(), 0);  // per edge, from the space's resolution
  EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
  const auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
  double length = 0.0;
  ob::State* x = si->allocState();
  for (std::size_t i = 1; i < path->getStateCount(); ++i) {
    length += si->distance(path->getState(i - 1), path->getState(i));
    EXPECT_TRUE(si->checkMotion(path->getState(i - 1), path->getState(i))) << "segment " << i;
    const int n =
        static_cast<int>(space->validSegmentCount(path->getState(i - 1), path->getState(i)));
    for (int k = 1; k <= n; ++k) {
      space->interpolate(path->getState(i - 1), path->getState(i), static_cast<double>(k) / n, x);
      EXPECT_TRUE(free(x)) << "segment " << i << " state " << k;
    }
  }
  si->freeState(x);
  EXPECT_NEAR(length, planner->bestCost(), 1e-9);
  // Around the disc: longer than the straight line (0.8), shorter than a wide detour.
  EXPECT_GT(length, 0.8);
  EXPECT_LT(length, 1.2);
}

TEST(EITstarSymmetricNeighbours, KNearestAdjacencyIsSymmetricAndHoldsEveryVertexsKNearest) {
  const auto problem = load(kDetourDi);
  AdapterOptions options;
  options.sampler.seed = 4;
  KinodynamicSetup setup(problem, options);
  const auto planner =
      makeEit(setup, {{"use_k_nearest", "1"}, {"batch_size", "200"}, {"max_batches", "1"}});
  planner->solve(kNever);
  ASSERT_EQ(planner->batches(), 1u);
  const std::size_t n = planner->vertexCount();
  const double e = std::exp(1.0);
  EXPECT_EQ(planner->lastK(),
            static_cast<unsigned int>(std::ceil(1.001 * (e + e / 4.0) * std::log(double(n)))));
  const auto si = setup.spaceInformation();
  std::size_t asymmetricPairs = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const auto near = planner->neighboursOf(v);
    const std::set<eitstar::VertexId> set(near.begin(), near.end());
    EXPECT_EQ(set.count(static_cast<eitstar::VertexId>(v)), 0u);
    for (auto y : near) {
      const auto back = planner->neighboursOf(y);
      EXPECT_NE(std::find(back.begin(), back.end(), v), back.end()) << v << " -> " << y;
    }
    // Its k nearest (by a linear scan) are all there.
    std::vector<std::pair<double, std::size_t>> byDistance;
    for (std::size_t y = 0; y < n; ++y) {
      if (y != v)
        byDistance.push_back({si->distance(planner->vertexState(v), planner->vertexState(y)), y});
    }
    std::sort(byDistance.begin(), byDistance.end());
    for (std::size_t i = 0; i + 1 < planner->lastK() && i < byDistance.size(); ++i) {
      EXPECT_EQ(set.count(static_cast<eitstar::VertexId>(byDistance[i].second)), 1u);
    }
    if (near.size() > planner->lastK()) ++asymmetricPairs;
  }
  // Plain k-NN would not be symmetric: some vertex gained neighbours from the union.
  EXPECT_GT(asymmetricPairs, 0u);
}

TEST(EITstarSymmetricNeighbours, KNearestFixedSampleSetEqualsDijkstraOnTheSymmetrisedGraph) {
  const auto problem = load(kDetourDi);
  AdapterOptions options;
  options.sampler.seed = 8;
  KinodynamicSetup setup(problem, options);
  const auto planner = makeEit(setup, {{"use_k_nearest", "1"},
                                       {"batch_size", "300"},
                                       {"max_batches", "1"},
                                       {"use_graph_pruning", "0"}});
  planner->solve(kNever);
  const auto si = setup.spaceInformation();
  const auto& objective = setup.objective();
  const std::size_t n = planner->vertexCount();
  std::vector<std::set<eitstar::VertexId>> near(n);
  for (std::size_t v = 0; v < n; ++v) {
    const auto ids = planner->neighboursOf(v);
    near[v].insert(ids.begin(), ids.end());
  }
  const auto state = [&](std::size_t i) { return planner->vertexState(i); };
  const auto root = [&](std::size_t i) { return planner->isStart(i) || planner->isGoal(i); };
  const double oracle =
      testing::graphDijkstra(
          n, state,
          [&](std::size_t v, std::size_t y) {
            return (root(v) && root(y)) || near[v].count(static_cast<eitstar::VertexId>(y)) != 0;
          },
          0, 1,
          [&](std::size_t v, std::size_t y) {
            return objective->motionCost(state(v), state(y)).value();
          },
          [&](std::size_t v, std::size_t y) { return si->checkMotion(state(v), state(y)); })
          .cost;
  std::printf("k-nearest detour: k = %u, oracle %.6f, eitstar %.6f\n", planner->lastK(), oracle,
              planner->bestCost());
  ASSERT_TRUE(std::isfinite(oracle));
  EXPECT_NEAR(planner->bestCost(), oracle, 1e-9 * oracle);
}

TEST(EITstarParameters, BadValuesNameTheParameterTheValueAndTheRange) {
  KinodynamicSetup setup(load(kWallGapDi), AdapterOptions{});
  EITstar planner(setup.spaceInformation());
  const auto expectRefused = [&](const std::string& name, const std::string& value,
                                 const std::string& fragment) {
    testing::expectRefused(planner, name, value, fragment);
  };
  expectRefused("batch_size", "0", "eitstar: batch_size: must be in 1..10000, got 0");
  expectRefused("batch_size", "10001", "batch_size: must be in 1..10000, got 10001");
  expectRefused("rewire_factor", "0.5", "eitstar: rewire_factor: must be in [1, 3], got 0.5");
  expectRefused("rewire_factor", "3.5", "rewire_factor: must be in [1, 3], got 3.5");
  expectRefused("set_max_num_goals", "0", "set_max_num_goals: must be in 1..1000, got 0");
  EXPECT_THROW(planner.setInitialSparseLevel(0), InputError);
  EXPECT_THROW(planner.setSuboptimalityFactor(0.9), InputError);
  // Through the registry the refusal is an InputError naming planner, value and range.
  try {
    algorithms::makePlanner("eitstar", setup.spaceInformation(), {{"batch_size", "0"}});
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("batch_size"), std::string::npos) << error.what();
  }
}

TEST(EITstarParameters, DeclaredWithTheSpecDefaultsAndTheRegistryUsesRdisc) {
  KinodynamicSetup setup(load(kWallGapDi), AdapterOptions{});
  EITstar planner(setup.spaceInformation());
  std::map<std::string, std::string> values;
  planner.params().getParams(values);
  EXPECT_EQ(values.at("batch_size"), "100");
  EXPECT_EQ(values.at("rewire_factor"), "1.001");
  EXPECT_EQ(values.at("use_k_nearest"), "1");
  EXPECT_EQ(values.at("use_graph_pruning"), "1");
  EXPECT_EQ(values.at("find_approximate_solutions"), "0");
  EXPECT_EQ(values.at("set_max_num_goals"), "1");
  EXPECT_EQ(values.at("max_batches"), "0");
  EXPECT_TRUE(planner.getSpecs().directed);
  const auto registered = algorithms::makePlanner("eitstar", setup.spaceInformation(), {});
  EXPECT_EQ(algorithms::plannerParameters(*registered).at("use_k_nearest"), "0");
  const auto& progress = planner.getPlannerProgressProperties();
  for (const char* property :
       {"best cost DOUBLE", "iterations INTEGER", "batches INTEGER", "samples INTEGER",
        "state collision checks INTEGER", "edge collision checks INTEGER",
        "nearest neighbour calls INTEGER", "steering evaluations INTEGER"}) {
    EXPECT_NE(progress.find(property), progress.end()) << property;
  }
}

}  // namespace
}  // namespace btit::planners
