// The graph a BTIT* search runs on: directed arcs with costs, validity and heuristics.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "algorithms/btitstar/Direction.h"
#include "common/Vertices.h"

namespace btit::btitstar {

// VertexId, kNoVertex and kInfinity are btit's (common/Vertices.h), shared with EIT*'s core.
using btit::kInfinity;
using btit::kNoVertex;
using btit::VertexId;

/// One arc as seen from the vertex being expanded: the vertex at its other end and the cost of
/// the directed edge it stands for (Forward: c(v, target); Backward: c(target, v)).
struct Arc {
  VertexId target = kNoVertex;  ///< The neighbour reached by the arc.
  double cost = 0.0;            ///< Directed edge cost, > 0.
};

/// The implicit graph of one BTIT* search (the RGG of the current batch in the planner, an
/// explicit graph in tests). The search is the only caller; it never stores an Arc beyond one
/// expansion, so neighbours may be generated on demand.
///
/// Contract: costs are positive; heuristics are admissible and consistent over the arcs the
/// graph yields (Forward: h(v) <= c(v, y) + h(y) and h(goal) = 0; Backward: h(y) <= c(v, y) + h(v)
/// and h(start) = 0). The sound termination policies rely on it (MEET_SPEC Sec. 1).
class SearchGraph {
 public:
  /// Virtual destructor: graphs are used through this interface.
  virtual ~SearchGraph() = default;

  /// Root of the search in direction d: the start (Forward) or the goal (Backward).
  virtual VertexId root(Direction d) const = 0;
  /// Number of vertices; ids are 0 .. vertexCount() - 1.
  virtual std::size_t vertexCount() const = 0;
  /// Static admissible, consistent estimate: Forward of d(v, goal), Backward of d(start, v).
  virtual double heuristic(Direction d, VertexId v) const = 0;
  /// Replaces out by the arcs out of v in direction d: Forward yields (y, c(v, y)), Backward
  /// yields (y, c(y, v)). Their order is the order successors are generated in.
  virtual void neighbours(Direction d, VertexId v, std::vector<Arc>& out) = 0;
  /// Validity (collision check) of the directed edge an arc stands for: Forward v -> y,
  /// Backward y -> v. Eager evaluation calls it when the arc would improve g (non-lazy BTIT*,
  /// Alg. 2 l. 9); lazy evaluation only for the edges of a candidate solution, always with
  /// Direction::Forward. May be expensive, so an implementation should cache it per directed
  /// edge (and report the cache through knownValidity).
  virtual bool isValid(Direction d, VertexId v, VertexId y) = 0;
  /// What is already known, without a collision check, about the validity of the edge an arc
  /// stands for (Forward v -> y, Backward y -> v): true / false once checked (a cache hit),
  /// nullopt when unknown. Lazy evaluation reads it to skip known-invalid arcs and to avoid
  /// re-checking known-valid ones; eager evaluation reads it before isValid, and a known edge
  /// then needs neither isValid nor a termination check. It must be cheap and must agree with
  /// isValid. Default: nothing is known.
  virtual std::optional<bool> knownValidity(Direction d, VertexId v, VertexId y) {
    (void)d, (void)v, (void)y;
    return std::nullopt;
  }
  /// A lower bound on every arc cost, MM's epsilon (Holte et al. 2016) and MEET's TC2 epsilon;
  /// 0 when unknown, which is always correct (in a continuous RGG the shortest edge tends to 0).
  virtual double minimumArcCost() const { return 0.0; }
};

}  // namespace btit::btitstar
