// The search's contracts: policy registry, improvement callback, abort, degenerate inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "DijkstraOracle.h"
#include "RandomInstances.h"
#include "algorithms/btitstar/BidirectionalSearch.h"
#include "common/Error.h"

namespace btit::btitstar::testing {
namespace {

TEST(Contract, OppositeSwapsDirections) {
  EXPECT_EQ(opposite(Direction::Forward), Direction::Backward);
  EXPECT_EQ(opposite(Direction::Backward), Direction::Forward);
  EXPECT_NE(index(Direction::Forward), index(Direction::Backward));
}

TEST(Contract, UnknownPolicyNameIsAnInputErrorNamingItAndTheAllowedNames) {
  try {
    makeTerminationPolicy("meet-fast");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("meet-fast"), std::string::npos) << message;
    for (const std::string& name : terminationPolicyNames()) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
  ExplicitGraph graph(2, 0, 1);
  SearchOptions options;
  options.termination = "bogus";
  EXPECT_THROW(BidirectionalSearch(graph, options), InputError);
}

TEST(Contract, EveryRegisteredNameBuildsAPolicyOfThatName) {
  for (const std::string& name : terminationPolicyNames()) {
    EXPECT_EQ(makeTerminationPolicy(name)->name(), name);
  }
}

// MEET_SPEC Sec. 3 and Sec. 4: on weighted graphs exhaustive, meet-safe (TC1a) and mm are
// sound; MEET's other conditions and the first intersection are not. The tests that pick
// policies by isSound() (the oracles) rely on each built-in policy's answer; a policy added to
// the registry states its own, which the oracle then holds it to.
TEST(Contract, TheBuiltInPoliciesSayWhatTheSpecFindsAboutTheirSoundness) {
  const std::map<std::string, bool> spec = {{"exhaustive", true},
                                            {"meet-safe", true},
                                            {"mm", true},
                                            {"first-intersection", false},
                                            {"meet", false},
                                            {"meet-tc2", false},
                                            {"first-intersection-then-meet", false}};
  for (const auto& [name, sound] : spec) {
    ASSERT_NE(terminationPolicies().lookup(name), nullptr) << name << " is not registered";
    EXPECT_EQ(makeTerminationPolicy(name)->isSound(), sound) << name;
  }
  const std::vector<std::string> soundNames = soundTerminationPolicyNames();
  for (const std::string& name : terminationPolicyNames()) {
    const bool listed = std::find(soundNames.begin(), soundNames.end(), name) != soundNames.end();
    EXPECT_EQ(listed, makeTerminationPolicy(name)->isSound()) << name;
  }
}

// The registry's own contract: names unique and one word, each entry builds a policy of its
// name, and a program's registration is refused with an InputError when it breaks either.
TEST(Contract, RegisteringAPolicyChecksItsNameAndItsFactory) {
  const std::vector<std::string> names = terminationPolicyNames();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  const auto expectRefused = [](TerminationPolicyEntry entry, const std::string& fragment) {
    try {
      registerTerminationPolicy(std::move(entry));
      FAIL() << "registered";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectRefused({"meet-safe", "again", [] { return makeTerminationPolicy("meet-safe"); }},
                "the name is taken");
  expectRefused({"odd, name", "", [] { return makeTerminationPolicy("meet-safe"); }}, "one word");
  expectRefused({"not-meet-safe", "", [] { return makeTerminationPolicy("meet-safe"); }},
                "got 'meet-safe'");
  expectRefused({"nothing", "", nullptr}, "got none");
  EXPECT_EQ(terminationPolicyNames(), names);  // nothing refused was added
}

TEST(Contract, ExplicitGraphRejectsBadArcs) {
  ExplicitGraph graph(3, 0, 2);
  EXPECT_THROW(graph.addArc(0, 3, 1.0), InputError);
  EXPECT_THROW(graph.addArc(1, 1, 1.0), InputError);
  EXPECT_THROW(graph.addArc(0, 1, 0.0), InputError);
  EXPECT_THROW(graph.addArc(0, 1, -1.0), InputError);
  graph.addArc(0, 1, 1.0);
  EXPECT_THROW(graph.addArc(0, 1, 2.0), InputError);
  EXPECT_THROW(ExplicitGraph(2, 0, 5), InputError);
}

TEST(Contract, ImprovementCallbackReportsStrictlyDecreasingValidPaths) {
  std::size_t callbacks = 0;
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    for (const std::string& policy : terminationPolicyNames()) {
      double last = kInfinity;
      std::size_t lastExpansions = 0;
      SearchOptions options;
      options.termination = policy;
      options.onImprovement = [&](double cost, const std::vector<VertexId>& path,
                                  std::size_t expansions) {
        ++callbacks;
        std::string why;
        const double pathCost = checkedPathCost(instance.graph, path, &why);
        ASSERT_GE(pathCost, 0.0) << why;
        EXPECT_NEAR(pathCost, cost, 1e-9 * std::max(1.0, cost));
        EXPECT_LT(cost, last);
        last = cost;
        // The expansions so far: at least one (a meeting is found by an expansion), never
        // decreasing, and never more than the run's total.
        EXPECT_GE(expansions, 1u);
        EXPECT_GE(expansions, lastExpansions);
        lastExpansions = expansions;
      };
      const SearchResult result = BidirectionalSearch(instance.graph, options).run();
      EXPECT_EQ(result.cost, last) << instance.description << ", " << policy;
      EXPECT_LE(lastExpansions, result.totalExpansions());
    }
  }
  EXPECT_GT(callbacks, 300u);
}

TEST(Contract, FirstIntersectionStopsAtTheFirstImprovingMeeting) {
  std::size_t solvable = 0;
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    RandomInstance instance = makeRandomInstance(seed);
    if (std::isinf(optimalCost(instance.graph))) {
      continue;
    }
    ++solvable;
    for (const char* policy : {"first-intersection", "first-intersection-then-meet"}) {
      SearchOptions options;
      options.termination = policy;
      const SearchResult result = BidirectionalSearch(instance.graph, options).run();
      EXPECT_EQ(result.improvements, 1u) << instance.description;
      EXPECT_EQ(result.stopReason, StopReason::FirstIntersection) << instance.description;
    }
  }
  EXPECT_GT(solvable, 150u);
}

TEST(Contract, AbortPredicateEndsTheSearchBeforeTheNextExpansion) {
  RandomInstance instance = makeRandomInstance(7);
  std::size_t calls = 0;
  SearchOptions options;
  options.termination = "exhaustive";
  options.abort = [&] { return ++calls > 1; };
  const SearchResult result = BidirectionalSearch(instance.graph, options).run();
  EXPECT_EQ(result.stopReason, StopReason::Aborted);
  EXPECT_EQ(result.totalExpansions(), 1u);
}

TEST(Contract, StartEqualToGoalIsTheZeroCostSingleVertexPath) {
  ExplicitGraph graph(3, 1, 1);
  graph.addArc(1, 2, 1.0);
  for (const std::string& policy : terminationPolicyNames()) {
    SearchOptions options;
    options.termination = policy;
    const SearchResult result = BidirectionalSearch(graph, options).run();
    EXPECT_EQ(result.cost, 0.0) << policy;
    EXPECT_EQ(result.path, std::vector<VertexId>{1}) << policy;
  }
}

TEST(Contract, InvalidEdgesAreNeverOnTheReturnedPath) {
  ExplicitGraph graph(3, 0, 2);
  graph.addArc(0, 2, 1.0, false);
  graph.addArc(0, 1, 1.0);
  graph.addArc(1, 2, 1.0);
  for (const std::string& policy : terminationPolicyNames()) {
    SearchOptions options;
    options.termination = policy;
    const SearchResult result = BidirectionalSearch(graph, options).run();
    EXPECT_EQ(result.cost, 2.0) << policy;
    EXPECT_EQ(result.path, (std::vector<VertexId>{0, 1, 2})) << policy;
  }
}

TEST(Contract, SearchCanBeRunAgainWithTheSameResult) {
  RandomInstance instance = makeRandomInstance(11);
  SearchOptions options;
  options.termination = "meet-safe";
  BidirectionalSearch search(instance.graph, options);
  const SearchResult first = search.run();
  const SearchResult second = search.run();
  EXPECT_EQ(first.cost, second.cost);
  EXPECT_EQ(first.path, second.path);
  EXPECT_EQ(first.expansions, second.expansions);
}

}  // namespace
}  // namespace btit::btitstar::testing
