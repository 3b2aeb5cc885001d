// MEET_SPEC Sec. 6: the hand-checked graphs (a), (b), (c) and the regression cases R1, R2.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "algorithms/btitstar/BidirectionalSearch.h"
#include "tests/support/ExplicitGraph.h"

namespace btit::btitstar::testing {
namespace {

// A small graph over single-letter vertices; the start is 'S', the goal 'T'.
class LetterGraph {
 public:
  LetterGraph(const std::string& letters, const std::vector<std::tuple<char, char, double>>& arcs,
              bool undirected, const std::map<char, double>& hF, const std::map<char, double>& hB)
      : letters_(letters), graph_(letters.size(), id('S'), id('T')) {
    for (auto [u, v, c] : arcs) {
      if (undirected) {
        graph_.addEdge(id(u), id(v), c);
      } else {
        graph_.addArc(id(u), id(v), c);
      }
    }
    for (auto [v, h] : hF) {
      graph_.setHeuristic(Direction::Forward, id(v), h);
    }
    for (auto [v, h] : hB) {
      graph_.setHeuristic(Direction::Backward, id(v), h);
    }
    EXPECT_TRUE(graph_.heuristicsConsistent());
  }

  // Runs one search and returns it; trace() then lists its expansions as "F:S B:T ...".
  SearchResult run(const std::string& policy, bool heuristicUpdate = true) {
    SearchOptions options;
    options.termination = policy;
    options.heuristicUpdate = heuristicUpdate;
    options.recordExpansions = true;
    return BidirectionalSearch(graph_, options).run();
  }

  std::string trace(const SearchResult& result) const {
    std::string out;
    for (const ExpansionRecord& e : result.expanded) {
      if (!out.empty()) {
        out += ' ';
      }
      out += e.side == Direction::Forward ? "F:" : "B:";
      out += letters_[e.vertex];
    }
    return out;
  }

  std::string path(const SearchResult& result) const {
    std::string out;
    for (VertexId v : result.path) {
      out += letters_[v];
    }
    return out;
  }

 private:
  VertexId id(char c) const { return static_cast<VertexId>(letters_.find(c)); }

  std::string letters_;
  ExplicitGraph graph_;
};

LetterGraph graphA() {
  return LetterGraph(
      "SABCT",
      {{'S', 'A', 4}, {'S', 'B', 1}, {'A', 'C', 3}, {'A', 'T', 4}, {'B', 'C', 3}, {'C', 'T', 2}},
      false, {{'S', 6}, {'A', 4}, {'B', 5}, {'C', 2}, {'T', 0}},
      {{'S', 0}, {'A', 4}, {'B', 1}, {'C', 4}, {'T', 6}});
}

LetterGraph graphB() {
  return LetterGraph(
      "SABT",
      {{'S', 'B', 1}, {'S', 'T', 4}, {'A', 'T', 1}, {'B', 'S', 1}, {'T', 'S', 4}, {'T', 'A', 1}},
      false, {{'S', 2}, {'A', 0}, {'B', 2}, {'T', 0}}, {{'S', 0}, {'A', 2}, {'B', 0}, {'T', 2}});
}

LetterGraph graphC() {
  return LetterGraph("SABT", {{'S', 'A', 4}, {'A', 'B', 2}, {'A', 'T', 4}, {'B', 'T', 2}}, false,
                     {{'S', 4}, {'A', 2}, {'B', 1}, {'T', 0}},
                     {{'S', 0}, {'A', 2}, {'B', 3}, {'T', 4}});
}

LetterGraph graphR1() {
  return LetterGraph(
      "SABT", {{'S', 'A', 3}, {'S', 'B', 2}, {'S', 'T', 5}, {'A', 'T', 1}, {'B', 'T', 3}}, true,
      {{'S', 4}, {'A', 1}, {'B', 3}, {'T', 0}}, {{'S', 0}, {'A', 3}, {'B', 2}, {'T', 4}});
}

LetterGraph graphR2() {
  return LetterGraph("SABCT",
                     {{'S', 'A', 1},
                      {'S', 'C', 1},
                      {'A', 'C', 1},
                      {'A', 'T', 3},
                      {'B', 'C', 1},
                      {'B', 'T', 1},
                      {'C', 'T', 3}},
                     true, {{'S', 1}, {'A', 1}, {'B', 0}, {'C', 1}, {'T', 0}},
                     {{'S', 0}, {'A', 1}, {'B', 2}, {'C', 1}, {'T', 3}});
}

TEST(SpecGraphs, GraphAMeetStopsOnTc1aAfterThreeExpansions) {
  LetterGraph g = graphA();
  const SearchResult r = g.run("meet");
  EXPECT_EQ(r.cost, 6.0);
  EXPECT_EQ(g.trace(r), "F:S B:T F:B");
  EXPECT_EQ(r.stopReason, StopReason::TC1a);
  EXPECT_EQ(g.path(r), "SBCT");
}

TEST(SpecGraphs, GraphAMmStopsAfterThreeExpansions) {
  LetterGraph g = graphA();
  const SearchResult r = g.run("mm");
  EXPECT_EQ(r.cost, 6.0);
  EXPECT_EQ(r.totalExpansions(), 3u) << g.trace(r);
  EXPECT_EQ(r.stopReason, StopReason::MmBound);
}

TEST(SpecGraphs, GraphBMeetStopsOnTc3AfterTwoExpansions) {
  LetterGraph g = graphB();
  const SearchResult r = g.run("meet");
  EXPECT_EQ(r.cost, 4.0);
  EXPECT_EQ(g.trace(r), "F:S B:T");
  EXPECT_EQ(r.stopReason, StopReason::TC3);
}

TEST(SpecGraphs, GraphBMmStopsAfterThreeExpansions) {
  LetterGraph g = graphB();
  const SearchResult r = g.run("mm");
  EXPECT_EQ(r.cost, 4.0);
  EXPECT_EQ(g.trace(r), "F:S B:T F:B");
  EXPECT_EQ(r.stopReason, StopReason::MmBound);
}

TEST(SpecGraphs, GraphBTc1aOnlyStopsAfterFourExpansions) {
  LetterGraph g = graphB();
  const SearchResult r = g.run("meet-safe");
  EXPECT_EQ(r.cost, 4.0);
  EXPECT_EQ(r.totalExpansions(), 4u) << g.trace(r);
  EXPECT_EQ(r.stopReason, StopReason::TC1a);
}

TEST(SpecGraphs, GraphCMeetStopsOnTc1aAfterThreeExpansions) {
  LetterGraph g = graphC();
  const SearchResult r = g.run("meet");
  EXPECT_EQ(r.cost, 8.0);
  EXPECT_EQ(g.trace(r), "F:S B:T B:B");
  EXPECT_EQ(r.stopReason, StopReason::TC1a);
}

TEST(SpecGraphs, GraphCMmStopsAfterTwoExpansionsWithEpsilonTwo) {
  LetterGraph g = graphC();
  const SearchResult r = g.run("mm");
  EXPECT_EQ(r.cost, 8.0);
  EXPECT_EQ(g.trace(r), "F:S B:T");
  EXPECT_EQ(r.stopReason, StopReason::MmBound);
}

TEST(SpecGraphs, GraphCTc2CannotFireBecauseTheForwardTopIsPivotal) {
  LetterGraph g = graphC();
  const SearchResult r = g.run("meet-tc2");
  EXPECT_EQ(r.cost, 8.0);
  EXPECT_EQ(r.stopReason, StopReason::TC1a);
}

TEST(SpecGraphs, RegressionR1MeetStopsEarlyOnTc1bWithCostFive) {
  LetterGraph g = graphR1();
  const SearchResult r = g.run("meet");
  EXPECT_EQ(r.cost, 5.0);
  EXPECT_EQ(r.stopReason, StopReason::TC1b);
  EXPECT_EQ(g.trace(r), "F:S");
}

TEST(SpecGraphs, RegressionR1MeetSafeReturnsTheOptimumFour) {
  LetterGraph g = graphR1();
  const SearchResult r = g.run("meet-safe");
  EXPECT_EQ(r.cost, 4.0);
  EXPECT_EQ(g.trace(r), "F:S B:T");
  EXPECT_EQ(r.stopReason, StopReason::TC1a);
  EXPECT_EQ(g.path(r), "SAT");
}

TEST(SpecGraphs, RegressionR2MeetStopsEarlyOnTc3WithCostFour) {
  LetterGraph g = graphR2();
  const SearchResult r = g.run("meet");
  EXPECT_EQ(r.cost, 4.0);
  EXPECT_EQ(g.trace(r), "F:S F:A F:C");
  EXPECT_EQ(r.stopReason, StopReason::TC3);
}

TEST(SpecGraphs, RegressionR2MeetSafeReturnsTheOptimumThree) {
  LetterGraph g = graphR2();
  const SearchResult r = g.run("meet-safe");
  EXPECT_EQ(r.cost, 3.0);
  EXPECT_EQ(r.stopReason, StopReason::TC1a);
  EXPECT_EQ(g.path(r), "SCBT");
}

TEST(SpecGraphs, RegressionCasesMmReturnTheOptimum) {
  LetterGraph r1 = graphR1();
  EXPECT_EQ(r1.run("mm").cost, 4.0);
  LetterGraph r2 = graphR2();
  EXPECT_EQ(r2.run("mm").cost, 3.0);
}

}  // namespace
}  // namespace btit::btitstar::testing
