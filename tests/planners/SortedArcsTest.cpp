// SortedArcs against a full rebuild (cost every neighbour, sort by key) as the oracle, over
// random sequences of neighbour sets that drop, keep and add neighbours as batches do.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "algorithms/planners/SortedArcs.h"

namespace {

using btit::btitstar::Arc;
using btit::btitstar::VertexId;
using btit::planners::SortedArcs;

constexpr std::size_t kVertices = 400;

// A fixed cost per target and a fixed heuristic per vertex, all distinct (no equal keys).
struct Weights {
  std::vector<double> cost, h;
  explicit Weights(std::uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> u(0.1, 10.0);
    for (std::size_t v = 0; v < kVertices; ++v) {
      cost.push_back(u(random));
      h.push_back(u(random));
    }
  }
  double key(const Arc& arc) const { return arc.cost + h[arc.target]; }
};

std::vector<Arc> fullRebuild(const std::vector<VertexId>& ids, const Weights& w) {
  std::vector<Arc> arcs;
  for (VertexId y : ids) arcs.push_back({y, w.cost[y]});
  std::stable_sort(arcs.begin(), arcs.end(),
                   [&](const Arc& a, const Arc& b) { return w.key(a) < w.key(b); });
  return arcs;
}

void expectSameArcs(const std::vector<Arc>& got, const std::vector<Arc>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].target, want[i].target) << "position " << i;
    EXPECT_EQ(got[i].cost, want[i].cost) << "position " << i;
  }
}

// The next neighbour set: each old neighbour stays with probability keep, and new ones are drawn
// from every vertex (some old non-neighbours come back, as with a growing radius or k).
std::vector<VertexId> nextIds(const std::vector<VertexId>& ids, double keep, std::size_t added,
                              std::mt19937& random) {
  std::bernoulli_distribution stays(keep);
  std::uniform_int_distribution<VertexId> any(0, kVertices - 1);
  std::vector<VertexId> next;
  std::set<VertexId> seen;
  for (VertexId y : ids) {
    if (stays(random) && seen.insert(y).second) next.push_back(y);
  }
  for (std::size_t k = 0; k < added; ++k) {
    const VertexId y = any(random);
    if (seen.insert(y).second) next.push_back(y);
  }
  return next;
}

TEST(SortedArcs, EqualsAFullRebuildAndCostsOnlyTheNewNeighbours) {
  const Weights w(3);
  std::mt19937 random(11);
  SortedArcs sorter;
  int updatesKeepingAndAdding = 0;
  std::size_t costsSaved = 0;
  for (int sequence = 0; sequence < 20; ++sequence) {
    std::vector<Arc> arcs;
    std::vector<VertexId> ids;
    for (int batch = 0; batch < 15; ++batch) {
      const std::vector<VertexId> before = ids;
      ids = nextIds(ids, 0.8, 5 + random() % 40, random);
      std::set<VertexId> hadArc;
      for (const Arc& arc : arcs) hadArc.insert(arc.target);
      std::size_t costs = 0;
      std::set<VertexId> costed;
      const bool complete = sorter.update(
          arcs, ids, kVertices,
          [&](VertexId y) {
            ++costs;
            costed.insert(y);
            return w.cost[y];
          },
          [&](const Arc& arc) { return w.key(arc); }, [] { return false; }, 8);
      EXPECT_TRUE(complete);
      expectSameArcs(arcs, fullRebuild(ids, w));
      // Exactly the neighbours without an arc were costed, each once.
      std::size_t kept = 0;
      for (VertexId y : ids) {
        if (hadArc.count(y)) {
          ++kept;
          EXPECT_EQ(costed.count(y), 0U) << "kept neighbour " << y << " costed again";
        } else {
          EXPECT_EQ(costed.count(y), 1U) << "new neighbour " << y << " not costed";
        }
      }
      EXPECT_EQ(costs, ids.size() - kept);
      costsSaved += kept;
      if (kept > 0 && kept < ids.size() && !before.empty()) ++updatesKeepingAndAdding;
    }
  }
  // Non-vacuous: most updates both kept arcs and merged new ones in.
  EXPECT_GT(updatesKeepingAndAdding, 200);
  EXPECT_GT(costsSaved, 10000U);
}

TEST(SortedArcs, AnInterruptedUpdateKeepsSortedExactArcsAndTheNextOneCompletesThem) {
  const Weights w(5);
  std::mt19937 random(13);
  SortedArcs sorter;
  int interrupted = 0;
  for (int sequence = 0; sequence < 30; ++sequence) {
    std::vector<Arc> arcs;
    std::vector<VertexId> ids;
    for (int batch = 0; batch < 6; ++batch) {
      ids = nextIds(ids, 0.7, 30 + random() % 40, random);
      int asked = 0;
      const int stopAt = 1 + static_cast<int>(random() % 3);  // stop at the 1st..3rd question
      const bool complete = sorter.update(
          arcs, ids, kVertices, [&](VertexId y) { return w.cost[y]; },
          [&](const Arc& arc) { return w.key(arc); }, [&] { return ++asked == stopAt; }, 8);
      const std::vector<Arc> want = fullRebuild(ids, w);
      if (!complete) {
        ++interrupted;
        // Sorted, exact costs, only neighbours, each once: the full rebuild restricted to them.
        std::set<VertexId> present;
        for (const Arc& arc : arcs) EXPECT_TRUE(present.insert(arc.target).second);
        std::vector<Arc> restricted;
        for (const Arc& arc : want) {
          if (present.count(arc.target)) restricted.push_back(arc);
        }
        expectSameArcs(arcs, restricted);
        EXPECT_LT(arcs.size(), ids.size());
        // The next update of the same set completes it.
        EXPECT_TRUE(sorter.update(
            arcs, ids, kVertices, [&](VertexId y) { return w.cost[y]; },
            [&](const Arc& arc) { return w.key(arc); }, [] { return false; }, 8));
      }
      expectSameArcs(arcs, want);
    }
  }
  EXPECT_GT(interrupted, 50);
}

TEST(SortedArcs, OnEqualKeysTheKeptArcComesFirst) {
  // Targets 1 and 2 have the same key; 1 is kept from before, 2 is new.
  const std::vector<double> cost{0.0, 1.0, 1.0, 3.0};
  const auto key = [&](const Arc& arc) { return cost[arc.target]; };
  SortedArcs sorter;
  std::vector<Arc> arcs;
  const auto byCost = [&](VertexId y) { return cost[y]; };
  ASSERT_TRUE(sorter.update(
      arcs, {3, 1}, 4, byCost, key, [] { return false; }, 8));
  ASSERT_TRUE(sorter.update(
      arcs, {2, 3, 1}, 4, byCost, key, [] { return false; }, 8));
  ASSERT_EQ(arcs.size(), 3U);
  EXPECT_EQ(arcs[0].target, 1U);
  EXPECT_EQ(arcs[1].target, 2U);
  EXPECT_EQ(arcs[2].target, 3U);
}

}  // namespace
