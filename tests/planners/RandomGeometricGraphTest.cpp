// The random geometric graph BTIT* and EIT* share: stable ids with tombstones, symmetric
// neighbour sets in both modes (r-disc equal to a distance scan), pruned vertices gone from
// every set, and check records that check each rank of an edge once.
#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/MotionChecks.h"
#include "algorithms/planners/RandomGeometricGraph.h"
#include "tests/algorithms/TestSupport.h"
#include "tests/planners/PlannerTestSupport.h"

namespace btit::planners {
namespace {

namespace ob = ompl::base;
using algorithms::kinodynamic::AdapterOptions;
using algorithms::kinodynamic::KinodynamicSetup;
using VertexId = RandomGeometricGraph::VertexId;

const ob::PlannerTerminationCondition kNever([] { return false; });

struct Fixture {
  explicit Fixture(bool kNearest)
      : setup(algorithms::loadProblem(algorithms::testing::sourcePath(testing::kDetourDi)),
              [] {
                AdapterOptions options;
                options.sampler.seed = 11;
                return options;
              }()),
        checks(setup.spaceInformation(), 200),
        graph(setup.spaceInformation(), setup.objective(), setup.problemDefinition(), true) {
    graph.setUseKNearest(kNearest);
    graph.setChecks(&checks);
    const auto pdef = setup.problemDefinition();
    const auto si = setup.spaceInformation();
    graph.addRoot(si->cloneState(pdef->getStartState(0)));
    graph.addRoot(si->cloneState(pdef->getGoal()->as<ob::GoalState>()->getState()));
  }
  KinodynamicSetup setup;
  MotionChecks checks;
  RandomGeometricGraph graph;
};

void expectSymmetric(RandomGeometricGraph& graph) {
  int pairs = 0;
  for (VertexId v = 0; v < graph.vertexCount(); ++v) {
    if (graph.state(v) == nullptr) continue;
    const std::vector<VertexId> near = graph.neighbours(v);
    EXPECT_EQ(std::count(near.begin(), near.end(), v), 0);
    for (VertexId y : near) {
      ASSERT_NE(graph.state(y), nullptr) << "tombstone " << y << " is a neighbour of " << v;
      const auto& back = graph.neighbours(y);
      EXPECT_NE(std::find(back.begin(), back.end(), v), back.end()) << v << " -> " << y;
      ++pairs;
    }
  }
  EXPECT_GT(pairs, 0);
}

TEST(RandomGeometricGraph, IdsAreStablePrunedVerticesVanishAndNeighboursAreSymmetric) {
  for (const bool kNearest : {false, true}) {
    SCOPED_TRACE(kNearest ? "k-nearest" : "r-disc");
    Fixture f(kNearest);
    RandomGeometricGraph& graph = f.graph;
    ASSERT_TRUE(graph.sampleBatch(80, std::numeric_limits<double>::infinity(), kNever));
    const auto first = graph.commitBatch(std::numeric_limits<double>::infinity());
    ASSERT_EQ(first.size(), 80u);
    EXPECT_EQ(first.front(), 2u);
    expectSymmetric(graph);
    const auto si = f.setup.spaceInformation();
    if (!kNearest) {
      // r-disc: exactly the vertices within the radius.
      for (VertexId v = 0; v < graph.vertexCount(); ++v) {
        std::set<VertexId> scan;
        for (VertexId y = 0; y < graph.vertexCount(); ++y) {
          if (y != v && si->distance(graph.state(v), graph.state(y)) <= graph.radius()) {
            scan.insert(y);
          }
        }
        const auto& near = graph.neighbours(v);
        EXPECT_EQ(std::set<VertexId>(near.begin(), near.end()), scan) << v;
      }
    } else {
      const auto scan = testing::symmetricKNearest(
          graph.vertexCount(), [&](std::size_t i) { return graph.state(static_cast<VertexId>(i)); },
          graph.k(), si);
      for (VertexId v = 0; v < graph.vertexCount(); ++v) {
        const auto& near = graph.neighbours(v);
        EXPECT_EQ(near.size(),
                  static_cast<std::size_t>(std::count(scan[v].begin(), scan[v].end(), true)));
        for (VertexId y : near) EXPECT_TRUE(scan[v][y]);
      }
    }
    // Prune the odd ids: they become tombstones, the others keep their ids and states.
    std::vector<const ob::State*> before;
    for (VertexId v = 0; v < graph.vertexCount(); ++v) before.push_back(graph.state(v));
    const auto removed = graph.prune([](VertexId v) { return v % 2 == 1; });
    EXPECT_EQ(removed.size(), 40u);  // ids 3, 5, ..., 81 (the goal, 1, is a root)
    EXPECT_EQ(graph.liveCount(), 42u);
    EXPECT_EQ(graph.vertexCount(), 82u);
    for (VertexId v = 0; v < graph.vertexCount(); ++v) {
      if (v % 2 == 1 && v != 1) {
        EXPECT_EQ(graph.state(v), nullptr);
      } else {
        EXPECT_EQ(graph.state(v), before[v]);
      }
    }
    expectSymmetric(graph);  // no tombstone left in a cached set
    ASSERT_TRUE(graph.sampleBatch(30, std::numeric_limits<double>::infinity(), kNever));
    const auto second = graph.commitBatch(std::numeric_limits<double>::infinity());
    EXPECT_EQ(second.front(), 82u) << "ids are never reused";
    expectSymmetric(graph);
  }
}

// r-disc sets brought up to date from the last batch's (old members' kept distances, a scan of
// the vertices added since) equal a scan of every vertex with the space's own distance, batch
// after batch and across pruning: the graph measures distances on its own copy of the states'
// values, and they must be the space's.
TEST(RandomGeometricGraph, RDiscSetsKeptAcrossBatchesEqualADistanceScan) {
  Fixture f(false);
  RandomGeometricGraph& graph = f.graph;
  const auto si = f.setup.spaceInformation();
  double previousRadius = std::numeric_limits<double>::infinity();
  int updatedSets = 0;  // sets of an earlier batch brought up to date under a smaller radius
  for (int batch = 0; batch < 5; ++batch) {
    ASSERT_TRUE(graph.sampleBatch(60, std::numeric_limits<double>::infinity(), kNever));
    graph.commitBatch(std::numeric_limits<double>::infinity());
    if (batch == 2) graph.prune([](VertexId v) { return v % 4 == 0; });
    const bool shrank = graph.radius() <= previousRadius;  // earlier sets are brought up to date
    for (VertexId v = 0; v < graph.vertexCount(); ++v) {
      if (graph.state(v) == nullptr) continue;
      std::set<VertexId> scan;
      for (VertexId y = 0; y < graph.vertexCount(); ++y) {
        if (y != v && graph.state(y) != nullptr &&
            si->distance(graph.state(v), graph.state(y)) <= graph.radius()) {
          scan.insert(y);
        }
      }
      const auto& near = graph.neighbours(v);
      EXPECT_EQ(near.size(), scan.size()) << "batch " << batch << ", vertex " << v;
      EXPECT_EQ(std::set<VertexId>(near.begin(), near.end()), scan) << "batch " << batch;
      if (batch > 0 && shrank && v < static_cast<VertexId>(2 + 60 * batch)) ++updatedSets;
    }
    previousRadius = graph.radius();
  }
  EXPECT_GT(updatedSets, 150);
}

// k-nearest sets kept across batches (each vertex's own nearest list measured against the
// vertices added since, GNAT asked only for new vertices and for lists that pruning or a larger
// k left too short) equal the symmetric k-nearest sets of a scan over every live vertex with
// the space's own distance, batch after batch, across prunes that remove list members and
// while k grows. Counted: lists that were kept (no GNAT query), and kept lists at a commit whose
// k had grown, so that neither path can pass vacuously.
TEST(RandomGeometricGraph, KNearestSetsKeptAcrossBatchesEqualAScan) {
  Fixture f(true);
  RandomGeometricGraph& graph = f.graph;
  const auto si = f.setup.spaceInformation();
  const auto state = [&](std::size_t i) { return graph.state(static_cast<VertexId>(i)); };
  std::size_t keptLists = 0, keptWhileKGrew = 0, prunedMembers = 0;
  unsigned int previousK = 0;
  for (int batch = 0; batch < 12; ++batch) {
    if (batch == 4) prunedMembers += graph.prune([](VertexId v) { return v % 4 == 0; }).size();
    if (batch == 8) prunedMembers += graph.prune([](VertexId v) { return v % 3 == 1; }).size();
    ASSERT_TRUE(graph.sampleBatch(40, std::numeric_limits<double>::infinity(), kNever));
    const std::size_t oldLive = graph.liveCount();
    const std::uint64_t callsBefore = graph.nearestCalls();
    graph.commitBatch(std::numeric_limits<double>::infinity());
    const std::uint64_t queried = graph.nearestCalls() - callsBefore;
    // Every new vertex is queried; the old ones not queried kept their lists.
    ASSERT_GE(queried, 40u);
    const std::size_t kept = oldLive - std::min<std::size_t>(oldLive, queried - 40);
    if (batch > 0) {
      keptLists += kept;
      if (graph.k() > previousK) keptWhileKGrew += kept;
    }
    previousK = graph.k();
    const auto scan = testing::symmetricKNearest(graph.vertexCount(), state, graph.k(), si);
    for (VertexId v = 0; v < graph.vertexCount(); ++v) {
      if (graph.state(v) == nullptr) continue;
      // The kept list itself: v's nearest live vertices, a prefix of a scan by distance, at
      // least k + 1 long unless it holds every live vertex (its tail is what a larger k uses).
      std::vector<std::pair<double, VertexId>> byDistance;
      for (VertexId y = 0; y < graph.vertexCount(); ++y) {
        if (graph.state(y) != nullptr) byDistance.push_back({si->distance(state(v), state(y)), y});
      }
      std::sort(byDistance.begin(), byDistance.end());
      const auto list = graph.nearestList(v);
      ASSERT_TRUE(list.size() >= graph.k() + 1u || list.size() == byDistance.size())
          << "batch " << batch << ", vertex " << v;
      ASSERT_LE(list.size(), byDistance.size());
      for (std::size_t i = 0; i < list.size(); ++i) {
        EXPECT_EQ(list[i], byDistance[i].second)
            << "batch " << batch << ", vertex " << v << ", " << i;
      }
      const auto& near = graph.neighbours(v);
      std::set<VertexId> expected;
      for (VertexId y = 0; y < graph.vertexCount(); ++y) {
        if (scan[v][y]) expected.insert(y);
      }
      EXPECT_EQ(std::set<VertexId>(near.begin(), near.end()), expected)
          << "batch " << batch << ", vertex " << v << ", k " << graph.k();
    }
  }
  EXPECT_GT(prunedMembers, 100u);
  EXPECT_GT(keptLists, 1000u);
  EXPECT_GT(keptWhileKGrew, 100u);
}

// Pruning drops exactly the records that involve a pruned vertex (both directions), found
// through the per-vertex partner lists rather than a sweep over every record, and keeps every
// other record with its contents; pruning twice, and pruning after new records, stays exact.
TEST(RandomGeometricGraph, PruningDropsExactlyTheRecordsOfPrunedVertices) {
  Fixture f(false);
  RandomGeometricGraph& graph = f.graph;
  ASSERT_TRUE(graph.sampleBatch(60, std::numeric_limits<double>::infinity(), kNever));
  graph.commitBatch(std::numeric_limits<double>::infinity());
  // Records of every neighbour pair in one direction, and of a third of them both ways.
  std::set<std::pair<VertexId, VertexId>> pairs;
  for (VertexId v = 0; v < graph.vertexCount(); ++v) {
    for (VertexId y : graph.neighbours(v)) {
      if (v < y || (v + y) % 3 == 0) {
        graph.record(v, y).heuristic = 1000.0 * v + y;
        pairs.insert({v, y});
      }
    }
  }
  ASSERT_GT(pairs.size(), 200u);
  ASSERT_EQ(graph.recordCount(), pairs.size());
  const auto expectExactly = [&](const char* when) -> std::size_t {
    std::size_t kept = 0;
    for (const auto& [a, b] : pairs) {
      const bool live = graph.state(a) != nullptr && graph.state(b) != nullptr;
      const auto* entry = graph.findRecord(a, b);
      if (!live) {
        EXPECT_EQ(entry, nullptr) << when << ": " << a << " -> " << b;
        continue;
      }
      ++kept;
      EXPECT_NE(entry, nullptr) << when << ": " << a << " -> " << b;
      if (entry != nullptr) {
        EXPECT_EQ(entry->heuristic, 1000.0 * a + b) << when;
      }
    }
    EXPECT_EQ(graph.recordCount(), kept) << when;
    return kept;
  };
  graph.prune([](VertexId v) { return v % 3 == 0; });
  const std::size_t afterFirst = expectExactly("first prune");
  EXPECT_LT(afterFirst, pairs.size());
  for (VertexId v = 0; v < graph.vertexCount(); ++v) {
    if (graph.state(v) == nullptr) continue;
    for (VertexId y : graph.neighbours(v)) {
      if (pairs.insert({y, v}).second) graph.record(y, v).heuristic = 1000.0 * y + v;
    }
  }
  graph.prune([](VertexId v) { return v % 4 == 1; });
  EXPECT_GT(expectExactly("second prune"), 0u);
}

TEST(RandomGeometricGraph, CheckRecordsCheckEveryRankOfAnEdgeOnce) {
  Fixture f(false);
  RandomGeometricGraph& graph = f.graph;
  ASSERT_TRUE(graph.sampleBatch(40, std::numeric_limits<double>::infinity(), kNever));
  graph.commitBatch(std::numeric_limits<double>::infinity());
  int validEdges = 0, invalidEdges = 0;
  for (VertexId v = 0; v < graph.vertexCount(); ++v) {
    for (VertexId y : graph.neighbours(v)) {
      EXPECT_FALSE(graph.knownValidity(v, y).has_value());
      // A sparse prefix first, then the rest: together each of the N states exactly once.
      const std::uint64_t before = f.checks.stateChecks();
      const int first = graph.checkRanks(v, y, 0, 5);
      const bool valid = first == 5 && graph.checkFully(v, y);
      const std::uint64_t used = f.checks.stateChecks() - before;
      EXPECT_LE(used, 200u);
      if (valid) {
        EXPECT_EQ(used, 200u);
        ++validEdges;
      } else {
        ++invalidEdges;
      }
      EXPECT_EQ(graph.knownValidity(v, y), std::optional<bool>(valid));
      EXPECT_EQ(valid, f.setup.spaceInformation()->checkMotion(graph.state(v), graph.state(y)));
      // Known: no further state is checked.
      const std::uint64_t again = f.checks.stateChecks();
      EXPECT_EQ(graph.checkFully(v, y), valid);
      EXPECT_EQ(f.checks.stateChecks(), again);
    }
  }
  EXPECT_GT(validEdges, 0);
  EXPECT_GT(invalidEdges, 0);
}

TEST(RandomGeometricGraph, OnAGeometricSpaceARecordIsCompleteAtItsEdgesOwnNumberOfStates) {
  // R^2 with a disc obstacle and OMPL's DiscreteMotionValidator: N(a, b) is the space's
  // validSegmentCount of the edge, so edges of different lengths have different N, and an edge
  // is known valid exactly when its own N states were checked (and OMPL's checkMotion agrees).
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) {
    const double* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return std::hypot(x[0] - 0.5, x[1] - 0.5) > 0.2;
  });
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = 0.1, start[1] = 0.1, goal[0] = 0.9, goal[1] = 0.9;
  pdef->setStartAndGoalStates(start, goal);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  MotionChecks checks(si, 200);
  ASSERT_EQ(checks.statesPerEdge(), 0);  // per edge
  RandomGeometricGraph graph(si, pdef->getOptimizationObjective(), pdef, true);
  graph.setChecks(&checks);
  graph.addRoot(si->cloneState(start.get()));
  graph.addRoot(si->cloneState(goal.get()));
  ASSERT_TRUE(graph.sampleBatch(40, std::numeric_limits<double>::infinity(), kNever));
  graph.commitBatch(std::numeric_limits<double>::infinity());
  int validEdges = 0, invalidEdges = 0;
  std::set<int> sizes;
  for (VertexId v = 0; v < graph.vertexCount(); ++v) {
    for (VertexId y : graph.neighbours(v)) {
      const int n = static_cast<int>(space->validSegmentCount(graph.state(v), graph.state(y)));
      EXPECT_EQ(graph.statesPerEdge(v, y), std::max(1, n));
      sizes.insert(n);
      const std::uint64_t before = checks.stateChecks();
      const int first = graph.checkRanks(v, y, 0, 2);
      const bool valid = first == std::min(2, n) && graph.checkFully(v, y);
      const std::uint64_t used = checks.stateChecks() - before;
      EXPECT_LE(used, static_cast<std::uint64_t>(n));
      if (valid) {
        EXPECT_EQ(used, static_cast<std::uint64_t>(n));
        ++validEdges;
      } else {
        ++invalidEdges;
      }
      EXPECT_EQ(graph.knownValidity(v, y), std::optional<bool>(valid));
      EXPECT_EQ(valid, si->checkMotion(graph.state(v), graph.state(y)));
      const std::uint64_t again = checks.stateChecks();
      EXPECT_EQ(graph.checkFully(v, y), valid);
      EXPECT_EQ(checks.stateChecks(), again);
    }
  }
  EXPECT_GT(validEdges, 0);
  EXPECT_GT(invalidEdges, 0);
  EXPECT_GT(sizes.size(), 5u);  // many different N
}

TEST(RandomGeometricGraph, TheReferenceRadiusIsPrmStarsTimesTwoToTheOneOverDOverTwo) {
  // The BTIT* authors' code puts PRM*'s 2 inside the root; on the same samples the radius
  // shrinks by 2^(1/d) / 2 and every neighbour set is the distance scan at that radius.
  Fixture prm(false);
  Fixture reference(false);
  reference.graph.setReferenceRadius(true);
  const double inf = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(prm.graph.sampleBatch(80, inf, kNever));
  ASSERT_TRUE(reference.graph.sampleBatch(80, inf, kNever));
  prm.graph.commitBatch(inf);
  reference.graph.commitBatch(inf);
  const double d = static_cast<double>(prm.setup.spaceInformation()->getStateDimension());
  ASSERT_TRUE(std::isfinite(prm.graph.radius()));
  EXPECT_NEAR(reference.graph.radius() / prm.graph.radius(), std::pow(2.0, 1.0 / d) / 2.0, 1e-12);
  const auto si = reference.setup.spaceInformation();
  std::size_t prmPairs = 0;
  std::size_t referencePairs = 0;
  for (VertexId v = 0; v < reference.graph.vertexCount(); ++v) {
    std::set<VertexId> scan;
    for (VertexId y = 0; y < reference.graph.vertexCount(); ++y) {
      if (y != v && si->distance(reference.graph.state(v), reference.graph.state(y)) <=
                        reference.graph.radius()) {
        scan.insert(y);
      }
    }
    const auto& near = reference.graph.neighbours(v);
    EXPECT_EQ(std::set<VertexId>(near.begin(), near.end()), scan) << v;
    referencePairs += near.size();
    prmPairs += prm.graph.neighbours(v).size();
  }
  // Same seed, same samples: the smaller radius must drop some neighbours, and keep some.
  EXPECT_GT(referencePairs, 0u);
  EXPECT_LT(referencePairs, prmPairs);
}

}  // namespace
}  // namespace btit::planners
