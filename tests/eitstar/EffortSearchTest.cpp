// The EIT* search core on explicit graphs: exhaustive optimality against a directed Dijkstra, and
// the unit-testable properties of EIT_SPEC Sec. 6 (one test per property, named after it).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <queue>
#include <random>
#include <set>

#include "algorithms/eitstar/EffortSearch.h"
#include "common/ShortestPaths.h"
#include "tests/support/ExplicitEffortGraph.h"

namespace btit::eitstar {
namespace {

using Edge = ExplicitEffortGraph::Edge;

// Directed Dijkstra from sources over edges accepted by usable, priced by the graph's true cost.
// transpose: run on reversed edges (cost-to-go to the sources).
std::vector<double> dijkstra(const ExplicitEffortGraph& graph, const std::vector<VertexId>& sources,
                             const std::function<bool(VertexId, VertexId)>& usable,
                             bool transpose = false) {
  std::vector<std::vector<std::pair<VertexId, double>>> out(graph.vertexCount());
  for (const auto& [a, b] : graph.directedEdges()) {
    if (!usable(a, b)) continue;
    const double c = graph.edge(a, b).cost;
    if (transpose) {
      out[b].push_back({a, c});
    } else {
      out[a].push_back({b, c});
    }
  }
  return btit::dijkstra(
             graph.vertexCount(), std::vector<std::size_t>(sources.begin(), sources.end()),
             [&](std::size_t v, const auto& visit) {
               for (const auto& [y, c] : out[v]) visit(y, c);
             },
             kEveryArcValid)
      .distance;
}

double optimum(const ExplicitEffortGraph& graph) {
  const auto d =
      dijkstra(graph, graph.starts(), [&](VertexId a, VertexId b) { return graph.valid(a, b); });
  double best = kInfinity;
  for (VertexId goal : graph.goals()) best = std::min(best, d[goal]);
  return best;
}

// A random directed instance: points in the unit square, pairs within radius connected, each
// direction with its own cost d (1 + U[0, 1]) (so c(a => b) != c(b => a)), E in [1, 16], and a
// 25% chance of one invalid rank. h^ is the Euclidean distance (admissible, a metric).
struct Instance {
  ExplicitEffortGraph graph;
  std::vector<std::array<double, 2>> points;
};

Instance randomInstance(std::uint32_t seed, std::size_t n, double radius,
                        double invalidShare = 0.25) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Instance instance;
  instance.graph = ExplicitEffortGraph(n);
  for (std::size_t i = 0; i < n; ++i) instance.points.push_back({unit(rng), unit(rng)});
  instance.points[0] = {0.05, 0.05};
  instance.points[1] = {0.95, 0.95};
  const auto distance = [points = instance.points](VertexId a, VertexId b) {
    return std::hypot(points[a][0] - points[b][0], points[a][1] - points[b][1]);
  };
  const auto makeEdge = [&](double d) {
    Edge e;
    e.cost = d * (1.0 + unit(rng));
    e.checks = 1 + static_cast<int>(rng() % 16);
    if (unit(rng) < invalidShare) e.invalidRanks = {static_cast<int>(rng() % e.checks)};
    return e;
  };
  for (VertexId a = 0; a < n; ++a) {
    for (VertexId b = a + 1; b < n; ++b) {
      const double d = distance(a, b);
      if (d <= radius) {
        const Edge ab = makeEdge(d);
        instance.graph.connect(a, b, ab, makeEdge(d));
      }
    }
  }
  instance.graph.setStarts({0});
  instance.graph.setGoals({1});
  instance.graph.setHeuristic(distance);
  return instance;
}

// Runs batches of search until it asks for a new batch; checks bookkeeping after every step.
void exhaust(EffortSearch& search, std::size_t maxSteps = 1000000) {
  for (std::size_t i = 0; i < maxSteps; ++i) {
    if (search.iterate() == EffortSearch::Step::NeedsBatch) return;
    std::string why;
    ASSERT_TRUE(search.consistent(&why)) << why << " after step " << i;
  }
  FAIL() << "search did not finish";
}

double pathCost(ExplicitEffortGraph& graph, const std::vector<VertexId>& path) {
  double cost = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) cost += graph.edge(path[i - 1], path[i]).cost;
  return cost;
}

TEST(ExhaustiveOptimality, EqualsDirectedDijkstraOnRandomAsymmetricGraphs) {
  int solvable = 0;
  for (std::uint32_t seed = 1; seed <= 150; ++seed) {
    for (bool inadmissibleEstimate : {false, true}) {
      Instance instance = randomInstance(seed, 30, 0.35);
      ExplicitEffortGraph& graph = instance.graph;
      if (inadmissibleEstimate) {
        // e^ = the true cost on edges: a best estimate above h^ exercises the focal rule.
        graph.setEstimate([&graph, points = instance.points](VertexId a, VertexId b) {
          const auto n = graph.neighbours(a);
          if (std::find(n.begin(), n.end(), b) != n.end()) return graph.edge(a, b).cost;
          return std::hypot(points[a][0] - points[b][0], points[a][1] - points[b][1]);
        });
      }
      EffortSearch search(graph);
      search.startBatch();
      exhaust(search);
      const double expected = optimum(graph);
      SCOPED_TRACE("seed " + std::to_string(seed) + (inadmissibleEstimate ? " e=c" : " e=h"));
      if (std::isfinite(expected)) {
        ++solvable;
        EXPECT_NEAR(search.bestCost(), expected, 1e-9 * expected);
        EXPECT_NEAR(pathCost(graph, search.bestPath()), search.bestCost(), 1e-9 * expected);
        // Optimum needs asymmetry: the reversed direction's costs give a different answer.
      } else {
        EXPECT_FALSE(std::isfinite(search.bestCost()));
      }
    }
  }
  EXPECT_GT(solvable, 150);  // most instances connect start and goal: the test is not vacuous
}

TEST(ExhaustiveOptimality, OptimumNeedsTheCheaperDirection) {
  // 0 -> 2 -> 1 is cheap only in that direction; 2 -> 0 and 1 -> 2 are expensive. The direct
  // edge 0 -> 1 costs 3. Treating edges as symmetric with the reverse costs would pick 0 -> 1.
  ExplicitEffortGraph graph(3);
  graph.connect(0, 2, Edge{1.0, 4, {}}, Edge{5.0, 4, {}});
  graph.connect(2, 1, Edge{1.0, 4, {}}, Edge{5.0, 4, {}});
  graph.connect(0, 1, Edge{3.0, 4, {}}, Edge{3.0, 4, {}});
  graph.setStarts({0});
  graph.setGoals({1});
  graph.setHeuristic([](VertexId a, VertexId b) { return a == b ? 0.0 : 1.0; });
  EffortSearch search(graph);
  search.startBatch();
  exhaust(search);
  EXPECT_DOUBLE_EQ(search.bestCost(), 2.0);
  EXPECT_EQ(search.bestPath(), (std::vector<VertexId>{0, 2, 1}));
}

TEST(ExhaustiveOptimality, BatchesKeepTheTreeAndReachTheOptimumOfTheGrownGraph) {
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    Instance full = randomInstance(seed, 40, 0.3);
    // Batch 1: only the first 20 vertices; batch 2: all of them (same edges).
    ExplicitEffortGraph graph(20);
    graph.setStarts({0});
    graph.setGoals({1});
    graph.setHeuristic([points = full.points](VertexId a, VertexId b) {
      return std::hypot(points[a][0] - points[b][0], points[a][1] - points[b][1]);
    });
    const auto edges = full.graph.directedEdges();
    const auto connectAll = [&](VertexId limit) {
      for (const auto& [a, b] : edges) {
        if (a < b && a < limit && b < limit) {
          graph.connect(a, b, full.graph.edge(a, b), full.graph.edge(b, a));
        }
      }
    };
    connectAll(20);
    EffortSearch search(graph);
    std::vector<double> reported;
    search.setSolutionCallback(
        [&](double cost, const std::vector<VertexId>&) { reported.push_back(cost); });
    search.startBatch();
    exhaust(search);
    const double first = optimum(graph);
    if (std::isfinite(first)) {
      EXPECT_NEAR(search.bestCost(), first, 1e-9 * first);
    }
    while (graph.vertexCount() < 40) graph.addVertex();
    connectAll(40);
    search.startBatch();
    exhaust(search);
    const double second = optimum(graph);
    SCOPED_TRACE("seed " + std::to_string(seed));
    if (std::isfinite(second)) {
      EXPECT_NEAR(search.bestCost(), second, 1e-9 * second);
    }
    for (std::size_t i = 1; i < reported.size(); ++i) EXPECT_LT(reported[i], reported[i - 1]);
    // Every edge's ranks were evaluated at most once over both batches.
    for (const auto& [a, b] : graph.directedEdges()) {
      for (int n : graph.rankEvaluations(a, b)) EXPECT_LE(n, 1);
    }
  }
}

TEST(NoUncheckedEdge, EveryPathEdgeHadEveryRankCheckedExactlyOnceAndNoneOutsideTheEdge) {
  int paths = 0;
  for (std::uint32_t seed = 200; seed < 260; ++seed) {
    Instance instance = randomInstance(seed, 30, 0.35);
    EffortSearch search(instance.graph);
    search.startBatch();
    exhaust(search);
    EXPECT_EQ(instance.graph.uncheckedCostQueries(), 0);
    for (const auto& call : instance.graph.checkLog()) {
      const int full = instance.graph.fullChecks(call.a, call.b);
      EXPECT_TRUE(call.begin >= 0 && call.begin < call.end && call.end <= full);
    }
    const auto& path = search.bestPath();
    if (!path.empty()) ++paths;
    for (std::size_t i = 1; i < path.size(); ++i) {
      for (int n : instance.graph.rankEvaluations(path[i - 1], path[i])) EXPECT_EQ(n, 1);
      EXPECT_TRUE(instance.graph.valid(path[i - 1], path[i]));
    }
  }
  EXPECT_GT(paths, 40);
}

TEST(DirectionsAreIndependent, InvalidForwardDirectionLeavesTheReverseDirectionUntouched) {
  // Start 0, goal 1; 0 => 1 is invalid, 1 => 0 valid; the only path goes 0 => 2 => 1, and 2 => 0
  // is invalid while 0 => 2 is valid.
  ExplicitEffortGraph graph(3);
  graph.connect(0, 1, Edge{1.0, 8, {5}}, Edge{1.0, 8, {}});
  graph.connect(0, 2, Edge{1.0, 8, {}}, Edge{1.0, 8, {0}});
  graph.connect(2, 1, Edge{1.0, 8, {}}, Edge{1.0, 8, {}});
  graph.setStarts({0});
  graph.setGoals({1});
  EffortSearch search(graph);
  search.startBatch();
  exhaust(search);
  EXPECT_DOUBLE_EQ(search.bestCost(), 2.0);
  EXPECT_EQ(search.record(0, 1).status, EdgeStatus::Blacklisted);
  // Nobody needed 1 => 0 or 2 => 0: their records are untouched by the failures of the other
  // direction, and 2's reverse parent is the goal (2 => 1), not affected either.
  EXPECT_EQ(search.record(1, 0).status, EdgeStatus::Unknown);
  EXPECT_EQ(search.record(1, 0).checksDone, 0);
  EXPECT_EQ(search.record(0, 2).status, EdgeStatus::Whitelisted);
  EXPECT_EQ(search.reverseParent(2), 1u);
}

TEST(DirectionsAreIndependent, APathUsingTheValidReverseOfAnInvalidEdgeIsFound) {
  // 0 (start), 1 (goal), 2, 3: 2 => 3 valid, 3 => 2 invalid; the path is 0 => 2 => 3 => 1.
  ExplicitEffortGraph graph(4);
  graph.connect(0, 2, Edge{1.0, 4, {}}, Edge{1.0, 4, {}});
  graph.connect(2, 3, Edge{1.0, 4, {}}, Edge{1.0, 4, {1}});
  graph.connect(3, 1, Edge{1.0, 4, {}}, Edge{1.0, 4, {}});
  graph.setStarts({0});
  graph.setGoals({1});
  EffortSearch search(graph);
  search.startBatch();
  exhaust(search);
  EXPECT_EQ(search.bestPath(), (std::vector<VertexId>{0, 2, 3, 1}));
  EXPECT_NE(search.record(3, 2).status, EdgeStatus::Whitelisted);
}

TEST(MonotoneCost, ImprovementsStrictlyDecreaseAndMatchTheirPaths) {
  for (std::uint32_t seed = 300; seed < 340; ++seed) {
    Instance instance = randomInstance(seed, 40, 0.3, 0.1);
    EffortSearch search(instance.graph);
    std::vector<double> costs;
    search.setSolutionCallback([&](double cost, const std::vector<VertexId>& path) {
      EXPECT_NEAR(pathCost(instance.graph, path), cost, 1e-9 * cost);
      EXPECT_EQ(path.front(), 0u);
      EXPECT_EQ(path.back(), 1u);
      costs.push_back(cost);
    });
    search.startBatch();
    exhaust(search);
    for (std::size_t i = 1; i < costs.size(); ++i) EXPECT_LT(costs[i], costs[i - 1]);
    if (!costs.empty()) {
      EXPECT_EQ(costs.back(), search.bestCost());
    }
  }
}

TEST(AdmissibleReverseValues, ClosedStatesNeverOverestimateTheirCostToGoWhenReverseSuspends) {
  int suspensions = 0;
  for (std::uint32_t seed = 400; seed < 440; ++seed) {
    Instance instance = randomInstance(seed, 30, 0.35);
    ExplicitEffortGraph& graph = instance.graph;
    EffortSearch search(graph);
    search.startBatch();
    EffortSearch::Step previous = EffortSearch::Step::Reverse;
    for (int i = 0; i < 100000; ++i) {
      // A forward step right after a reverse one: the reverse search has suspended.
      const bool suspended = previous == EffortSearch::Step::Reverse && !search.continueReverse() &&
                             search.continueForward();
      if (suspended) {
        ++suspensions;
        const auto toGo = dijkstra(
            graph, graph.goals(),
            [&](VertexId a, VertexId b) {
              return search.record(a, b).status != EdgeStatus::Blacklisted;
            },
            /*transpose=*/true);
        for (VertexId v = 0; v < graph.vertexCount(); ++v) {
          if (search.reverseClosed(v)) {
            EXPECT_LE(search.reverseCostToGo(v), toGo[v] * (1 + 1e-12)) << "vertex " << v;
          }
        }
      }
      previous = search.iterate();
      if (previous == EffortSearch::Step::NeedsBatch) break;
    }
  }
  EXPECT_GT(suspensions, 40);
}

// Start 0, goal 1; the cheap path 0 => 3 => 2 => 1 has 3 => 2 invalid at rank `invalid`, which a
// level-1 sparse check (rank 0) misses; 0 => 4 => 1 (cost 4) is valid. The reverse tree takes
// 3 => 2 (3's reverse parent is 2); the forward search then finds 3 => 2 invalid.
ExplicitEffortGraph sparseTrap(int invalid, int checks = 20) {
  ExplicitEffortGraph graph(5);
  graph.connect(0, 3, Edge{1.0, checks, {}}, Edge{1.0, checks, {}});
  graph.connect(3, 2, Edge{1.0, checks, {invalid}}, Edge{1.0, checks, {}});
  graph.connect(2, 1, Edge{1.0, checks, {}}, Edge{1.0, checks, {}});
  graph.connect(0, 4, Edge{2.0, checks, {}}, Edge{2.0, checks, {}});
  graph.connect(4, 1, Edge{2.0, checks, {}}, Edge{2.0, checks, {}});
  graph.setStarts({0});
  graph.setGoals({1});
  return graph;
}

TEST(SparseSchedule, LevelStartsAtOneGrowsTo2nPlus1OnAReverseTreeEdgeFailureAndResetsEachBatch) {
  ExplicitEffortGraph graph = sparseTrap(/*invalid=*/10);
  EffortSearch search(graph);
  search.startBatch();
  EXPECT_EQ(search.sparseLevel(), 1);
  exhaust(search);
  ASSERT_EQ(search.restarts().size(), 1u);
  const Restart& restart = search.restarts()[0];
  EXPECT_EQ(restart.u, 3u);
  EXPECT_EQ(restart.v, 2u);
  EXPECT_EQ(restart.levelAfter, 3);
  EXPECT_EQ(search.sparseLevel(), 3);
  EXPECT_DOUBLE_EQ(search.bestCost(), 4.0);  // only the dear path is left
  search.startBatch();
  EXPECT_EQ(search.sparseLevel(), 1);
}

TEST(SparseSchedule, FullValidationContinuesAfterTheSparseRanksAndRepeatsNone) {
  // 3 => 2 invalid at rank 2: level 1 checks rank 0, the forward search's full check goes on
  // from rank 1 and stops at rank 2.
  ExplicitEffortGraph graph = sparseTrap(/*invalid=*/2);
  EffortSearch search(graph);
  search.startBatch();
  exhaust(search);
  ASSERT_EQ(search.restarts().size(), 1u);
  EXPECT_EQ(search.restarts()[0].levelAfter, 3);
  // Ranks of 3 => 2: 0 (sparse), 1, 2 (full, stops at 2) and nothing twice.
  const auto evaluated = graph.rankEvaluations(3, 2);
  EXPECT_EQ(evaluated[0], 1);
  EXPECT_EQ(evaluated[1], 1);
  EXPECT_EQ(evaluated[2], 1);
  for (std::size_t r = 3; r < evaluated.size(); ++r) EXPECT_EQ(evaluated[r], 0);
  EXPECT_EQ(search.record(3, 2).checksDone, 3);
  EXPECT_EQ(search.record(3, 2).status, EdgeStatus::Blacklisted);
}

TEST(SparseSchedule, RestartsWhenTheFailedMotionIsTheReverseTreesOwn) {
  // 0 => 3 => 1 valid; 0 => 2 valid, 2 => 1 invalid at rank 7 (missed sparsely). The reverse
  // tree takes 2 => 1 (2's reverse parent is 1); the forward search finds 2 => 1 invalid: one
  // restart with (u, v) = (2, 1).
  ExplicitEffortGraph graph(4);
  graph.connect(0, 2, Edge{1.0, 10, {}}, Edge{1.0, 10, {}});
  graph.connect(2, 1, Edge{1.0, 10, {7}}, Edge{1.0, 10, {}});
  graph.connect(0, 3, Edge{1.2, 10, {}}, Edge{1.2, 10, {}});
  graph.connect(3, 1, Edge{1.2, 10, {}}, Edge{1.2, 10, {}});
  graph.setStarts({0});
  graph.setGoals({1});
  EffortSearch search(graph);
  search.startBatch();
  exhaust(search);
  EXPECT_NEAR(search.bestCost(), 2.4, 1e-12);
  ASSERT_EQ(search.restarts().size(), 1u);
  EXPECT_EQ(search.restarts()[0].u, 2u);
  EXPECT_EQ(search.restarts()[0].v, 1u);
  // Only the failed direction is recorded.
  EXPECT_EQ(search.record(1, 2).status, EdgeStatus::Unknown);
}

TEST(SparseSchedule, NoRestartWhenOnlyTheReverseOfTheFailedMotionIsInTheReverseTree) {
  // Reverse tree: 3 => 1, 2 => 3, 0 => 3. After the first solution 0 => 3 => 1 (cost 6: 3 => 1 is
  // dear), the forward search tries 3 => 2 (cheap estimates) and finds it invalid. 2's reverse
  // parent is 3 (the tree uses 2 => 3, not 3 => 2): upstream would restart, EIT_SPEC Sec. 3.4
  // item 4 does not.
  ExplicitEffortGraph graph(4);
  graph.connect(0, 3, Edge{1.0, 10, {}}, Edge{1.0, 10, {}});
  graph.connect(3, 1, Edge{5.0, 10, {}}, Edge{5.0, 10, {}});
  graph.connect(2, 3, Edge{0.1, 10, {}}, Edge{0.1, 10, {5}});
  graph.connect(0, 2, Edge{1.0, 10, {0}}, Edge{1.0, 10, {}});
  graph.setStarts({0});
  graph.setGoals({1});
  graph.setHeuristic([](VertexId a, VertexId b) {
    if (a == b) return 0.0;
    const std::map<std::pair<VertexId, VertexId>, double> h = {
        {{0, 3}, 1.0}, {{3, 0}, 1.0}, {{3, 1}, 1.0}, {{1, 3}, 1.0}, {{2, 3}, 0.1},
        {{3, 2}, 0.1}, {{0, 2}, 1.0}, {{2, 0}, 1.0}, {{0, 1}, 2.0}, {{2, 1}, 1.1}};
    const auto it = h.find({a, b});
    return it != h.end() ? it->second : 0.0;
  });
  EffortSearch search(graph);
  search.startBatch();
  exhaust(search);
  EXPECT_DOUBLE_EQ(search.bestCost(), 6.0);
  EXPECT_EQ(search.record(3, 2).status, EdgeStatus::Blacklisted);
  EXPECT_EQ(search.reverseParent(2), 3u);
  EXPECT_TRUE(search.restarts().empty());
  EXPECT_NE(search.record(2, 3).status, EdgeStatus::Blacklisted);
}

TEST(EpsilonSwitch, FirstSolutionTakesTheCheapToCheckCorridorThenTheOptimalOne) {
  // Short corridor 0 => 2 => 1 (cost 2, E = 1000 per edge); long corridor 0 => 3 => 4 => 1 (cost
  // 6, E = 1) whose h^ is low, so the reverse search reaches the start through it first.
  ExplicitEffortGraph graph(5);
  graph.connect(0, 2, Edge{1.0, 1000, {}}, Edge{1.0, 1000, {}});
  graph.connect(2, 1, Edge{1.0, 1000, {}}, Edge{1.0, 1000, {}});
  graph.connect(0, 3, Edge{2.0, 1, {}}, Edge{2.0, 1, {}});
  graph.connect(3, 4, Edge{2.0, 1, {}}, Edge{2.0, 1, {}});
  graph.connect(4, 1, Edge{2.0, 1, {}}, Edge{2.0, 1, {}});
  graph.setStarts({0});
  graph.setGoals({1});
  // Admissible, triangle-consistent: corridor edges 1.0 (short) and 0.5 (long); h^(0 => 4) = 1,
  // h^(0 => 1) = 1.5, h^(3 => 1) = 1.0, h^(2 => ...) via the table below.
  graph.setHeuristic([](VertexId a, VertexId b) {
    if (a == b) return 0.0;
    const std::map<std::pair<VertexId, VertexId>, double> h = {
        {{0, 2}, 1.0}, {{2, 1}, 1.0}, {{0, 3}, 0.5}, {{3, 4}, 0.5},
        {{4, 1}, 0.5}, {{0, 4}, 1.0}, {{3, 1}, 1.0}, {{0, 1}, 1.5}};
    const auto it = h.find({a, b});
    if (it != h.end()) return it->second;
    const auto back = h.find({b, a});
    return back != h.end() ? back->second : 0.0;
  });
  EffortSearch search(graph);
  std::vector<std::vector<VertexId>> paths;
  std::vector<double> epsilons;
  search.setSolutionCallback([&](double, const std::vector<VertexId>& path) {
    paths.push_back(path);
    epsilons.push_back(search.epsilon());
  });
  EXPECT_EQ(search.epsilon(), kInfinity);
  search.startBatch();
  exhaust(search);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0], (std::vector<VertexId>{0, 3, 4, 1}));
  EXPECT_EQ(paths[1], (std::vector<VertexId>{0, 2, 1}));
  EXPECT_EQ(epsilons[0], 1.0);  // exactly 1 from the first solution on
  EXPECT_EQ(search.epsilon(), 1.0);
  EXPECT_DOUBLE_EQ(search.bestCost(), 2.0);
}

TEST(Pruning, AfterASolutionEveryVertexThatCannotBeatItIsPrunedAndDetached) {
  std::size_t solved = 0, pruned = 0;
  for (std::uint32_t seed = 500; seed < 520; ++seed) {
    Instance instance = randomInstance(seed, 40, 0.3, 0.1);
    ExplicitEffortGraph& graph = instance.graph;
    EffortSearch search(graph);
    search.startBatch();
    exhaust(search);
    if (!std::isfinite(search.bestCost())) continue;
    const double best = search.bestCost();
    const auto removed = search.prune();
    const std::set<VertexId> gone(removed.begin(), removed.end());
    ++solved;
    pruned += gone.size();
    for (VertexId v = 2; v < graph.vertexCount(); ++v) {
      const bool hopeless = search.costFromStarts(v) + search.costToGoals(v) > best;
      EXPECT_EQ(gone.count(v) != 0, hopeless) << "vertex " << v;
      if (hopeless) {
        EXPECT_EQ(search.costToCome(v), kInfinity);
      }
    }
    search.startBatch();
    exhaust(search);
    std::string why;
    EXPECT_TRUE(search.consistent(&why)) << why;
    EXPECT_EQ(search.bestCost(), best);  // pruning never loses the incumbent
  }
  EXPECT_GE(solved, 10u);  // instances with a solution, where pruning has something to do
  EXPECT_GT(pruned, 0u);
}

TEST(Bookkeeping, QueuesStayConsistentUnderArbitraryOperations) {
  std::mt19937 rng(9);
  ForwardQueue forward;
  ReverseQueue reverse;
  std::map<std::pair<VertexId, VertexId>, ForwardKeys> model;
  for (int i = 0; i < 5000; ++i) {
    const VertexId u = rng() % 12, v = rng() % 12;
    const int op = static_cast<int>(rng() % 4);
    if (op < 2) {
      ForwardKeys k{static_cast<double>(rng() % 10), static_cast<double>(rng() % 10),
                    rng() % 5 == 0 ? kInfinity : static_cast<double>(rng() % 10)};
      forward.insertOrUpdate(u, v, k);
      model[{u, v}] = k;
      reverse.insertOrUpdate(u, v, {k.lowerBound, k.estimate, k.effort});
    } else if (op == 2) {
      forward.erase(u, v);
      model.erase({u, v});
    } else if (!forward.empty()) {
      const double eps = rng() % 2 == 0 ? kInfinity : 1.0;
      const auto [a, b] = forward.pop(eps);
      ASSERT_EQ(model.count({a, b}), 1u);
      model.erase({a, b});
      if (!reverse.empty()) reverse.pop();
    }
    ASSERT_TRUE(forward.consistent());
    ASSERT_TRUE(reverse.consistent());
    ASSERT_EQ(forward.size(), model.size());
    double lowest = kInfinity;
    for (const auto& [e, k] : model) lowest = std::min(lowest, k.lowerBound);
    ASSERT_EQ(forward.minLowerBound(), lowest);
  }
}

TEST(Bookkeeping, FocalRuleWithEpsilonOneAndEqualEstimatesIsLeastLowerBound) {
  ForwardQueue queue;
  queue.insertOrUpdate(0, 1, {3.0, 3.0, 0.0});
  queue.insertOrUpdate(0, 2, {2.0, 2.0, 9.0});
  queue.insertOrUpdate(0, 3, {4.0, 4.0, 1.0});
  EXPECT_EQ(queue.front(1.0), (std::pair<VertexId, VertexId>{0, 2}));
  // epsilon = infinity: least effort, ties by lb.
  EXPECT_EQ(queue.front(kInfinity), (std::pair<VertexId, VertexId>{0, 1}));
  // A least-effort edge with est = infinity is not returned while a finite estimate exists.
  queue.insertOrUpdate(0, 4, {kInfinity, kInfinity, -1.0});
  EXPECT_EQ(queue.front(kInfinity), (std::pair<VertexId, VertexId>{0, 2}));
}

TEST(Bookkeeping, EveryForwardVertexCostIsItsParentsPlusTheEdgeAfterEachStep) {
  for (std::uint32_t seed = 600; seed < 630; ++seed) {
    Instance instance = randomInstance(seed, 35, 0.3);
    EffortSearch search(instance.graph);
    search.startBatch();
    exhaust(search);  // checks consistent() after every step
    for (VertexId v = 0; v < instance.graph.vertexCount(); ++v) {
      const VertexId p = search.forwardParent(v);
      if (p == kNoVertex) continue;
      EXPECT_NEAR(search.costToCome(v), search.costToCome(p) + instance.graph.edge(p, v).cost,
                  1e-12);
    }
  }
}

}  // namespace
}  // namespace btit::eitstar
