// btit's one shortest-path oracle: textbook Dijkstra (binary heap, lazy deletion) over directed
// arcs given by a callback. Every search core and planner test, and btit_theorem1, check their
// costs against it; it shares no code with the searches it checks.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace btit {

/// Shortest paths from a set of sources over the vertices 0..n-1.
struct ShortestPaths {
  /// parent of a source or of a vertex not reached.
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  /// Least cost from any source (infinity when unreached). Exact for every settled vertex; a
  /// search stopped at its target leaves upper bounds on the vertices it did not settle.
  std::vector<double> distance;
  /// The previous vertex on a least-cost path (kNone at the sources and unreached vertices).
  std::vector<std::size_t> parent;

  /// The vertices of a least-cost path from a source to target (empty when unreached).
  std::vector<std::size_t> pathTo(std::size_t target) const {
    std::vector<std::size_t> path;
    if (target >= distance.size() ||
        !(distance[target] < std::numeric_limits<double>::infinity())) {
      return path;
    }
    for (std::size_t v = target; v != kNone; v = parent[v]) {
      path.insert(path.begin(), v);
    }
    return path;
  }
};

/// Dijkstra from sources: arcs(v, visit) calls visit(y, cost) for every arc v -> y (cost >= 0).
/// An arc is taken only when valid(v, y), which is asked only of an arc that would lower y's
/// distance (so an expensive check, a motion validation, runs only where it matters). With a
/// target, the search stops once the target is settled.
template <typename Arcs, typename Valid>
ShortestPaths dijkstra(std::size_t n, const std::vector<std::size_t>& sources, Arcs&& arcs,
                       Valid&& valid, std::size_t target = ShortestPaths::kNone) {
  ShortestPaths paths;
  paths.distance.assign(n, std::numeric_limits<double>::infinity());
  paths.parent.assign(n, ShortestPaths::kNone);
  std::vector<bool> settled(n, false);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const std::size_t source : sources) {
    paths.distance[source] = 0.0;
    open.push({0.0, source});
  }
  while (!open.empty()) {
    const auto [cost, v] = open.top();
    open.pop();
    if (settled[v]) {
      continue;
    }
    settled[v] = true;
    if (v == target) {
      break;
    }
    arcs(v, [&](std::size_t y, double arcCost) {
      if (settled[y] || !(cost + arcCost < paths.distance[y]) || !valid(v, y)) {
        return;
      }
      paths.distance[y] = cost + arcCost;
      paths.parent[y] = v;
      open.push({paths.distance[y], y});
    });
  }
  return paths;
}

/// The validity of dijkstra's arcs when every arc given is valid.
inline constexpr auto kEveryArcValid = [](std::size_t, std::size_t) { return true; };

}  // namespace btit
