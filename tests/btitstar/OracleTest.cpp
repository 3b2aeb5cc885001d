// Every termination policy x heuristic update, checked against Dijkstra on random graphs.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "DijkstraOracle.h"
#include "RandomInstances.h"
#include "algorithms/btitstar/BidirectionalSearch.h"

namespace btit::btitstar::testing {
namespace {

constexpr std::uint32_t kInstances = 2000;

bool isSound(const std::string& policy) {
  return policy == "exhaustive" || policy == "mm" || policy == "meet-safe";
}

bool sameCost(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) {
    return a == b;
  }
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

// With an initial incumbent C0 a search reports only paths cheaper than C0: the optimum when
// it is below C0, otherwise infinity and no path.
TEST(Oracle, SoundPoliciesEqualDijkstraAndOthersReturnValidPathsNeverCheaper) {
  std::size_t solvable = 0, unsolvable = 0, aboveOptimum = 0;
  for (std::uint32_t seed = 0; seed < kInstances; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    ExplicitGraph& graph = instance.graph;
    ASSERT_TRUE(graph.heuristicsConsistent()) << instance.description;
    const double optimum = optimalCost(graph);
    (std::isfinite(optimum) ? solvable : unsolvable) += 1;
    std::set<double> incumbents{kInfinity};
    if (std::isfinite(optimum)) {
      incumbents.insert({0.8 * optimum, optimum, 1.25 * optimum});
    }
    for (const std::string& policy : terminationPolicyNames()) {
      for (int variant = 0; variant < 3; ++variant) {  // update on, update off, no pruning
        const bool heuristicUpdate = variant != 1;
        for (double c0 : incumbents) {
          SearchOptions options;
          options.termination = policy;
          options.heuristicUpdate = heuristicUpdate;
          options.prune = variant != 2;
          options.initialIncumbent = c0;
          const std::size_t checksBefore = graph.validityChecks();
          const SearchResult result = BidirectionalSearch(graph, options).run();
          const std::string where =
              instance.description + ", policy " + policy + ", heuristic update " +
              (heuristicUpdate ? "on" : "off") + ", C0 " + std::to_string(c0) + ", returned " +
              std::to_string(result.cost) + ", optimum " + std::to_string(optimum);
          ASSERT_EQ(result.edgesEvaluated, graph.validityChecks() - checksBefore) << where;
          const double expected = optimum < c0 ? optimum : kInfinity;
          // C0 = C* with real costs: summing the same path in another order may land one ulp
          // below C0, a legitimate (if negligible) improvement.
          const bool tie = sameCost(c0, optimum) && sameCost(result.cost, optimum);
          if (isSound(policy)) {
            ASSERT_TRUE(sameCost(result.cost, expected) || tie) << where;
          }
          if (std::isinf(result.cost)) {
            ASSERT_TRUE(result.path.empty()) << where;
            // Before any incumbent exists no condition can fire, so every policy finds a path.
            if (std::isinf(c0)) {
              ASSERT_TRUE(std::isinf(optimum)) << where;
            }
            continue;
          }
          std::string why;
          const double pathCost = checkedPathCost(graph, result.path, &why);
          ASSERT_GE(pathCost, 0.0) << where << ": " << why;
          ASSERT_TRUE(sameCost(pathCost, result.cost)) << where << ", path cost " << pathCost;
          ASSERT_GE(result.cost, optimum * (1.0 - 1e-12)) << where;
          ASSERT_LT(result.cost, c0) << where;
          if (!sameCost(result.cost, optimum)) {
            ++aboveOptimum;
          }
        }
      }
    }
  }
  EXPECT_GT(solvable, kInstances / 2);
  EXPECT_GT(unsolvable, 20u);
  RecordProperty("aboveOptimum", std::to_string(aboveOptimum));
}

// MM-style keys (heuristic update on) meet in the middle: no expanded vertex has g > C*/2.
TEST(Oracle, SoundAndMeetPoliciesExpandNoVertexPastHalfTheOptimum) {
  for (std::uint32_t seed = 0; seed < kInstances; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    const double optimum = optimalCost(instance.graph);
    if (!std::isfinite(optimum)) {
      continue;
    }
    for (const char* policy : {"mm", "meet-safe", "meet"}) {
      SearchOptions options;
      options.termination = policy;
      options.recordExpansions = true;
      const SearchResult result = BidirectionalSearch(instance.graph, options).run();
      for (const ExpansionRecord& e : result.expanded) {
        ASSERT_LE(e.costToCome, optimum / 2 + 1e-9 * optimum)
            << instance.description << ", policy " << policy << ", " << toString(e.side)
            << " expansion of " << e.vertex;
      }
    }
  }
}

// MEET_SPEC Sec. 3: on unit-cost graphs MEET's conditions were found sound (about 10k
// instances, one TC4 case in 32 nodes); this checks the faithful conditions keep that property
// on 3000 fixed instances, a sign they are reproduced rather than merely unsound.
TEST(Oracle, FaithfulMeetConditionsReturnTheOptimumOnUnitCostGraphs) {
  std::size_t solvable = 0;
  for (std::uint32_t seed = 0; seed < 3000; ++seed) {
    RandomInstance instance = makeUnitCostInstance(seed);
    ASSERT_TRUE(instance.graph.heuristicsConsistent()) << instance.description;
    const double optimum = optimalCost(instance.graph);
    if (!std::isfinite(optimum)) {
      continue;
    }
    ++solvable;
    for (const char* policy : {"meet", "meet-tc2"}) {
      SearchOptions options;
      options.termination = policy;
      const SearchResult result = BidirectionalSearch(instance.graph, options).run();
      ASSERT_EQ(result.cost, optimum)
          << instance.description << ", policy " << policy << ", " << toString(result.stopReason);
    }
  }
  EXPECT_GT(solvable, 2000u);
}

}  // namespace
}  // namespace btit::btitstar::testing
