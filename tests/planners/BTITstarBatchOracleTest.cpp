// BTIT* batch by batch against Dijkstra (Theorem 1 at the planner level): on fixed sample sets
// over several batches, with pruning and an incumbent, for every tree_reuse x edge_evaluation x
// connection x sound termination policy, each batch's incumbent is the optimum of the batch's
// valid graph (or the previous incumbent, when that graph has nothing cheaper). The graph is
// rebuilt independently (r-disc by the radius, k-nearest by a linear scan, symmetrised) and
// validity comes from si->checkMotion, not from the planner's checks. Every reported solution
// is checked edge by edge, and the reported costs must decrease.
#include <gtest/gtest.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "algorithms/Problem.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/BTITstar.h"
#include "tests/algorithms/TestSupport.h"
#include "tests/planners/PlannerTestSupport.h"

namespace btit::planners {
namespace {

namespace ob = ompl::base;
using algorithms::kinodynamic::AdapterOptions;
using algorithms::kinodynamic::KinodynamicSetup;

const ob::PlannerTerminationCondition kNever([] { return false; });

// A 10 x 6 m room with a 1.5 x 3 m pillar between start and goal: around it above or below.
algorithms::Problem pillar() {
  environments::World world = algorithms::testing::emptyWorld2d(10.0, 6.0, 0.1);
  environments::Box box;
  box.center = Eigen::Vector3d(5.0, 3.0, 0.0);
  box.size = Eigen::Vector3d(1.5, 3.0, environments::kPlanarBoxHeight);
  world.boxes.push_back(box);
  Eigen::VectorXd start(4), goal(4);
  start << 1.0, 3.0, 0.0, 0.0;
  goal << 9.0, 3.0, 0.0, 0.0;
  return algorithms::testing::makeProblem("double_integrator_2d", world, start, goal);
}

algorithms::Problem load(const std::string& relative) {
  return algorithms::loadProblem(algorithms::testing::sourcePath(relative));
}

// Validity and cost of directed edges by the states' values (states are freed by pruning and
// their memory reused, so pointers are no keys), shared by every run on one sample set.
class EdgeOracle {
 public:
  EdgeOracle(ob::SpaceInformationPtr si, ob::OptimizationObjectivePtr objective)
      : si_(std::move(si)), objective_(std::move(objective)) {}

  bool valid(const ob::State* a, const ob::State* b) {
    const auto key = keyOf(a, b);
    const auto found = valid_.find(key);
    if (found != valid_.end()) return found->second;
    const bool result = si_->checkMotion(a, b);
    valid_.emplace(key, result);
    return result;
  }
  double cost(const ob::State* a, const ob::State* b) {
    return objective_->motionCost(a, b).value();
  }

 private:
  std::vector<double> keyOf(const ob::State* a, const ob::State* b) const {
    const unsigned int n = si_->getStateDimension();
    std::vector<double> key;
    for (const ob::State* s : {a, b}) {
      const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
      key.insert(key.end(), x, x + n);
    }
    return key;
  }
  ob::SpaceInformationPtr si_;
  ob::OptimizationObjectivePtr objective_;
  std::map<std::vector<double>, bool> valid_;
};

struct SampleSet {
  std::uint32_t seed;
  unsigned int samples;  // per batch
  unsigned int batches;
};

struct Group {
  std::string name;
  std::function<algorithms::Problem()> problem;
  std::vector<SampleSet> sets;
  int minimumDeepOptima;  // batches whose new optimum needs >= 3 edges (vacuity guard)
};

void PrintTo(const Group& g, std::ostream* out) {
  *out << g.name;
}

struct Tally {
  int batchesCompared = 0;
  int improvedWithIncumbent = 0;  // a batch that beat an existing incumbent
  int deepOptima = 0;             // a batch whose new optimum has >= 3 edges
  int setsSolved = 0;
  int prunedSets = 0;  // (set, connection) runs whose graph lost vertices to pruning
  std::map<std::string, std::uint64_t> checks;  // collision checks per edge_evaluation
};

// Runs one configuration on one sample set batch by batch and compares each batch with the
// oracle; returns whether the set was solved.
bool runAndCompare(KinodynamicSetup& setup, EdgeOracle& edges, const SampleSet& set,
                   const std::map<std::string, std::string>& params, bool countVacuity,
                   Tally& tally) {
  const auto si = setup.spaceInformation();
  const auto pdef = setup.problemDefinition();
  pdef->clearSolutionPaths();
  std::vector<double> reported;
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
        double sum = 0.0;
        for (std::size_t i = 1; i < states.size(); ++i) {
          EXPECT_TRUE(edges.valid(states[i - 1], states[i])) << "reported an invalid edge";
          sum += edges.cost(states[i - 1], states[i]);
        }
        EXPECT_NEAR(sum, cost.value(), 1e-9 * sum);
        if (!reported.empty()) {
          EXPECT_LT(cost.value(), reported.back()) << "reported cost rose";
        }
        reported.push_back(cost.value());
      });
  std::map<std::string, std::string> all = params;
  all["samples_per_batch"] = std::to_string(set.samples);
  all["max_batches"] = "0";
  const auto planner = testing::makeSetUp<BTITstar>(setup, all);
  const bool kNearest = params.at("connection") == "k-nearest";
  double previous = std::numeric_limits<double>::infinity();
  for (unsigned int batch = 1; batch <= set.batches; ++batch) {
    planner->setMaxBatches(batch);
    planner->solve(kNever);
    const std::size_t n = planner->vertexCount();
    const auto state = [&](std::size_t i) { return planner->vertexState(i); };
    std::vector<std::vector<bool>> near;
    if (kNearest) near = testing::symmetricKNearest(n, state, planner->lastK(), si);
    const double radius = planner->lastRadius();
    const testing::ShortestPath optimum = testing::graphDijkstra(
        n, state,
        [&](std::size_t v, std::size_t y) {
          return kNearest ? near[v][y] : si->distance(state(v), state(y)) <= radius;
        },
        0, 1, [&](std::size_t v, std::size_t y) { return edges.cost(state(v), state(y)); },
        [&](std::size_t v, std::size_t y) { return edges.valid(state(v), state(y)); });
    const double expected = std::min(previous, optimum.cost);
    const double cost = planner->bestCost();
    SCOPED_TRACE("batch " + std::to_string(batch));
    ++tally.batchesCompared;
    if (std::isfinite(expected)) {
      EXPECT_NEAR(cost, expected, 1e-9 * expected);
    } else {
      EXPECT_FALSE(std::isfinite(cost));
    }
    if (countVacuity && optimum.cost < previous) {
      if (std::isfinite(previous)) ++tally.improvedWithIncumbent;
      int edgeCount = 0;
      for (std::size_t v = 1; v != 0; v = optimum.parent[v]) ++edgeCount;
      if (edgeCount >= 3) ++tally.deepOptima;
    }
    previous = std::min(previous, cost);
  }
  if (countVacuity && planner->liveVertexCount() < planner->vertexCount()) ++tally.prunedSets;
  tally.checks[params.at("edge_evaluation")] +=
      std::stoull(planner->getPlannerProgressProperties().at("collision checks INTEGER")());
  // Only reported improvements reach the list; its last entry is the incumbent.
  if (std::isfinite(previous)) {
    EXPECT_FALSE(reported.empty());
    if (!reported.empty()) {
      EXPECT_NEAR(reported.back(), previous, 1e-12 * previous);
    }
  }
  pdef->setIntermediateSolutionCallback(nullptr);
  return std::isfinite(previous);
}

class BTITstarBatchOracle : public ::testing::TestWithParam<Group> {};

TEST_P(BTITstarBatchOracle, EveryBatchEqualsDijkstraOnItsValidGraphInEveryMode) {
  const Group& group = GetParam();
  const auto problem = group.problem();
  // The registry's sound policies (isSound()): exhaustive, meet-safe and mm built in, and any
  // sound policy added to the registry.
  const std::vector<std::string> soundPolicies = btitstar::soundTerminationPolicyNames();
  ASSERT_FALSE(soundPolicies.empty());
  Tally tally;
  for (const SampleSet& set : group.sets) {
    AdapterOptions options;
    options.sampler.seed = set.seed;
    // One setup per sample set: every planner built on it draws the same sample sequence (the
    // sampler is seeded per allocation), and the steering cache serves all of them.
    KinodynamicSetup setup(problem, options);
    EdgeOracle edges(setup.spaceInformation(), setup.objective());
    bool solved = true;
    for (const char* connection : {"r-disc", "k-nearest"}) {
      for (const char* reuse : {"restart", "persist"}) {
        for (const char* evaluation : {"eager", "lazy"}) {
          for (const std::string& policy : soundPolicies) {
            SCOPED_TRACE(group.name + " seed " + std::to_string(set.seed) + " " + connection + " " +
                         reuse + " " + evaluation + " " + policy);
            const bool first = std::string(reuse) == "restart" &&
                               std::string(evaluation) == "eager" &&
                               policy == soundPolicies.front();
            solved = runAndCompare(setup, edges, set,
                                   {{"termination", policy},
                                    {"tree_reuse", reuse},
                                    {"edge_evaluation", evaluation},
                                    {"connection", connection}},
                                   first, tally) &&
                     solved;
          }
        }
      }
    }
    EXPECT_TRUE(solved) << "seed " << set.seed << " is not a solvable sample set";
    if (solved) ++tally.setsSolved;
  }
  std::printf(
      "%s: %zu sample sets, %d batches compared, %d improved an incumbent, %d new optima "
      "with >= 3 edges, %d (set, connection) runs pruned; collision checks eager %llu, lazy %llu\n",
      group.name.c_str(), group.sets.size(), tally.batchesCompared, tally.improvedWithIncumbent,
      tally.deepOptima, tally.prunedSets, static_cast<unsigned long long>(tally.checks["eager"]),
      static_cast<unsigned long long>(tally.checks["lazy"]));
  // Guards against a vacuous test: the sets are solved, batches improve an existing incumbent,
  // pruning happens, and the optima are real paths, not the direct edge or one detour vertex.
  EXPECT_EQ(tally.setsSolved, static_cast<int>(group.sets.size()));
  EXPECT_GE(tally.deepOptima, group.minimumDeepOptima);
  EXPECT_GE(tally.improvedWithIncumbent, static_cast<int>(group.sets.size()) / 2);
  EXPECT_GE(tally.prunedSets, static_cast<int>(group.sets.size()) / 2);
}

std::vector<SampleSet> seeds(std::initializer_list<std::uint32_t> list, unsigned int samples,
                             unsigned int batches) {
  std::vector<SampleSet> sets;
  for (std::uint32_t seed : list) sets.push_back({seed, samples, batches});
  return sets;
}

INSTANTIATE_TEST_SUITE_P(
    DoubleIntegrator, BTITstarBatchOracle,
    ::testing::Values(Group{"detour", [] { return load(testing::kDetourDi); },
                            seeds({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}, 40, 4), 20},
                      Group{"free_space", testing::freeSpaceDi,
                            seeds({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 30, 4), 20},
                      Group{"pillar", pillar, seeds({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 40, 4), 15}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace btit::planners
