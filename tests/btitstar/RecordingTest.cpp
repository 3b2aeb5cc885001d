// A recorded search (SearchOptions::events): the events replay the search exactly, recording
// changes no decision, and each termination check reports the values its decision rests on.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "RandomInstances.h"
#include "algorithms/btitstar/BidirectionalSearch.h"
#include "common/SearchEvents.h"

namespace btit::btitstar::testing {
namespace {

// Rebuilds both trees from the events and keeps what the tests compare.
class ReplayRecorder : public SearchEvents {
 public:
  struct Check {
    bool after;
    double incumbent;
    std::string stop;
    std::map<std::string, double> values;
    std::array<double, 2> topKey;
  };
  struct Improvement {
    double cost;
    std::vector<VertexId> path;
    bool treesAgree;  // the replayed trees held the path's two halves when it was reported
  };

  void searchStarted(double) override {
    parent_[0].clear();
    parent_[1].clear();
    ++searches;
  }
  void treeCleared(SearchSide side) override { parent_[static_cast<int>(side)].clear(); }
  void expanded(SearchSide side, VertexId v, double g, double) override {
    expansions.push_back(
        {side == SearchSide::Forward ? Direction::Forward : Direction::Backward, v, g});
  }
  void edgeChecked(SearchSide, VertexId tail, VertexId head, bool valid) override {
    ++edgeChecks;
    if (valid) validEdges.insert({tail, head});
  }
  void reached(SearchSide side, VertexId v, VertexId parent, double) override {
    parent_[static_cast<int>(side)][v] = parent;
    if (parent != kNoVertex) {
      // The directed edge the tree edge stands for: forward parent -> v, backward v -> parent.
      treeEdges.insert(side == SearchSide::Forward ? std::make_pair(parent, v)
                                                   : std::make_pair(v, parent));
    }
  }
  void detached(SearchSide side, VertexId v) override { parent_[static_cast<int>(side)].erase(v); }
  void met(SearchSide, VertexId, VertexId, double, bool improving) override {
    meetings += improving ? 1 : 0;
  }
  void improved(double cost, const std::vector<VertexId>& path) override {
    improvements.push_back({cost, path, halvesInTrees(path)});
  }
  void terminationChecked(const TerminationCheckEvent& check) override {
    Check c{check.afterExpansion, check.incumbent, check.stop ? check.stop : "", {}, check.topKey};
    for (std::size_t k = 0; k < check.count; ++k) c.values[check.names[k]] = check.values[k];
    checks.push_back(c);
  }
  void searchEnded(const char* reason) override { lastStop = reason; }

  std::vector<ExpansionRecord> expansions;
  std::size_t edgeChecks = 0, meetings = 0, searches = 0;
  std::set<std::pair<VertexId, VertexId>> validEdges, treeEdges;
  std::vector<Improvement> improvements;
  std::vector<Check> checks;
  std::string lastStop;

 private:
  VertexId parentOf(int side, VertexId v) const {
    const auto it = parent_[side].find(v);
    return it == parent_[side].end() ? kNoVertex - 1 : it->second;
  }
  // Some split j: path[0..j] is a forward branch, path[j..] a backward one, in the replay.
  bool halvesInTrees(const std::vector<VertexId>& path) const {
    for (std::size_t j = 0; j < path.size(); ++j) {
      bool ok = parentOf(0, path[0]) == kNoVertex && parentOf(1, path.back()) == kNoVertex;
      for (std::size_t k = 1; ok && k <= j; ++k) ok = parentOf(0, path[k]) == path[k - 1];
      for (std::size_t k = j; ok && k + 1 < path.size(); ++k)
        ok = parentOf(1, path[k]) == path[k + 1];
      if (ok) return true;
    }
    return false;
  }
  std::array<std::map<VertexId, VertexId>, 2> parent_;
};

struct Mode {
  TreeReuse reuse;
  EdgeEvaluation evaluation;
};
const std::vector<Mode> kModes = {{TreeReuse::Restart, EdgeEvaluation::Eager},
                                  {TreeReuse::Persist, EdgeEvaluation::Eager},
                                  {TreeReuse::Restart, EdgeEvaluation::Lazy},
                                  {TreeReuse::Persist, EdgeEvaluation::Lazy}};

SearchOptions optionsFor(const std::string& policy, const Mode& mode) {
  SearchOptions options;
  options.termination = policy;
  options.treeReuse = mode.reuse;
  options.edgeEvaluation = mode.evaluation;
  options.recordExpansions = true;
  return options;
}

bool sameExpansions(const std::vector<ExpansionRecord>& a, const std::vector<ExpansionRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].side != b[k].side || a[k].vertex != b[k].vertex ||
        std::memcmp(&a[k].costToCome, &b[k].costToCome, sizeof(double)) != 0) {
      return false;
    }
  }
  return true;
}

// On growing graphs, every policy in every mode: the search with a recorder takes the same
// decisions as without (same expansions bit for bit, checks, costs, paths, stops), and the
// events replay it: the expansions are the search's, one event per termination check and per
// isValid call, the last incumbent is the result, each incumbent's halves are branches of the
// replayed trees, and (eager) every tree edge of a restart search passed a recorded check.
TEST(Recording, EventsReplayTheSearchAndRecordingChangesNoDecision) {
  std::size_t batches = 0, improvements = 0, checks = 0;
  for (const std::string& policy : terminationPolicyNames()) {
    for (const Mode& mode : kModes) {
      for (std::uint32_t seed = 0; seed < 60; ++seed) {
        GrowingInstance plain(seed), recorded(seed);
        ReplayRecorder recorder;
        SearchOptions withEvents = optionsFor(policy, mode);
        withEvents.events = &recorder;
        BidirectionalSearch a(plain.graph(), optionsFor(policy, mode));
        BidirectionalSearch b(recorded.graph(), withEvents);
        double c0 = kInfinity;
        do {
          a.setInitialIncumbent(c0);
          b.setInitialIncumbent(c0);
          recorder.expansions.clear();
          const std::size_t checksBefore = recorder.checks.size();
          const std::size_t improvementsBefore = recorder.improvements.size();
          const SearchResult ra = a.run();
          const SearchResult rb = b.run();
          const std::string where = policy + " " + toString(mode.reuse) + " " +
                                    toString(mode.evaluation) + " " + plain.description();
          ASSERT_TRUE(sameExpansions(ra.expanded, rb.expanded)) << where;
          ASSERT_EQ(ra.path, rb.path) << where;
          ASSERT_EQ(std::memcmp(&ra.cost, &rb.cost, sizeof(double)), 0) << where;
          ASSERT_EQ(ra.edgesEvaluated, rb.edgesEvaluated) << where;
          ASSERT_EQ(ra.terminationChecks, rb.terminationChecks) << where;
          ASSERT_EQ(ra.stopReason, rb.stopReason) << where;

          EXPECT_TRUE(sameExpansions(recorder.expansions, rb.expanded)) << where;
          EXPECT_EQ(recorder.checks.size() - checksBefore, rb.terminationChecks) << where;
          EXPECT_EQ(recorder.lastStop, toString(rb.stopReason)) << where;
          ASSERT_EQ(recorder.improvements.size() - improvementsBefore, rb.improvements) << where;
          if (rb.improvements > 0) {
            EXPECT_EQ(recorder.improvements.back().cost, rb.cost) << where;
            EXPECT_EQ(recorder.improvements.back().path, rb.path) << where;
          }
          for (std::size_t k = improvementsBefore; k < recorder.improvements.size(); ++k) {
            EXPECT_TRUE(recorder.improvements[k].treesAgree) << where;
          }
          improvements += rb.improvements;
          checks += rb.terminationChecks;
          ++batches;
          c0 = std::min(c0, rb.cost);
        } while (plain.advance() && recorded.advance());
        // The graph does not cache: each isValid call is a check, and one event.
        EXPECT_EQ(recorder.edgeChecks, recorded.graph().validityChecks());
        if (mode.reuse == TreeReuse::Restart && mode.evaluation == EdgeEvaluation::Eager) {
          for (const auto& edge : recorder.treeEdges) {
            EXPECT_TRUE(recorder.validEdges.count(edge) == 1)
                << policy << " edge " << edge.first << "->" << edge.second;
          }
        }
      }
    }
  }
  // Not vacuous: many batches, incumbents and checks were compared.
  EXPECT_GT(batches, 5000u);
  EXPECT_GT(improvements, 1000u);
  EXPECT_GT(checks, 20000u);
}

// What each policy reports it compared decides its stops: meet-safe and MEET's TC1a stop
// exactly when k_min reaches C; MM exactly when C reaches its bound; MEET's TC1b when the other
// top is not pivotal and its key reached C. Counted, so the cases are really exercised.
TEST(Recording, EachCheckExplainsTheValuesItsDecisionRestsOn) {
  std::map<std::string, std::size_t> explained, stops;
  for (const std::string& policy : {std::string("meet-safe"), std::string("mm"),
                                    std::string("meet"), std::string("meet-tc2")}) {
    for (std::uint32_t seed = 0; seed < 400; ++seed) {
      GrowingInstance instance(seed);
      ReplayRecorder recorder;
      SearchOptions options = optionsFor(policy, kModes[1]);
      options.events = &recorder;
      BidirectionalSearch search(instance.graph(), options);
      double c0 = kInfinity;
      do {
        search.setInitialIncumbent(c0);
        c0 = std::min(c0, search.run().cost);
      } while (instance.advance());
      for (const auto& c : recorder.checks) {
        const bool finite = c.incumbent < kInfinity;
        if (c.after) {
          if (policy == "meet-safe" || policy == "mm") {
            EXPECT_TRUE(c.values.empty()) << policy;
          }
          if (c.values.count("Sk") != 0) ++explained[policy + " Sk"];
          continue;
        }
        ASSERT_EQ(c.values.empty(), !finite) << policy << " seed " << seed;
        if (!finite) continue;
        if (policy == "mm") {
          const double bound = c.values.at("bound");
          EXPECT_EQ(c.stop == "mm-bound", c.incumbent <= bound) << seed;
          EXPECT_EQ(bound, std::max({c.values.at("C_pr"), c.values.at("fmin_F"),
                                     c.values.at("fmin_B"), c.values.at("gmin_F+gmin_B+eps")}));
        } else {
          const double kMin = c.values.at("k_min");
          EXPECT_EQ(kMin, std::min(c.topKey[0], c.topKey[1]));
          if (policy == "meet-safe") {
            EXPECT_EQ(c.stop == "TC1a", kMin >= c.incumbent) << seed;
          } else {
            EXPECT_EQ(c.stop == "TC1a", kMin >= c.incumbent) << seed;
            if (c.stop == "TC1b") {
              EXPECT_GE(c.values.at("k_other"), c.incumbent);
              EXPECT_EQ(c.values.at("other_pivotal?"), 0.0);
            }
            if (policy == "meet-tc2" && c.stop == "TC2") {
              EXPECT_GT(c.values.at("gF+gB+eps"), c.incumbent);
            }
          }
        }
        ++explained[policy];
        if (!c.stop.empty()) ++stops[policy + " " + c.stop];
      }
    }
  }
  for (const char* name : {"meet-safe", "mm", "meet", "meet-tc2"}) {
    EXPECT_GT(explained[name], 500u) << name;
  }
  EXPECT_GT(explained["meet Sk"], 100u);
  for (const char* stop : {"meet-safe TC1a", "mm mm-bound", "meet TC1a", "meet TC1b"}) {
    EXPECT_GT(stops[stop], 20u) << stop;
  }
}

}  // namespace
}  // namespace btit::btitstar::testing
