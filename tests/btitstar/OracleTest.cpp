// Every termination policy x heuristic update, checked against Dijkstra on random graphs.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <set>
#include <string>
#include <tuple>

#include "DijkstraOracle.h"
#include "RandomInstances.h"
#include "algorithms/btitstar/BidirectionalSearch.h"

namespace btit::btitstar::testing {
namespace {

constexpr std::uint32_t kInstances = 2000;

bool isSound(const std::string& policy) {
  return makeTerminationPolicy(policy)->isSound();
}

bool sameCost(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) {
    return a == b;
  }
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

// The instance's graph seen through the SearchGraph interface, recording every isValid call
// the search makes, independently of the search's own edgesEvaluated counter and of the
// graph's validityChecks() (both count at that same call).
class RecordingGraph : public SearchGraph {
 public:
  explicit RecordingGraph(ExplicitGraph& graph) : graph_(graph) {}
  VertexId root(Direction d) const override { return graph_.root(d); }
  std::size_t vertexCount() const override { return graph_.vertexCount(); }
  double heuristic(Direction d, VertexId v) const override { return graph_.heuristic(d, v); }
  void neighbours(Direction d, VertexId v, std::vector<Arc>& out) override {
    graph_.neighbours(d, v, out);
  }
  bool isValid(Direction d, VertexId v, VertexId y) override {
    checks.emplace_back(d, v, y);
    const bool valid = graph_.isValid(d, v, y);
    rejected += valid ? 0 : 1;
    return valid;
  }
  double minimumArcCost() const override { return graph_.minimumArcCost(); }

  std::vector<std::tuple<Direction, VertexId, VertexId>> checks;  ///< Every call, in order.
  std::size_t rejected = 0;                                       ///< Calls that said invalid.

 private:
  ExplicitGraph& graph_;
};

// Every collision check the search reports is one it made, of a real arc out of a vertex it
// expanded on that side, and no directed edge is checked twice in one search (closed sets are
// per direction, nothing is reopened, so each arc is considered at most once).
std::string checkEdgeEvaluations(const ExplicitGraph& graph, const RecordingGraph& recorded,
                                 const SearchResult& result) {
  if (result.edgesEvaluated != recorded.checks.size()) {
    return "edgesEvaluated " + std::to_string(result.edgesEvaluated) + " but " +
           std::to_string(recorded.checks.size()) + " isValid calls";
  }
  std::set<std::pair<Direction, VertexId>> expanded;
  for (const ExpansionRecord& e : result.expanded) {
    expanded.emplace(e.side, e.vertex);
  }
  std::set<std::tuple<Direction, VertexId, VertexId>> seen;
  for (const auto& [d, v, y] : recorded.checks) {
    const std::string edge =
        std::string(toString(d)) + " " + std::to_string(v) + "-" + std::to_string(y);
    const ExplicitArc* arc = d == Direction::Forward ? graph.findArc(v, y) : graph.findArc(y, v);
    if (arc == nullptr) {
      return "checked " + edge + ", which is not an arc";
    }
    if (expanded.count({d, v}) == 0) {
      return "checked " + edge + " without expanding " + std::to_string(v) + " on that side";
    }
    if (!seen.emplace(d, v, y).second) {
      return "checked " + edge + " twice";
    }
  }
  return "";
}

// One case per registered policy (a policy added to the registry gets its own case, e.g.
// btitstar.Oracle/RegisteredPolicy.SoundEqualsDijkstraElseValidPathsNeverCheaper/meet_safe).
// With an initial incumbent C0 a search reports only paths cheaper than C0: for a sound policy
// the optimum when it is below C0, otherwise infinity and no path; for any policy a valid path
// never cheaper than the optimum.
class RegisteredPolicy : public ::testing::TestWithParam<std::string> {};

TEST_P(RegisteredPolicy, SoundEqualsDijkstraElseValidPathsNeverCheaper) {
  const std::string policy = GetParam();
  std::size_t solvable = 0, unsolvable = 0, aboveOptimum = 0, rejectedChecks = 0;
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
    for (int variant = 0; variant < 3; ++variant) {  // update on, update off, no pruning
      const bool heuristicUpdate = variant != 1;
      for (double c0 : incumbents) {
        SearchOptions options;
        options.termination = policy;
        options.heuristicUpdate = heuristicUpdate;
        options.prune = variant != 2;
        options.initialIncumbent = c0;
        options.recordExpansions = true;
        RecordingGraph recorded(graph);
        const SearchResult result = BidirectionalSearch(recorded, options).run();
        const std::string where =
            instance.description + ", policy " + policy + ", heuristic update " +
            (heuristicUpdate ? "on" : "off") + ", C0 " + std::to_string(c0) + ", returned " +
            std::to_string(result.cost) + ", optimum " + std::to_string(optimum);
        const std::string evaluations = checkEdgeEvaluations(graph, recorded, result);
        ASSERT_EQ(evaluations, "") << where;
        rejectedChecks += recorded.rejected;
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
  EXPECT_GT(solvable, kInstances / 2);
  EXPECT_GT(unsolvable, 20u);
  EXPECT_GT(rejectedChecks, 1000u);  // invalid edges were met, so validity mattered
  RecordProperty("aboveOptimum", std::to_string(aboveOptimum));
}

std::string caseName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Oracle, RegisteredPolicy, ::testing::ValuesIn(terminationPolicyNames()),
                         caseName);

// The oracle above holds the sound policies to Dijkstra: at least one must be registered, or it
// would check nothing but validity.
TEST(Oracle, SomeRegisteredPolicyIsHeldToTheOptimum) {
  EXPECT_FALSE(soundTerminationPolicyNames().empty());
}

// MM-style keys (heuristic update on) meet in the middle: no expanded vertex has g > C*/2.
TEST(Oracle, SoundAndMeetPoliciesExpandNoVertexPastHalfTheOptimum) {
  std::size_t solvable = 0, expansions = 0;
  for (std::uint32_t seed = 0; seed < kInstances; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    const double optimum = optimalCost(instance.graph);
    if (!std::isfinite(optimum)) {
      continue;
    }
    ++solvable;
    for (const char* policy : {"mm", "meet-safe", "meet"}) {
      SearchOptions options;
      options.termination = policy;
      options.recordExpansions = true;
      const SearchResult result = BidirectionalSearch(instance.graph, options).run();
      expansions += result.expanded.size();
      for (const ExpansionRecord& e : result.expanded) {
        ASSERT_LE(e.costToCome, optimum / 2 + 1e-9 * optimum)
            << instance.description << ", policy " << policy << ", " << toString(e.side)
            << " expansion of " << e.vertex;
      }
    }
  }
  EXPECT_GT(solvable, kInstances / 2);
  EXPECT_GT(expansions, 3 * solvable);  // the bound was checked on real searches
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
