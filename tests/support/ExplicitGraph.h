// A SearchGraph given by explicit adjacency lists: the test fixture of the BTIT* search core.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "algorithms/btitstar/SearchGraph.h"

namespace btit::btitstar {

/// One directed arc of an ExplicitGraph as stored: from -> to with its cost and validity.
struct ExplicitArc {
  VertexId from = kNoVertex;  ///< Tail of the arc.
  VertexId to = kNoVertex;    ///< Head of the arc.
  double cost = 0.0;          ///< Directed cost c(from, to).
  bool valid = true;          ///< False when the edge is "in collision": isValid rejects it.
};

/// A directed graph held in memory: arcs in insertion order (which fixes successor order, as
/// MEET_SPEC Sec. 6 requires), optional invalid arcs and two heuristic tables (zero by
/// default). It counts isValid calls so tests can check the search's edge evaluations. It can
/// grow between searches (addVertex, addArc, removeArc, isolateVertex: ids stay stable), as
/// the planner's graph does from batch to batch, and can cache validity like a planner.
class ExplicitGraph : public SearchGraph {
 public:
  /// A graph of vertexCount vertices and no arcs, searched from start to goal. Throws
  /// InputError when start or goal is not a vertex.
  ExplicitGraph(std::size_t vertexCount, VertexId start, VertexId goal);

  /// Adds the directed arc from -> to. Throws InputError for an unknown vertex, a self-loop,
  /// a duplicate arc or a cost that is not positive and finite.
  void addArc(VertexId from, VertexId to, double cost, bool valid = true);
  /// Adds u -> v and v -> u with the same cost and validity (an undirected edge).
  void addEdge(VertexId u, VertexId v, double cost, bool valid = true);
  /// Sets the static heuristic of v in direction d.
  void setHeuristic(Direction d, VertexId v, double value);
  /// Sets the whole heuristic table of direction d (vertexCount values).
  void setHeuristics(Direction d, const std::vector<double>& values);
  /// Appends a vertex with the given heuristics; its id is the old vertexCount().
  VertexId addVertex(double forwardHeuristic = 0.0, double backwardHeuristic = 0.0);
  /// Removes the arc from -> to, keeping the order of the others; InputError if there is none.
  void removeArc(VertexId from, VertexId to);
  /// Removes every arc into or out of v (a pruned vertex); v keeps its id.
  void isolateVertex(VertexId v);
  /// When on, isValid remembers its answers and knownValidity reports them (a planner's edge
  /// cache); off (the default) knownValidity knows nothing and every isValid is a check.
  void setCachesValidity(bool on) { cachesValidity_ = on; }

  /// All arcs, in insertion order.
  const std::vector<ExplicitArc>& arcs() const { return arcs_; }
  /// The arc from -> to, or nullptr when there is none.
  const ExplicitArc* findArc(VertexId from, VertexId to) const;
  /// Number of isValid calls so far.
  std::size_t validityChecks() const { return validityChecks_; }
  /// Number of distinct directed edges isValid was ever asked about (the collision checks of a
  /// graph that caches).
  std::size_t distinctEdgesChecked() const { return checked_.size(); }
  /// True when isValid has answered true for the directed edge from -> to.
  bool passedValidation(VertexId from, VertexId to) const;
  /// True when h_F and h_B are consistent on every arc and zero at goal and start respectively.
  bool heuristicsConsistent(double tolerance = 1e-12) const;

  /// The start (Forward) or the goal (Backward).
  VertexId root(Direction d) const override { return roots_[index(d)]; }
  /// Number of vertices.
  std::size_t vertexCount() const override { return outArcs_.size(); }
  /// The stored heuristic of v in direction d.
  double heuristic(Direction d, VertexId v) const override { return heuristics_[index(d)][v]; }
  /// Outgoing arcs (Forward) or incoming arcs (Backward) of v, in insertion order.
  void neighbours(Direction d, VertexId v, std::vector<Arc>& out) override;
  /// The stored validity of the directed edge (Forward v -> y, Backward y -> v).
  bool isValid(Direction d, VertexId v, VertexId y) override;
  /// The answer of an earlier isValid for that edge when caching is on, else nullopt.
  std::optional<bool> knownValidity(Direction d, VertexId v, VertexId y) override;
  /// The cheapest arc cost, valid or not (0 for a graph without arcs).
  double minimumArcCost() const override { return minimumArcCost_; }

 private:
  void checkVertex(VertexId v, const char* field) const;
  void reindex();
  static std::uint64_t edgeKey(VertexId from, VertexId to) {
    return (static_cast<std::uint64_t>(from) << 32) | to;
  }

  VertexId roots_[2];
  std::vector<ExplicitArc> arcs_;
  std::vector<std::vector<std::size_t>> outArcs_;  // arc indices by tail, insertion order
  std::vector<std::vector<std::size_t>> inArcs_;   // arc indices by head, insertion order
  std::vector<double> heuristics_[2];
  double minimumArcCost_ = 0.0;
  std::size_t validityChecks_ = 0;
  bool cachesValidity_ = false;
  std::unordered_map<std::uint64_t, bool> checked_;  // every edge isValid answered, and how
};

}  // namespace btit::btitstar
