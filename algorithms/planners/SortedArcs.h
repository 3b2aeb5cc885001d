// SortedArcs: a vertex's arcs kept sorted by key across graph changes, costing only new arcs.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "algorithms/btitstar/SearchGraph.h"

namespace btit::planners {

/// Brings a vertex's arc list, sorted by a key of each arc, up to date with its current
/// neighbour ids: arcs whose target is no longer a neighbour are dropped, the others keep
/// their cost and their place, and only the neighbours without an arc are costed, sorted
/// among themselves and merged in.
///
/// Why: after every batch the graph's version changes and BTIT* asked again for the arcs of
/// every vertex it expanded, looking up each arc's cached cost in the edge records and sorting
/// the whole list; perf put about 40% of a 2 s run on lab_dir in that rebuild (the record
/// lookups alone 23%), while a batch adds only a few neighbours to a vertex and removes a few.
///
/// The order is that of a full rebuild that sorts (key, position of the target in ids) whenever
/// no two arcs share a key; on equal keys an arc kept from before comes first. Keys and costs of
/// a kept arc must not change between calls (BTIT*: c(a, b) is computed once per ordered pair
/// and h is fixed per vertex), and ids must name the same vertices as the targets of the kept
/// arcs (after the graph is cleared, start over from an empty list).
///
/// ArcType is an aggregate whose first two members are `target` and `cost` (btitstar::Arc, or a
/// graph's own arc that carries more, e.g. what it knows of the edge's validity): a kept arc
/// keeps every member, a new one is made as ArcType{target, cost} (the others value-initialised).
template <class ArcType>
class SortedArcsOf {
 public:
  using Arc = ArcType;
  using VertexId = btitstar::VertexId;

  /// Updates arcs (sorted by key(arc) on entry, e.g. empty) to the neighbour ids, each below
  /// vertexCount. cost(y) gives the cost of a new arc to y; key(arc) its sort key; stop() is
  /// asked after every `every` costs: when it says true the update ends early with the arcs
  /// costed so far (still sorted, every cost exact, some neighbours missing) and returns false.
  /// Returns true when arcs holds exactly one arc per neighbour. Costs are asked only for
  /// neighbours without an arc (count them with cost).
  template <class Cost, class Key, class Stop>
  bool update(std::vector<Arc>& arcs, const std::vector<VertexId>& ids, std::size_t vertexCount,
              Cost&& cost, Key&& key, Stop&& stop, std::size_t every) {
    if (mark_.size() < vertexCount) mark_.resize(vertexCount, 0);
    const std::uint64_t neighbour = ++stamp_;  // y is in ids
    const std::uint64_t covered = ++stamp_;    // y is in ids and has an arc
    for (VertexId y : ids) mark_[y] = neighbour;
    std::size_t kept = 0;
    for (const Arc& arc : arcs) {
      if (arc.target < mark_.size() && mark_[arc.target] == neighbour) {
        mark_[arc.target] = covered;
        arcs[kept++] = arc;
      }
    }
    arcs.resize(kept);
    keyed_.clear();
    fresh_.clear();
    bool complete = true;
    std::size_t sinceCheck = 0;
    for (VertexId y : ids) {
      if (mark_[y] != neighbour) continue;  // kept, or a repeated id already costed
      if (++sinceCheck == every) {
        sinceCheck = 0;
        if (stop()) {
          complete = false;
          break;
        }
      }
      mark_[y] = covered;
      const Arc arc{y, cost(y)};
      keyed_.push_back({key(arc), fresh_.size()});
      fresh_.push_back(arc);
    }
    if (fresh_.empty()) return complete;
    std::sort(keyed_.begin(), keyed_.end());
    // Merge in place from the back (the kept arcs are sorted by key already; on equal keys the
    // kept one comes first): a merge into a second buffer swapped with the list allocated a
    // buffer at almost every update (malloc and page faults: 4% of a 2 s run on lab_dir).
    std::size_t i = arcs.size();    // kept arcs not yet placed: [0, i)
    std::size_t j = keyed_.size();  // new arcs not yet placed: keyed_[0, j)
    arcs.resize(arcs.size() + fresh_.size());
    std::size_t out = arcs.size();
    while (j > 0) {
      const auto& [k, at] = keyed_[j - 1];
      if (i > 0 && k < key(arcs[i - 1])) {
        arcs[--out] = arcs[--i];
      } else {
        arcs[--out] = fresh_[at];
        --j;
      }
    }
    return complete;
  }

  /// Forgets the marks (e.g. when the graph is cleared; not needed for correctness).
  void clear() {
    std::vector<std::uint64_t>().swap(mark_);
    stamp_ = 0;
  }

 private:
  std::vector<std::uint64_t> mark_;  // per vertex: the stamp of the update that last saw it
  std::uint64_t stamp_ = 0;
  std::vector<std::pair<double, std::size_t>> keyed_;  // (key, index in fresh_) of new arcs
  std::vector<Arc> fresh_;
};

/// SortedArcsOf over the search's own arcs.
using SortedArcs = SortedArcsOf<btitstar::Arc>;

}  // namespace btit::planners
