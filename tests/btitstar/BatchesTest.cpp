// The per-batch options of the search: tree_reuse (restart | persist) on graphs that grow batch
// by batch, edge_evaluation (eager | lazy), inflation, the one-queue-empty stop and the time
// spent in the policy's hooks; each checked against Dijkstra on the batch's graph.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "DijkstraOracle.h"
#include "RandomInstances.h"
#include "algorithms/btitstar/BidirectionalSearch.h"
#include "common/Error.h"

namespace btit::btitstar::testing {
namespace {

// The registry's sound policies (isSound()), read once; the loops below run over each of them
// (three built in: exhaustive, meet-safe, mm), and over none would check nothing.
const std::vector<std::string> kSoundPolicies = soundTerminationPolicyNames();

TEST(TreeReuse, TheRegistryHasSoundPoliciesToCheck) {
  EXPECT_FALSE(kSoundPolicies.empty());
}

bool sameCost(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) {
    return a == b;
  }
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

// What a search with initial incumbent c0 must return on a graph of optimum `optimum`.
double expectedCost(double optimum, double c0) {
  return optimum < c0 ? optimum : kInfinity;
}

// Sound result: the expected cost; when C0 = C* (an incumbent of an earlier batch, summed in
// another order) either "nothing cheaper" or the optimum one ulp below C0.
bool soundResult(double cost, double optimum, double c0) {
  return sameCost(cost, expectedCost(optimum, c0)) ||
         (sameCost(c0, optimum) && (std::isinf(cost) || sameCost(cost, optimum)));
}

std::string trace(const SearchResult& r) {
  std::string out;
  for (const ExpansionRecord& e : r.expanded) {
    out += e.side == Direction::Forward ? 'F' : 'B';
    out += std::to_string(e.vertex);
    out += ' ';
  }
  return out;
}

constexpr std::uint32_t kSequences = 400;

// Issue 10 item 1. Persist re-walks the previous run's tree edges without isValid; everything
// else is the restart search, so for the sound policies every batch returns the same cost as
// restart and as Dijkstra on that batch's graph, with no more isValid calls (the graph does
// not cache, so every call is a check).
TEST(TreeReuse, PersistEqualsRestartAndDijkstraOnEveryBatchWithNoMoreChecks) {
  std::size_t batches = 0, exercised = 0, checksRestart = 0, checksPersist = 0, reWalked = 0;
  for (std::uint32_t seed = 0; seed < kSequences; ++seed) {
    for (const std::string& policy : kSoundPolicies) {
      GrowingInstance instance(seed);
      ExplicitGraph& graph = instance.graph();
      SearchOptions options;
      options.termination = policy;
      BidirectionalSearch restart(graph, options);
      options.treeReuse = TreeReuse::Persist;
      BidirectionalSearch persist(graph, options);
      double incumbent = kInfinity;  // the planner's C0: the best cost of earlier batches
      do {
        ASSERT_TRUE(graph.heuristicsConsistent()) << instance.description();
        const double optimum = optimalCost(graph);
        restart.setInitialIncumbent(incumbent);
        persist.setInitialIncumbent(incumbent);
        std::size_t before = graph.validityChecks();
        const SearchResult r = restart.run();
        const std::size_t restartChecks = graph.validityChecks() - before;
        before = graph.validityChecks();
        const SearchResult p = persist.run();
        const std::size_t persistChecks = graph.validityChecks() - before;
        const std::string where =
            instance.description() + ", batch " + std::to_string(instance.batch()) + ", policy " +
            policy + ", C0 " + std::to_string(incumbent) + ", optimum " + std::to_string(optimum);
        ASSERT_TRUE(soundResult(r.cost, optimum, incumbent)) << where << ", restart " << r.cost;
        ASSERT_EQ(p.cost, r.cost) << where;
        ASSERT_EQ(p.path, r.path) << where;
        ASSERT_LE(persistChecks, restartChecks) << where;
        ASSERT_EQ(p.edgesEvaluated, persistChecks) << where;
        ASSERT_EQ(p.edgesEvaluated + p.reWalkedEdges, r.edgesEvaluated) << where;
        ++batches;
        checksRestart += restartChecks;
        checksPersist += persistChecks;
        reWalked += p.reWalkedEdges;
        if (p.reWalkedEdges > 0 && p.path.size() >= 4) {
          ++exercised;  // re-walks happened and the optimum needs at least 3 arcs
        }
        incumbent = std::min(incumbent, r.cost);
      } while (instance.advance());
    }
  }
  std::printf(
      "[ persist ] %zu batches, %zu with re-walks and an optimum of >= 3 arcs; isValid "
      "calls restart %zu, persist %zu (%zu re-walked)\n",
      batches, exercised, checksRestart, checksPersist, reWalked);
  EXPECT_GT(exercised, 200u);
  EXPECT_LT(checksPersist, checksRestart);
}

// Issue 13 item 6. The abort predicate is asked before every edge check, so a search stops
// within one check of its condition firing, even inside one expansion or one lazy candidate,
// and the interrupted run leaves the search object (persist: its trees; lazy: the edges it
// learned) such that the next run on the same batch, from the incumbent found so far, still
// ends at the optimum, with every combination of edge evaluation and tree reuse.
TEST(Abort, StopsWithinOneEdgeCheckAndTheNextRunStillEndsAtTheOptimum) {
  constexpr std::size_t kNoBudget = std::numeric_limits<std::size_t>::max();
  std::size_t batches = 0, interrupted = 0, improvedBeforeAbort = 0;
  for (std::uint32_t seed = 0; seed < kSequences; ++seed) {
    for (EdgeEvaluation evaluation : {EdgeEvaluation::Eager, EdgeEvaluation::Lazy}) {
      for (TreeReuse reuse : {TreeReuse::Restart, TreeReuse::Persist}) {
        GrowingInstance instance(seed);
        ExplicitGraph& graph = instance.graph();
        std::size_t budget = kNoBudget;  // abort once graph.validityChecks() reaches it
        SearchOptions options;
        options.termination = "exhaustive";
        options.edgeEvaluation = evaluation;
        options.treeReuse = reuse;
        options.abort = [&] { return graph.validityChecks() >= budget; };
        BidirectionalSearch search(graph, options);
        double incumbent = kInfinity;
        do {
          const double optimum = optimalCost(graph);
          const double c0 = incumbent;
          const std::string where = instance.description() + ", batch " +
                                    std::to_string(instance.batch()) + ", " + toString(evaluation) +
                                    ", " + toString(reuse);
          // 1 to 3 checks into the batch: mostly inside the first expansions or candidates.
          budget = graph.validityChecks() + 1 + (seed + instance.batch()) % 3;
          search.setInitialIncumbent(incumbent);
          const SearchResult a = search.run();
          if (a.stopReason == StopReason::Aborted) {
            ++interrupted;
            ASSERT_EQ(graph.validityChecks(), budget) << where << ": checks after the abort";
            improvedBeforeAbort += std::isfinite(a.cost) ? 1 : 0;
          }
          incumbent = std::min(incumbent, a.cost);
          budget = kNoBudget;
          search.setInitialIncumbent(incumbent);
          const SearchResult b = search.run();
          ASSERT_NE(b.stopReason, StopReason::Aborted) << where;
          const double best = std::min(a.cost, b.cost);
          ASSERT_TRUE(soundResult(best, optimum, c0))
              << where << ": aborted run " << a.cost << ", next run " << b.cost << ", optimum "
              << optimum << ", C0 " << c0;
          incumbent = best;
          ++batches;
        } while (instance.advance());
      }
    }
  }
  std::printf("[ abort ] %zu batches, %zu runs aborted (%zu after an improvement)\n", batches,
              interrupted, improvedBeforeAbort);
  EXPECT_GT(interrupted, 1000u);
  EXPECT_GT(improvedBeforeAbort, 20u);
}

// Persistence changes no decision of the search (a re-walked edge is valid, as its check
// would have said), so even the unsound policies expand the same vertices in the same order
// and return the same cost with persist as with restart: they stay exactly as unsound.
TEST(TreeReuse, PersistRepeatsTheRestartExpansionSequenceForEveryPolicy) {
  std::size_t batches = 0, costDifferences = 0;
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    for (const std::string& policy : terminationPolicyNames()) {
      GrowingInstance instance(seed);
      SearchOptions options;
      options.termination = policy;
      options.recordExpansions = true;
      BidirectionalSearch restart(instance.graph(), options);
      options.treeReuse = TreeReuse::Persist;
      BidirectionalSearch persist(instance.graph(), options);
      double cR = kInfinity, cP = kInfinity;
      do {
        restart.setInitialIncumbent(cR);
        persist.setInitialIncumbent(cP);
        const SearchResult r = restart.run();
        const SearchResult p = persist.run();
        ++batches;
        costDifferences += r.cost != p.cost ? 1 : 0;
        ASSERT_EQ(trace(p), trace(r)) << instance.description() << ", " << policy;
        ASSERT_EQ(p.stopReason, r.stopReason) << instance.description() << ", " << policy;
        cR = std::min(cR, r.cost);
        cP = std::min(cP, p.cost);
      } while (instance.advance());
    }
  }
  std::printf("[ persist ] all %zu policies: %zu batches, %zu cost differences to restart\n",
              terminationPolicyNames().size(), batches, costDifferences);
  EXPECT_EQ(costDifferences, 0u);
}

// Issue 10 item 2. Lazy search over edges of unknown validity, checking a candidate's edges
// before it becomes the incumbent: a sound policy returns the optimum of the valid graph, with
// fewer isValid calls than eager on the same graphs. Both recoveries from a rejected candidate
// (repair the trees, or re-run LazySP-style) are held to it; their costs decide the default.
TEST(EdgeEvaluation, LazyEqualsDijkstraOnTheValidGraphWithFewerChecksThanEager) {
  std::size_t runs = 0, rejected = 0, exercised = 0, repairedVertices = 0;
  std::size_t eagerChecks = 0, eagerDistinct = 0, eagerExpansions = 0, reRunExpansions = 0;
  std::size_t lazyChecks[2] = {0, 0}, lazyDistinct[2] = {0, 0}, lazyExpansions[2] = {0, 0};
  for (std::uint32_t seed = 0; seed < 2000; ++seed) {
    const RandomInstance base = makeRandomInstance(seed);
    const double optimum = optimalCost(base.graph);
    std::set<double> incumbents{kInfinity};
    if (std::isfinite(optimum)) {
      incumbents.insert({optimum, 1.25 * optimum});
    }
    for (const std::string& policy : kSoundPolicies) {
      for (double c0 : incumbents) {
        SearchOptions options;
        options.termination = policy;
        options.initialIncumbent = c0;
        ExplicitGraph eagerGraph = base.graph;  // fresh copies: distinct-edge counts per search
        const SearchResult e = BidirectionalSearch(eagerGraph, options).run();
        eagerChecks += e.edgesEvaluated;
        eagerDistinct += eagerGraph.distinctEdgesChecked();
        eagerExpansions += e.totalExpansions();
        options.edgeEvaluation = EdgeEvaluation::Lazy;
        for (LazyRecovery recovery : {LazyRecovery::Repair, LazyRecovery::Rerun}) {
          const int k = recovery == LazyRecovery::Rerun ? 1 : 0;
          options.lazyRecovery = recovery;
          ExplicitGraph lazyGraph = base.graph;
          const SearchResult l = BidirectionalSearch(lazyGraph, options).run();
          const std::string where = base.description + ", policy " + policy + ", C0 " +
                                    std::to_string(c0) + ", optimum " + std::to_string(optimum) +
                                    ", " + toString(recovery);
          ASSERT_TRUE(soundResult(l.cost, optimum, c0)) << where << ", lazy " << l.cost;
          ASSERT_EQ(l.edgesEvaluated, lazyGraph.validityChecks()) << where;
          if (std::isfinite(l.cost)) {
            std::string why;
            ASSERT_GE(checkedPathCost(base.graph, l.path, &why), 0.0) << where << ": " << why;
          }
          lazyChecks[k] += l.edgesEvaluated;
          lazyDistinct[k] += lazyGraph.distinctEdgesChecked();
          lazyExpansions[k] += l.totalExpansions();
          if (recovery == LazyRecovery::Rerun) {
            reRunExpansions += l.reRunExpansions;
          } else {
            ++runs;
            repairedVertices += l.repairedVertices;
            rejected += l.lazyRepairs > 0 ? 1 : 0;
            if (l.lazyRepairs > 0 && l.path.size() >= 4) {
              ++exercised;
            }
          }
        }
      }
    }
  }
  std::printf(
      "[ lazy ] %zu searches, %zu with a rejected candidate (%zu of them with an optimum "
      "of >= 3 arcs); isValid calls eager %zu, lazy repair %zu, lazy re-run %zu; distinct "
      "edges checked eager %zu, repair %zu, re-run %zu; expansions eager %zu, repair %zu "
      "(%zu vertices reset), re-run %zu (%zu in abandoned searches)\n",
      runs, rejected, exercised, eagerChecks, lazyChecks[0], lazyChecks[1], eagerDistinct,
      lazyDistinct[0], lazyDistinct[1], eagerExpansions, lazyExpansions[0], repairedVertices,
      lazyExpansions[1], reRunExpansions);
  EXPECT_GT(exercised, 200u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(lazyChecks[k], eagerChecks);
    EXPECT_LT(lazyDistinct[k], eagerDistinct);
  }
  EXPECT_LT(lazyExpansions[0], lazyExpansions[1]);  // why repair is the default
}

// Every policy, lazy with either recovery, on the oracle test's instances and incumbents: a
// checked path never cheaper than the optimum and below C0, a path whenever C0 = inf and one
// exists, the optimum for the sound policies.
TEST(EdgeEvaluation, EveryPolicyReturnsCheckedPathsNeverCheaperWhenLazy) {
  std::size_t rejections = 0;
  for (std::uint32_t seed = 0; seed < 1000; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    const double optimum = optimalCost(instance.graph);
    std::set<double> incumbents{kInfinity};
    if (std::isfinite(optimum)) {
      incumbents.insert({0.8 * optimum, optimum, 1.25 * optimum});
    }
    for (const std::string& policy : terminationPolicyNames()) {
      for (LazyRecovery recovery : {LazyRecovery::Repair, LazyRecovery::Rerun}) {
        for (double c0 : incumbents) {
          SearchOptions options;
          options.termination = policy;
          options.edgeEvaluation = EdgeEvaluation::Lazy;
          options.lazyRecovery = recovery;
          options.initialIncumbent = c0;
          const SearchResult r = BidirectionalSearch(instance.graph, options).run();
          const std::string where = instance.description + ", " + policy + ", " +
                                    toString(recovery) + ", C0 " + std::to_string(c0) +
                                    ", optimum " + std::to_string(optimum) + ", cost " +
                                    std::to_string(r.cost);
          rejections += r.lazyRepairs;
          if (std::find(kSoundPolicies.begin(), kSoundPolicies.end(), policy) !=
              kSoundPolicies.end()) {
            ASSERT_TRUE(soundResult(r.cost, optimum, c0)) << where;
          }
          if (std::isinf(r.cost)) {
            ASSERT_TRUE(r.path.empty()) << where;
            if (std::isinf(c0)) {
              ASSERT_TRUE(std::isinf(optimum)) << where;
            }
            continue;
          }
          std::string why;
          const double pathCost = checkedPathCost(instance.graph, r.path, &why);
          ASSERT_GE(pathCost, 0.0) << where << ": " << why;
          ASSERT_TRUE(sameCost(pathCost, r.cost)) << where;
          ASSERT_GE(r.cost, optimum * (1.0 - 1e-12)) << where;
          ASSERT_LT(r.cost, c0) << where;
        }
      }
    }
  }
  EXPECT_GT(rejections, 1000u);
}

// Lazy (repair and re-run) on growing graphs, with persist and restart: the same contract
// batch by batch, and every improvement callback, in any mode and policy, reports a path whose
// every edge has passed isValid (the planner only ever reports checked paths).
TEST(EdgeEvaluation, ImprovementsOnlyReportPathsWhoseEveryEdgePassedIsValid) {
  std::size_t callbacks = 0, lazyBatches = 0, lazyRejections = 0;
  std::size_t checks[2][2] = {{0, 0}, {0, 0}};  // [eager, lazy][restart, persist]
  for (std::uint32_t seed = 0; seed < 150; ++seed) {
    for (const std::string& policy : terminationPolicyNames()) {
      for (int mode = 0; mode < 3; ++mode) {  // eager, lazy with repair, lazy with re-run
        const EdgeEvaluation evaluation = mode == 0 ? EdgeEvaluation::Eager : EdgeEvaluation::Lazy;
        for (TreeReuse reuse : {TreeReuse::Restart, TreeReuse::Persist}) {
          GrowingInstance instance(seed);
          ExplicitGraph& graph = instance.graph();
          SearchOptions options;
          options.termination = policy;
          options.edgeEvaluation = evaluation;
          options.lazyRecovery = mode == 2 ? LazyRecovery::Rerun : LazyRecovery::Repair;
          options.treeReuse = reuse;
          double last = kInfinity;
          options.onImprovement = [&](double cost, const std::vector<VertexId>& path, std::size_t) {
            ++callbacks;
            for (std::size_t k = 0; k + 1 < path.size(); ++k) {
              ASSERT_TRUE(graph.passedValidation(path[k], path[k + 1]))
                  << instance.description() << ", " << policy << ", edge " << path[k] << "->"
                  << path[k + 1];
            }
            EXPECT_LT(cost, last);
            last = cost;
          };
          BidirectionalSearch search(graph, options);
          double incumbent = kInfinity;
          do {
            const double optimum = optimalCost(graph);
            search.setInitialIncumbent(incumbent);
            last = incumbent;
            const std::size_t before = graph.validityChecks();
            const SearchResult r = search.run();
            if (mode < 2) {
              checks[mode][reuse == TreeReuse::Persist] += graph.validityChecks() - before;
            }
            const std::string where = instance.description() + ", batch " +
                                      std::to_string(instance.batch()) + ", " + policy + ", " +
                                      toString(evaluation) + ", " + toString(reuse) + ", " +
                                      toString(options.lazyRecovery);
            if (std::find(kSoundPolicies.begin(), kSoundPolicies.end(), policy) !=
                kSoundPolicies.end()) {
              ASSERT_TRUE(soundResult(r.cost, optimum, incumbent)) << where << ": " << r.cost;
            }
            if (std::isfinite(r.cost)) {
              std::string why;
              ASSERT_GE(checkedPathCost(graph, r.path, &why), 0.0) << where << ": " << why;
              ASSERT_GE(r.cost, optimum * (1.0 - 1e-12)) << where;
            } else if (std::isinf(incumbent)) {
              ASSERT_TRUE(std::isinf(optimum)) << where;  // no incumbent: every policy finds one
            }
            if (mode == 1) {
              ++lazyBatches;
              lazyRejections += r.lazyRepairs;
            }
            incumbent = std::min(incumbent, r.cost);
          } while (instance.advance());
        }
      }
    }
  }
  std::printf(
      "[ lazy ] growing graphs, %zu policies: isValid calls eager/restart %zu, "
      "eager/persist %zu, lazy/restart %zu, lazy/persist %zu; %zu rejected candidates "
      "in %zu lazy batches\n",
      terminationPolicyNames().size(), checks[0][0], checks[0][1], checks[1][0], checks[1][1],
      lazyRejections, lazyBatches);
  EXPECT_GT(callbacks, 1000u);
  EXPECT_GT(lazyRejections, 100u);
  EXPECT_LT(checks[1][0], checks[0][0]);
  EXPECT_LE(checks[1][1], checks[1][0]);
}

// A graph that knows validity results (a planner's cache): lazy skips the known-invalid arcs
// and never asks isValid about an edge the graph already knows.
TEST(EdgeEvaluation, LazyNeverChecksAnEdgeTheGraphAlreadyKnows) {
  std::size_t skipped = 0;
  for (std::uint32_t seed = 0; seed < 500; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    ExplicitGraph& graph = instance.graph;
    graph.setCachesValidity(true);
    SearchOptions options;
    options.termination = "meet-safe";
    options.edgeEvaluation = EdgeEvaluation::Lazy;
    const SearchResult first = BidirectionalSearch(graph, options).run();  // fills the cache
    const SearchResult second = BidirectionalSearch(graph, options).run();
    ASSERT_EQ(second.cost, first.cost) << instance.description;
    ASSERT_LE(second.lazyRepairs, first.lazyRepairs) << instance.description;
    ASSERT_EQ(graph.validityChecks(), graph.distinctEdgesChecked()) << instance.description;
    skipped += first.lazyRepairs;
  }
  EXPECT_GT(skipped, 50u);
}

// The same for eager evaluation: an edge the graph already knows is neither checked again nor
// preceded by a termination check (abort is asked only before real checks and expansions), and
// the second search gives the first one's result.
TEST(EdgeEvaluation, EagerNeverChecksAnEdgeTheGraphAlreadyKnowsNorAsksTheConditionForIt) {
  std::size_t repeatedWithKnownEdges = 0;
  for (std::uint32_t seed = 0; seed < 500; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    ExplicitGraph& graph = instance.graph;
    graph.setCachesValidity(true);
    std::size_t conditionCalls = 0;
    SearchOptions options;
    options.termination = "meet-safe";
    options.abort = [&] {
      ++conditionCalls;
      return false;
    };
    const SearchResult first = BidirectionalSearch(graph, options).run();  // fills the cache
    const std::size_t checksAfterFirst = graph.validityChecks();
    conditionCalls = 0;
    const SearchResult second = BidirectionalSearch(graph, options).run();
    ASSERT_EQ(second.cost, first.cost) << instance.description;
    ASSERT_EQ(second.path, first.path) << instance.description;
    ASSERT_EQ(second.edgesEvaluated, first.edgesEvaluated) << instance.description;
    ASSERT_EQ(graph.validityChecks(), checksAfterFirst) << instance.description;
    // Before each expansion only: none before the (known) edges.
    ASSERT_LE(conditionCalls, second.totalExpansions() + 1) << instance.description;
    if (second.edgesEvaluated > 0) ++repeatedWithKnownEdges;
  }
  EXPECT_GT(repeatedWithKnownEdges, 300u);
}

// Issue 10 item 3. Keys g + max(e h, g) (update on) or g + e h (off), no reopening: with a
// sound policy min(C0, cost) <= e * C*, and the returned path is valid and never cheaper.
TEST(Inflation, SoundPoliciesReturnAtMostTheFactorTimesDijkstra) {
  std::size_t checked = 0, aboveOptimum = 0, fewerExpansions = 0;
  for (std::uint32_t seed = 0; seed < 1500; ++seed) {
    const RandomInstance instance = makeRandomInstance(seed);
    ExplicitGraph graph = instance.graph;
    const double optimum = optimalCost(graph);
    if (!std::isfinite(optimum)) {
      continue;
    }
    for (const std::string& policy : kSoundPolicies) {
      for (bool update : {true, false}) {
        for (double e : {1.25, 2.0, 4.0}) {
          for (double c0 : {kInfinity, 1.5 * optimum}) {
            SearchOptions options;
            options.termination = policy;
            options.heuristicUpdate = update;
            options.initialIncumbent = c0;
            const SearchResult exact = BidirectionalSearch(graph, options).run();
            options.inflation = e;
            const SearchResult r = BidirectionalSearch(graph, options).run();
            const std::string where = instance.description + ", " + policy + ", update " +
                                      (update ? "on" : "off") + ", e " + std::to_string(e) +
                                      ", C0 " + std::to_string(c0) + ", optimum " +
                                      std::to_string(optimum) + ", cost " + std::to_string(r.cost);
            ASSERT_LE(std::min(c0, r.cost), e * optimum * (1.0 + 1e-9)) << where;
            if (std::isfinite(r.cost)) {
              std::string why;
              ASSERT_GE(checkedPathCost(graph, r.path, &why), 0.0) << where << ": " << why;
              ASSERT_GE(r.cost, optimum * (1.0 - 1e-12)) << where;
              aboveOptimum += sameCost(r.cost, optimum) ? 0 : 1;
            }
            fewerExpansions += r.totalExpansions() < exact.totalExpansions() ? 1 : 0;
            ++checked;
          }
        }
      }
    }
  }
  std::printf(
      "[ inflation ] %zu searches, %zu above the optimum, %zu with fewer expansions "
      "than e = 1\n",
      checked, aboveOptimum, fewerExpansions);
  EXPECT_GT(aboveOptimum, 100u);  // the bound is exercised, not met trivially by the optimum
  EXPECT_GT(fewerExpansions, 100u);
}

// The planner's combination: one search object per run, persist or restart, eager or lazy,
// an inflation that decays batch by batch (ABIT*-style, here 3 -> 1 by factor 0.6): with a
// sound policy every batch's min(C0, cost) is at most e times Dijkstra's on that batch.
TEST(Inflation, DecayingInflationOnGrowingGraphsStaysWithinTheFactorInEveryMode) {
  std::size_t batches = 0, above = 0;
  for (std::uint32_t seed = 0; seed < 150; ++seed) {
    for (const std::string& policy : kSoundPolicies) {
      for (EdgeEvaluation evaluation : {EdgeEvaluation::Eager, EdgeEvaluation::Lazy}) {
        for (TreeReuse reuse : {TreeReuse::Restart, TreeReuse::Persist}) {
          GrowingInstance instance(seed);
          ExplicitGraph& graph = instance.graph();
          SearchOptions options;
          options.termination = policy;
          options.edgeEvaluation = evaluation;
          options.treeReuse = reuse;
          BidirectionalSearch search(graph, options);
          double incumbent = kInfinity;
          double e = 3.0;
          do {
            const double optimum = optimalCost(graph);
            search.setInitialIncumbent(incumbent);
            search.setInflation(e);
            const SearchResult r = search.run();
            const std::string where = instance.description() + ", batch " +
                                      std::to_string(instance.batch()) + ", " + policy + ", " +
                                      toString(evaluation) + ", " + toString(reuse) + ", e " +
                                      std::to_string(e) + ", cost " + std::to_string(r.cost) +
                                      ", optimum " + std::to_string(optimum);
            if (std::isfinite(optimum)) {
              ASSERT_LE(std::min(incumbent, r.cost), e * optimum * (1.0 + 1e-9)) << where;
            } else {
              ASSERT_TRUE(std::isinf(r.cost)) << where;
            }
            if (std::isfinite(r.cost)) {
              std::string why;
              ASSERT_GE(checkedPathCost(graph, r.path, &why), 0.0) << where << ": " << why;
              above += sameCost(r.cost, optimum) ? 0 : 1;
            }
            ++batches;
            incumbent = std::min(incumbent, r.cost);
            e = std::max(1.0, 0.6 * e);
          } while (instance.advance());
        }
      }
    }
  }
  std::printf("[ inflation ] growing graphs: %zu batches, %zu returned above the optimum\n",
              batches, above);
  EXPECT_GT(above, 20u);
}

// e = 1 is the uninflated search bit for bit, also after a batch run with e > 1.
TEST(Inflation, FactorOneRepeatsTheUninflatedExpansionSequence) {
  std::size_t differentWhenInflated = 0;
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    for (const std::string& policy : terminationPolicyNames()) {
      SearchOptions options;
      options.termination = policy;
      options.recordExpansions = true;
      const SearchResult plain = BidirectionalSearch(instance.graph, options).run();
      BidirectionalSearch search(instance.graph, options);
      search.setInflation(3.0);
      const SearchResult inflated = search.run();
      search.setInflation(1.0);
      const SearchResult again = search.run();
      ASSERT_EQ(trace(again), trace(plain)) << instance.description << ", " << policy;
      ASSERT_EQ(again.cost, plain.cost) << instance.description << ", " << policy;
      differentWhenInflated += trace(inflated) != trace(plain) ? 1 : 0;
    }
  }
  EXPECT_GT(differentWhenInflated, 100u);
}

TEST(Inflation, BelowOneOrNotFiniteIsAnInputErrorNamingTheValue) {
  ExplicitGraph graph(2, 0, 1);
  for (double bad : {0.99, 0.0, -2.0, kInfinity, std::nan("")}) {
    SearchOptions options;
    options.inflation = bad;
    EXPECT_THROW(BidirectionalSearch(graph, options), InputError) << bad;
    BidirectionalSearch search(graph, SearchOptions{});
    try {
      search.setInflation(bad);
      FAIL() << "no exception for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("inflation"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(">= 1"), std::string::npos) << e.what();
    }
  }
  BidirectionalSearch search(graph, SearchOptions{});
  EXPECT_NO_THROW(search.setInflation(1.0));
  EXPECT_NO_THROW(search.setInflation(7.5));
}

// ExplicitGraph grows like the planner's graph: new ids at the end, arcs removed in place,
// a pruned vertex loses its arcs and keeps its id; removing a missing arc is an InputError.
TEST(Modes, ExplicitGraphGrowsWithStableIds) {
  ExplicitGraph graph(2, 0, 1);
  EXPECT_EQ(graph.addVertex(3.0, 4.0), 2u);
  EXPECT_EQ(graph.vertexCount(), 3u);
  EXPECT_EQ(graph.heuristic(Direction::Forward, 2), 3.0);
  EXPECT_EQ(graph.heuristic(Direction::Backward, 2), 4.0);
  graph.addArc(0, 2, 1.0);
  graph.addArc(2, 1, 1.0);
  graph.addArc(0, 1, 5.0);
  EXPECT_THROW(graph.removeArc(1, 0), InputError);
  graph.removeArc(0, 1);
  EXPECT_EQ(graph.findArc(0, 1), nullptr);
  std::vector<Arc> arcs;
  graph.neighbours(Direction::Forward, 0, arcs);
  ASSERT_EQ(arcs.size(), 1u);
  EXPECT_EQ(arcs[0].target, 2u);
  graph.isolateVertex(2);
  EXPECT_TRUE(graph.arcs().empty());
  EXPECT_EQ(graph.vertexCount(), 3u);
  EXPECT_THROW(graph.isolateVertex(7), InputError);
  EXPECT_FALSE(graph.knownValidity(Direction::Forward, 0, 2).has_value());
  graph.setCachesValidity(true);
  graph.addArc(0, 2, 1.0, false);
  EXPECT_FALSE(graph.isValid(Direction::Backward, 2, 0));  // the edge 0 -> 2, seen backward
  EXPECT_EQ(graph.knownValidity(Direction::Forward, 0, 2), std::optional<bool>(false));
  EXPECT_FALSE(graph.passedValidation(0, 2));
}

TEST(Modes, NamesRoundTripAndUnknownNamesAreInputErrorsNamingTheAllowedValues) {
  for (const std::string& n : treeReuseNames()) {
    EXPECT_EQ(toString(treeReuseFromString(n)), n);
  }
  for (const std::string& n : edgeEvaluationNames()) {
    EXPECT_EQ(toString(edgeEvaluationFromString(n)), n);
  }
  EXPECT_EQ(treeReuseFromString("persist"), TreeReuse::Persist);
  EXPECT_EQ(edgeEvaluationFromString("lazy"), EdgeEvaluation::Lazy);
  try {
    treeReuseFromString("keep");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* part : {"tree_reuse", "keep", "restart", "persist"}) {
      EXPECT_NE(m.find(part), std::string::npos) << m;
    }
  }
  try {
    edgeEvaluationFromString("Lazy");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* part : {"edge_evaluation", "Lazy", "eager", "lazy"}) {
      EXPECT_NE(m.find(part), std::string::npos) << m;
    }
  }
  EXPECT_STREQ(toString(StopReason::OneQueueEmpty), "one-queue-empty");
}

// Issue 10 item 7. Without an incumbent an empty queue proves there is no path: the search
// stops there (the result is still "no path") instead of exhausting the other side too.
TEST(OneQueueEmpty, UnconnectedSearchStopsAtTheFirstEmptyQueueWithFewerExpansions) {
  std::size_t unsolvable = 0, saved = 0, expansions = 0, bothSides = 0;
  for (std::uint32_t seed = 0; seed < 3000; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    const ExplicitGraph& graph = instance.graph;
    if (std::isfinite(optimalCost(graph))) {
      continue;
    }
    ++unsolvable;
    // Searching both sides to exhaustion (the old end) expands every vertex reachable from the
    // start over valid arcs, and every vertex that reaches the goal.
    std::size_t exhaustive = 0;
    for (double d : dijkstraDistances(graph, graph.root(Direction::Forward), false)) {
      exhaustive += std::isfinite(d) ? 1 : 0;
    }
    for (double d : dijkstraDistances(graph, graph.root(Direction::Backward), true)) {
      exhaustive += std::isfinite(d) ? 1 : 0;
    }
    for (const std::string& policy : terminationPolicyNames()) {
      for (EdgeEvaluation evaluation : {EdgeEvaluation::Eager, EdgeEvaluation::Lazy}) {
        SearchOptions options;
        options.termination = policy;
        options.edgeEvaluation = evaluation;
        const SearchResult r = BidirectionalSearch(instance.graph, options).run();
        ASSERT_TRUE(std::isinf(r.cost)) << instance.description << ", " << policy;
        ASSERT_EQ(r.stopReason, StopReason::OneQueueEmpty) << instance.description;
        if (evaluation == EdgeEvaluation::Eager) {
          ASSERT_LE(r.totalExpansions(), exhaustive) << instance.description;
          saved += r.totalExpansions() < exhaustive ? 1 : 0;
          expansions += r.totalExpansions();
          bothSides += exhaustive;
        }
      }
    }
  }
  std::printf(
      "[ one-queue-empty ] %zu unsolvable instances x %zu policies: fewer expansions in %zu "
      "searches; %zu expansions against %zu for both sides exhausted\n",
      unsolvable, terminationPolicyNames().size(), saved, expansions, bothSides);
  EXPECT_GT(unsolvable, 100u);
  EXPECT_GT(saved, 100u);
}

// With an incumbent an empty queue proves nothing (pruning may have emptied it): the search
// still ends only when both are empty, as the sound policies' oracle tests require.
TEST(OneQueueEmpty, WithAnIncumbentOnlyBothEmptyQueuesEndTheSearch) {
  std::size_t seen = 0;
  for (std::uint32_t seed = 0; seed < 500; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    const double optimum = optimalCost(instance.graph);
    SearchOptions options;
    options.termination = "exhaustive";
    options.initialIncumbent = std::isfinite(optimum) ? 1.25 * optimum : 100.0;
    const SearchResult r = BidirectionalSearch(instance.graph, options).run();
    ASSERT_EQ(r.stopReason, StopReason::QueuesEmpty) << instance.description;
    ++seen;
  }
  EXPECT_EQ(seen, 500u);
}

// A policy whose termination check takes a known time: it spins for 20 us before every
// expansion and never stops the search.
class SpinningPolicy : public TerminationPolicy {
 public:
  std::string name() const override { return "spinning"; }
  bool isSound() const override { return true; }  // it stops only on empty queues
  std::optional<StopReason> beforeExpansion(const SearchState&, const SideChoice&) override {
    ++calls;
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::microseconds(20)) {
    }
    return std::nullopt;
  }
  std::size_t calls = 0;
};

// Issue 11 item 2 needs the time inside the policy's hooks. Every 8th call of each hook is
// timed and scaled up, so a hook of known cost must be estimated at least at that cost, and
// in total within the runs' wall time.
TEST(TerminationTime, HookTimeEstimatesAKnownCheckCostWithinTheRunsWallTime) {
  std::size_t searches = 0;
  double estimated = 0.0, walls = 0.0;
  for (std::uint32_t seed = 0; seed < 80; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    auto policy = std::make_unique<SpinningPolicy>();
    SpinningPolicy& spinning = *policy;
    BidirectionalSearch search(instance.graph, SearchOptions{}, std::move(policy));
    const auto start = std::chrono::steady_clock::now();
    const SearchResult r = search.run();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (spinning.calls < 8) {
      continue;
    }
    ++searches;
    // Each timed call spins >= 20 us, so the scaled estimate is at least calls * 20 us.
    EXPECT_GE(r.terminationSeconds, 20e-6 * static_cast<double>(spinning.calls)) << seed;
    estimated += r.terminationSeconds;
    walls += wall;
  }
  EXPECT_GT(searches, 20u);
  // The sampled calls lie inside the runs and each counts for at most 8 calls, so the estimate
  // is at most 8 times the runs' wall time whatever the load (a tighter bound failed when a
  // preempted sampled call counted 8 times on a busy machine).
  EXPECT_LE(estimated, 8.0 * walls);
  // Every registered policy: a non-negative, finite time once it was consulted.
  for (const std::string& name : terminationPolicyNames()) {
    SearchOptions options;
    options.termination = name;
    RandomInstance instance = makeRandomInstance(3);
    const SearchResult r = BidirectionalSearch(instance.graph, options).run();
    EXPECT_GT(r.terminationChecks, 0u) << name;
    EXPECT_TRUE(std::isfinite(r.terminationSeconds) && r.terminationSeconds >= 0.0) << name;
  }
}

}  // namespace
}  // namespace btit::btitstar::testing
