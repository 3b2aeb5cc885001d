// Random directed graphs with asymmetric positive costs, invalid arcs and consistent
// heuristics, for the oracle tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tests/support/ExplicitGraph.h"

namespace btit::btitstar::testing {

/// One random instance and a description of how it was drawn (for failure messages).
struct RandomInstance {
  ExplicitGraph graph;      ///< The graph with its heuristics.
  std::string description;  ///< Seed, size, cost kind and heuristic kind.
};

/// The instance of the given seed (deterministic): 2-25 vertices, arc density 5-45%, costs
/// integer 1-4 (many ties), in {1, 2}, or real in [0.1, 10]; about 15% invalid arcs;
/// heuristics zero, or factor * exact distance over all arcs with factor 1, 0.5 or uniform in
/// [0, 1], floored for integer costs (flooring keeps consistency when costs are integers).
RandomInstance makeRandomInstance(std::uint32_t seed);

/// A random undirected unit-cost graph of the given seed (5-44 vertices, edge density 15%)
/// with integer consistent heuristics: floor(factor * exact distance), factor 1, 0.5 or 0.
RandomInstance makeUnitCostInstance(std::uint32_t seed);

/// A random graph that grows batch by batch like the planner's RGG: each batch adds vertices
/// (ids in order of arrival, never reused) and arcs, may drop arcs (a neighbourhood that
/// shrank) and may prune vertices (they lose every arc and keep their id). Costs and validity
/// of an edge never change; heuristics are factor * exact distances over the union of all
/// batches, so they are admissible and consistent on every batch.
class GrowingInstance {
 public:
  /// The sequence of the given seed (deterministic): 4-30 vertices over 2-5 batches, costs and
  /// heuristics drawn as in makeRandomInstance, about 15% invalid edges; graph() is batch 0.
  explicit GrowingInstance(std::uint32_t seed);
  /// The graph of the current batch (the same object throughout: searches may keep it).
  ExplicitGraph& graph() { return graph_; }
  /// Number of batches.
  std::size_t batches() const { return batches_; }
  /// The current batch, 0 .. batches() - 1.
  std::size_t batch() const { return batch_; }
  /// Turns graph() into the next batch's graph; false (and no change) after the last batch.
  bool advance();
  /// Seed, sizes and kinds, for failure messages.
  const std::string& description() const { return description_; }

 private:
  struct UniverseArc {
    VertexId from, to;
    double cost;
    bool valid;
    std::size_t firstBatch, endBatch;  // present in batches [firstBatch, endBatch)
  };
  bool present(const UniverseArc& a, std::size_t b) const;
  void applyBatch(std::size_t b);

  ExplicitGraph graph_;
  std::size_t batches_ = 0;
  std::size_t batch_ = 0;
  std::vector<std::size_t> arrival_;  // batch in which each vertex arrives (sorted by id)
  std::vector<std::size_t> pruned_;   // batch from which it has no arcs (batches_: never)
  std::vector<double> hForward_, hBackward_;
  std::vector<UniverseArc> universe_;
  std::string description_;
};

}  // namespace btit::btitstar::testing
