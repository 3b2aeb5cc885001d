#include "DijkstraOracle.h"

#include <set>
#include <utility>

#include "common/ShortestPaths.h"

namespace btit::btitstar::testing {

std::vector<double> dijkstraDistances(const ExplicitGraph& graph, VertexId source, bool reverse,
                                      bool allArcs) {
  const std::size_t n = graph.vertexCount();
  std::vector<std::vector<std::pair<VertexId, double>>> adjacency(n);
  for (const ExplicitArc& a : graph.arcs()) {
    if (!a.valid && !allArcs) {
      continue;
    }
    if (reverse) {
      adjacency[a.to].push_back({a.from, a.cost});
    } else {
      adjacency[a.from].push_back({a.to, a.cost});
    }
  }
  return dijkstra(
             n, {source},
             [&](std::size_t v, const auto& visit) {
               for (const auto& [w, c] : adjacency[v]) visit(w, c);
             },
             kEveryArcValid)
      .distance;
}

double optimalCost(const ExplicitGraph& graph) {
  return dijkstraDistances(graph, graph.root(Direction::Forward),
                           false)[graph.root(Direction::Backward)];
}

double checkedPathCost(const ExplicitGraph& graph, const std::vector<VertexId>& path,
                       std::string* why) {
  if (path.empty() || path.front() != graph.root(Direction::Forward) ||
      path.back() != graph.root(Direction::Backward)) {
    *why = "path does not run from start to goal";
    return -1.0;
  }
  std::set<VertexId> seen;
  double cost = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!seen.insert(path[i]).second) {
      *why = "vertex " + std::to_string(path[i]) + " repeats";
      return -1.0;
    }
    if (i + 1 == path.size()) {
      break;
    }
    const ExplicitArc* arc = graph.findArc(path[i], path[i + 1]);
    if (arc == nullptr || !arc->valid) {
      *why = "no valid arc " + std::to_string(path[i]) + "->" + std::to_string(path[i + 1]);
      return -1.0;
    }
    cost += arc->cost;
  }
  return cost;
}

}  // namespace btit::btitstar::testing
