// EIT*'s two edge queues (EIT_SPEC Sec. 2): the forward queue with its focal selection rule, and
// the lexicographic reverse queue. Both replace an entry on re-insertion and order ties by the
// edge's ids, so a search is deterministic.
#pragma once

#include <cstdint>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "algorithms/eitstar/EffortGraph.h"

namespace btit::eitstar {

/// An ordered pair of vertices as one 64-bit key (first in the high half).
inline std::uint64_t pairKey(VertexId a, VertexId b) {
  return (static_cast<std::uint64_t>(a) << 32) | b;
}
/// The source (high half) of a pair key.
inline VertexId keySource(std::uint64_t key) {
  return static_cast<VertexId>(key >> 32);
}
/// The target (low half) of a pair key.
inline VertexId keyTarget(std::uint64_t key) {
  return static_cast<VertexId>(key & 0xFFFFFFFFu);
}

/// epsilon * x with epsilon = infinity meaning "no bound" (infinity, even for x = 0).
inline double inflate(double epsilon, double x) {
  return epsilon == kInfinity ? kInfinity : epsilon * x;
}

/// The keys of a forward edge (u, v), the motion u => v.
struct ForwardKeys {
  double lowerBound = kInfinity;  ///< g(u) + h^(u => v) + h^_r(v)
  double estimate = kInfinity;    ///< g(u) + e^(u => v) + e^_r(v)
  double effort = kInfinity;      ///< f_r(v) + rem(u => v)
};

/// The forward queue: a map from (u, v) to its keys with three ordered indices.
class ForwardQueue {
 public:
  /// Inserts (u, v) or replaces its keys.
  void insertOrUpdate(VertexId u, VertexId v, const ForwardKeys& keys);
  /// Whether (u, v) is queued.
  bool contains(VertexId u, VertexId v) const { return entries_.count(pairKey(u, v)) != 0; }
  /// The keys of a queued edge.
  const ForwardKeys& keys(VertexId u, VertexId v) const { return entries_.at(pairKey(u, v)); }
  /// Removes (u, v) if queued.
  void erase(VertexId u, VertexId v);
  /// Whether no edge is queued.
  bool empty() const { return entries_.empty(); }
  /// Number of queued edges.
  std::size_t size() const { return entries_.size(); }
  /// Least lower bound (infinity when empty).
  double minLowerBound() const;
  /// The edge the focal rule selects for suboptimality factor epsilon (EIT_SPEC Sec. 2):
  /// among the edges with est <= eps C take e1 of least effort (ties: smaller lb); return e1 if
  /// est(e1) < eps L, else the least-est edge if C < eps L, else the least-lb edge.
  /// Requires a non-empty queue.
  std::pair<VertexId, VertexId> front(double epsilon) const;
  /// Removes and returns front(epsilon).
  std::pair<VertexId, VertexId> pop(double epsilon);
  /// Removes every edge.
  void clear();
  /// The queued edges (keys), in key order.
  std::vector<std::uint64_t> edges() const;
  /// The sources x of queued edges (x, v), for key refreshes when v's reverse values change.
  std::vector<VertexId> sourcesOf(VertexId v) const;
  /// The number of queued edges (x, v).
  std::size_t sourceCount(VertexId v) const {
    const auto it = sources_.find(v);
    return it == sources_.end() ? 0 : it->second.size();
  }
  /// True when the three indices agree with the map (bookkeeping check for tests).
  bool consistent() const;

 private:
  using ByLb = std::tuple<double, std::uint64_t>;
  using ByEst = std::tuple<double, double, std::uint64_t>;
  using ByEff = std::tuple<double, double, std::uint64_t>;
  std::unordered_map<std::uint64_t, ForwardKeys> entries_;
  std::set<ByLb> byLb_;
  std::set<ByEst> byEst_;
  std::set<ByEff> byEff_;
  std::unordered_map<VertexId, std::vector<VertexId>> sources_;
  // front(epsilon) is asked before every step and the queue changes far less often.
  mutable bool cached_ = false;
  mutable double cachedEpsilon_ = 0.0;
  mutable std::pair<VertexId, VertexId> cachedFront_;
};

/// The keys of a reverse edge (s, t), the motion t => s, compared lexicographically.
struct ReverseKeys {
  double k1 = kInfinity;  ///< h^_r(s) + h^(t => s) + h_s(t)
  double k2 = kInfinity;  ///< h^_r(s) + h^(t => s)
  double k3 = kInfinity;  ///< f_r(s) + rem(t => s) + f_s(t)
};

/// The reverse queue, ordered by (k1, k2, k3), ties by (s, t): a binary heap with a position
/// per queued edge, so a re-inserted edge is updated in place.
class ReverseQueue {
 public:
  /// Inserts (s, t) or replaces its keys.
  void insertOrUpdate(VertexId s, VertexId t, const ReverseKeys& keys);
  /// Whether (s, t) is queued.
  bool contains(VertexId s, VertexId t) const { return position_.count(pairKey(s, t)) != 0; }
  /// Whether no edge is queued.
  bool empty() const { return heap_.empty(); }
  /// Number of queued edges.
  std::size_t size() const { return heap_.size(); }
  /// Least k1 (infinity when empty).
  double minK1() const { return heap_.empty() ? kInfinity : heap_.front().k1; }
  /// Removes and returns the least edge (s, t). Requires a non-empty queue.
  std::pair<VertexId, VertexId> pop();
  /// Removes every edge.
  void clear();
  /// True when the heap is ordered and the positions agree with it (bookkeeping check).
  bool consistent() const;

 private:
  struct Element {
    double k1, k2, k3;
    std::uint64_t key;
    bool operator<(const Element& other) const {
      return std::tie(k1, k2, k3, key) < std::tie(other.k1, other.k2, other.k3, other.key);
    }
  };
  void place(std::size_t index, const Element& element);
  void siftUp(std::size_t index);
  void siftDown(std::size_t index);
  std::vector<Element> heap_;
  std::unordered_map<std::uint64_t, std::size_t> position_;
};

}  // namespace btit::eitstar
