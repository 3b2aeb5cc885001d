// Dijkstra on a planner's random geometric graph, for planner-level oracles: the graph is
// rebuilt from the planner's states and radius, independently of the planner's own neighbours.
#pragma once

#include <ompl/base/SpaceInformation.h>

#include <functional>
#include <limits>
#include <vector>

namespace btit::planners::testing {

/// A shortest path found by rggDijkstra.
struct ShortestPath {
  double cost = std::numeric_limits<double>::infinity();  ///< infinity: target unreachable
  std::vector<std::size_t> parent;                         ///< towards the source (n: none)
};

/// Dijkstra from source to target over the vertices 0..n-1 whose state is not null: y is a
/// neighbour of v when si->distance(v, y) <= radius, or when both are roots (start or goal:
/// the planners search the direct root edge before any batch). An arc v -> y costs price(v, y)
/// and exists when valid(v, y).
ShortestPath rggDijkstra(std::size_t n, const std::function<const ompl::base::State*(std::size_t)>& state,
                         const std::function<bool(std::size_t)>& root, double radius,
                         const ompl::base::SpaceInformationPtr& si, std::size_t source,
                         std::size_t target,
                         const std::function<double(std::size_t, std::size_t)>& price,
                         const std::function<bool(std::size_t, std::size_t)>& valid);

}  // namespace btit::planners::testing
