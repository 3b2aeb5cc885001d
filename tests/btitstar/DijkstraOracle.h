// An independent shortest-path oracle for ExplicitGraph: plain Dijkstra over its valid arcs.
#pragma once

#include <string>
#include <vector>

#include "tests/support/ExplicitGraph.h"

namespace btit::btitstar::testing {

/// Distances from source to every vertex over the valid arcs (forward) or to source
/// (reversed arcs, reverse = true); infinity when unreachable. With allArcs, invalid arcs count
/// too.
std::vector<double> dijkstraDistances(const ExplicitGraph& graph, VertexId source, bool reverse,
                                      bool allArcs = false);

/// Optimal start-goal cost over the valid arcs (infinity when there is no path).
double optimalCost(const ExplicitGraph& graph);

/// Recomputed cost of path (start .. goal) when every consecutive pair is a valid arc and no
/// vertex repeats; otherwise a negative value, with the reason in why.
double checkedPathCost(const ExplicitGraph& graph, const std::vector<VertexId>& path,
                       std::string* why);

}  // namespace btit::btitstar::testing
