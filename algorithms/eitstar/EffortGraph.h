// The graph an EIT* search runs on: stable vertex ids, a symmetric adjacency, and per directed
// pair an admissible cost, a best-estimate cost, a true cost, and checks by rank.
#pragma once

#include <cstddef>
#include <vector>

#include "common/Vertices.h"

namespace btit::eitstar {

// VertexId, kNoVertex and kInfinity are btit's (common/Vertices.h), shared with BTIT*'s core.
// Ids are stable for the life of a search: a pruned vertex keeps its id and simply stops
// appearing as a neighbour.
using btit::kInfinity;
using btit::kNoVertex;
using btit::VertexId;

/// The edge-implicit graph of an EIT* search (EIT_SPEC Sec. 2): the random geometric graph of the
/// current batch in the planner, an explicit graph in tests.
///
/// Every edge is a directed motion a => b. Its validity is decided by checking its E(a => b)
/// states by rank (rank 0 first; the planner's ranks are the bisection order along the steering
/// trajectory), so a search can check the first n ranks sparsely and the rest later.
///
/// Contract: neighbours are symmetric (y in neighbours(x) iff x in neighbours(y); EIT_SPEC
/// Sec. 3.4 item 6) and never contain x; heuristicCost(a, b) <= trueCost(a, b) and obeys the
/// triangle inequality over every triple (so h_s and h_g, built from it, are consistent); true
/// costs are positive.
class EffortGraph {
 public:
  /// Virtual destructor: graphs are used through this interface.
  virtual ~EffortGraph() = default;

  /// Number of vertex ids handed out so far (ids are 0 .. vertexCount() - 1; never shrinks).
  virtual std::size_t vertexCount() const = 0;
  /// The start vertices (forward roots).
  virtual const std::vector<VertexId>& starts() const = 0;
  /// The goal vertices (reverse roots).
  virtual const std::vector<VertexId>& goals() const = 0;
  /// The neighbours of v in the current graph (symmetric; may change only between batches).
  virtual const std::vector<VertexId>& neighbours(VertexId v) = 0;
  /// Admissible estimate h^(a => b) of the cost of the motion a => b.
  virtual double heuristicCost(VertexId a, VertexId b) = 0;
  /// Best (possibly inadmissible) estimate e^(a => b); the admissible one by default.
  virtual double estimatedCost(VertexId a, VertexId b) { return heuristicCost(a, b); }
  /// True cost c(a => b); asked only for edges whose every rank was found valid.
  virtual double trueCost(VertexId a, VertexId b) = 0;
  /// E(a => b) >= 1: the number of states a full check of a => b evaluates.
  virtual int fullChecks(VertexId a, VertexId b) = 0;
  /// Checks the ranks [begin, end) of a => b (0 <= begin < end <= E); returns the first
  /// invalid rank, or end when all are valid.
  virtual int check(VertexId a, VertexId b, int begin, int end) = 0;
};

}  // namespace btit::eitstar
