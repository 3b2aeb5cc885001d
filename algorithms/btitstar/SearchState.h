// The state of one BTIT* search that termination policies may read: g, parents, closed sets,
// static heuristics, keys and the incumbent.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "algorithms/btitstar/SearchGraph.h"

namespace btit::btitstar {

/// Per-direction search data and the incumbent of one run of BidirectionalSearch. The search
/// writes it; policies get it read-only.
class SearchState {
 public:
  /// Sizes the tables for graph and copies its static heuristics (read once per search);
  /// inflation e >= 1 scales h in the keys (see keyFor).
  SearchState(const SearchGraph& graph, bool heuristicUpdate, double initialIncumbent,
              double inflation = 1.0);
  /// The state a new SearchState(graph, ...) would be, in this one's memory: a planner searches
  /// a graph that grows by a batch at a time, and a fresh state per search faulted in its pages
  /// again every batch (3.5% of a 2 s BTIT* run on lab_dir). The tables grow geometrically.
  void reset(const SearchGraph& graph, bool heuristicUpdate, double initialIncumbent,
             double inflation = 1.0);

  /// Number of vertices.
  std::size_t vertexCount() const { return records_[0].size(); }
  /// Root of direction d (start or goal).
  VertexId root(Direction d) const { return roots_[index(d)]; }
  /// g_D(v): best cost found from root_D (infinity when v is not generated on d).
  double costToCome(Direction d, VertexId v) const { return records_[index(d)][v].g; }
  /// Static h_D(v) from the graph (MEET_SPEC Sec. 1).
  double heuristic(Direction d, VertexId v) const { return records_[index(d)][v].h; }
  /// Parent of v in the tree of direction d (kNoVertex for the root or an ungenerated vertex).
  VertexId parent(Direction d, VertexId v) const { return records_[index(d)][v].parent; }
  /// True once v has been expanded on d (closed sets are per direction, MEET_SPEC Sec. 1).
  bool isClosed(Direction d, VertexId v) const { return records_[index(d)][v].closed; }
  /// True while a queue entry of v pushed with cost-to-come g is live on d: v is still open and
  /// its g has not changed since the push (the lazy-deletion test, see liveTop).
  bool isLive(Direction d, VertexId v, double g) const {
    return !isClosed(d, v) && g == costToCome(d, v);
  }
  /// True when g_D(v) > h_D(v): v is pivotal on d (MEET_SPEC Sec. 1, strict).
  bool isPivotal(Direction d, VertexId v) const { return costToCome(d, v) > heuristic(d, v); }
  /// Queue key of v on d with its current g (see keyFor).
  double key(Direction d, VertexId v) const { return keyFor(d, v, costToCome(d, v)); }
  /// Queue key of v on d if its g were g: with the heuristic update (component C1, h <- max(h,
  /// g), Alg. 2 l. 20) k = g + max(e h, g) = max(g + e h, 2g), MM's pr when e = 1; without it
  /// k = g + e h. e is the inflation (1 unless SearchOptions::inflation says otherwise).
  double keyFor(Direction d, VertexId v, double g) const;
  /// The heuristic inflation e >= 1 of the keys.
  double inflation() const { return inflation_; }
  /// Whether keys use the on-the-fly heuristic update (component C1).
  bool heuristicUpdate() const { return heuristicUpdate_; }
  /// Cost C of the incumbent: the initial incumbent C0, or the best meeting found since.
  double incumbentCost() const { return incumbentCost_; }
  /// The graph's lower bound on arc costs (epsilon of MM and of MEET's TC2).
  double minimumArcCost() const { return minimumArcCost_; }

  /// A per-vertex, per-side flag that the termination policy of the search may keep (MEET's
  /// post(v)). It lives in the vertex's record, which the search touches whenever the policy
  /// would: a table of its own costs a cache miss per successor on large graphs (moving MEET's
  /// flags here from a bit table took its check at 1e6 open vertices from about 70 to 53 ns,
  /// experiments/bench/NOTES.md). Only the policy running the search may use it, and it clears
  /// the flags in begin().
  bool policyMark(Direction d, VertexId v) const { return records_[index(d)][v].policyMark; }
  /// Sets the policy flag of v on d (the flag is policy scratch, not search state: const).
  void setPolicyMark(Direction d, VertexId v) const { records_[index(d)][v].policyMark = true; }
  /// Clears every policy flag (O(vertices), as a policy's begin() would clear its own table).
  void clearPolicyMarks() const;

 private:
  friend class BidirectionalSearch;
  friend class SearchStateEditor;  // experiments/bench: builds open lists for benchmarks

  // What the search and the policies read of one vertex on one side, in one record: an
  // expansion touches g, h, the parent and the closed flag of the same vertex together, and
  // the vertices it touches lie at random places, so four tables cost four cache misses where
  // one record (32 bytes, never straddling a 64-byte line) costs one.
  struct alignas(32) Record {
    double g = kInfinity;
    double h = 0.0;
    VertexId parent = kNoVertex;
    bool closed = false;
    mutable bool policyMark = false;  // see policyMark()
  };
  /// The record of v on d, for the search's writes.
  Record& record(Direction d, VertexId v) { return records_[index(d)][v]; }

  std::array<VertexId, 2> roots_;
  std::array<std::vector<Record>, 2> records_;
  bool heuristicUpdate_ = true;
  double inflation_ = 1.0;
  double incumbentCost_ = kInfinity;
  double minimumArcCost_ = 0.0;
};

/// The top of a lazily deleted heap (a std::priority_queue of entries with a vertex and the g it
/// was pushed with) of direction d: pops the entries no longer live (SearchState::isLive) and
/// returns the first live one, nullptr when none is left. Each entry is popped at most once, so
/// a call costs O(1) amortised besides the pops. The pointer is valid until the heap changes.
template <typename Heap>
const typename Heap::value_type* liveTop(Heap& heap, const SearchState& state, Direction d) {
  while (!heap.empty()) {
    const auto& entry = heap.top();
    if (state.isLive(d, entry.vertex, entry.g)) {
      return &entry;
    }
    heap.pop();
  }
  return nullptr;
}

}  // namespace btit::btitstar
