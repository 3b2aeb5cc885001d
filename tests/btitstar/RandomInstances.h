// Random directed graphs with asymmetric positive costs, invalid arcs and consistent
// heuristics, for the oracle tests.
#pragma once

#include <cstdint>
#include <string>

#include "algorithms/btitstar/ExplicitGraph.h"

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

}  // namespace btit::btitstar::testing
