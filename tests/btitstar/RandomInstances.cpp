#include "RandomInstances.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "DijkstraOracle.h"

namespace btit::btitstar::testing {

namespace {

// Heuristic of a vertex from which the other root is unreachable: large but finite, so keys
// stay finite; consistency holds since such vertices only lead to unreachable ones.
constexpr double kUnreachableHeuristic = 1000.0;

std::vector<double> scaledHeuristic(const std::vector<double>& distance, double factor,
                                    bool floorValues) {
  std::vector<double> h(distance.size());
  for (std::size_t v = 0; v < distance.size(); ++v) {
    if (!std::isfinite(distance[v])) {
      h[v] = kUnreachableHeuristic;
    } else {
      h[v] = factor * distance[v];
      if (floorValues) {
        h[v] = std::floor(h[v]);
      }
    }
  }
  return h;
}

}  // namespace

RandomInstance makeRandomInstance(std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  const int n = integer(2, 25);
  const int costKind = integer(0, 2);  // 0: integer 1-4, 1: {1, 2}, 2: real
  const double density = uniform(0.05, 0.45);
  const VertexId start = 0;
  const VertexId goal = static_cast<VertexId>(n - 1);
  ExplicitGraph graph(static_cast<std::size_t>(n), start, goal);
  for (int u = 0; u < n; ++u) {
    for (int v = 0; v < n; ++v) {
      if (u == v || uniform(0.0, 1.0) >= density) {
        continue;
      }
      double cost = 0.0;
      switch (costKind) {
        case 0:
          cost = integer(1, 4);
          break;
        case 1:
          cost = integer(1, 2);
          break;
        default:
          cost = uniform(0.1, 10.0);
          break;
      }
      graph.addArc(static_cast<VertexId>(u), static_cast<VertexId>(v), cost,
                   uniform(0.0, 1.0) >= 0.15);
    }
  }
  const int heuristicKind = integer(0, 3);  // 0: zero, 1: exact, 2: half, 3: random factor
  double factor = 0.0;
  switch (heuristicKind) {
    case 1:
      factor = 1.0;
      break;
    case 2:
      factor = 0.5;
      break;
    case 3:
      factor = uniform(0.0, 1.0);
      break;
    default:
      break;
  }
  const bool floorValues = costKind != 2;
  // Exact distances over all arcs, valid or not: a lower bound on the valid-arc distance
  // (admissible) and consistent on every arc, which the search's contract asks for.
  if (heuristicKind != 0) {  // kind 0 keeps the graph's default zero heuristics
    graph.setHeuristics(
        Direction::Forward,
        scaledHeuristic(dijkstraDistances(graph, goal, true, true), factor, floorValues));
    graph.setHeuristics(
        Direction::Backward,
        scaledHeuristic(dijkstraDistances(graph, start, false, true), factor, floorValues));
  }
  const char* costs[] = {"integer 1-4", "{1,2}", "real"};
  const char* heuristics[] = {"zero", "exact", "half", "random factor"};
  return {std::move(graph), "seed " + std::to_string(seed) + ", n " + std::to_string(n) +
                                ", costs " + costs[costKind] + ", heuristic " +
                                heuristics[heuristicKind] + " (factor " + std::to_string(factor) +
                                ")"};
}

RandomInstance makeUnitCostInstance(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = 5 + static_cast<int>(rng() % 40);
  const VertexId goal = static_cast<VertexId>(n - 1);
  ExplicitGraph graph(static_cast<std::size_t>(n), 0, goal);
  for (int u = 0; u < n; ++u) {
    for (int v = u + 1; v < n; ++v) {
      if (unit(rng) < 0.15) {
        graph.addEdge(static_cast<VertexId>(u), static_cast<VertexId>(v), 1.0);
      }
    }
  }
  const double factors[] = {1.0, 0.5, 0.0};
  const double factor = factors[seed % 3];
  graph.setHeuristics(Direction::Forward,
                      scaledHeuristic(dijkstraDistances(graph, goal, true, true), factor, true));
  graph.setHeuristics(Direction::Backward,
                      scaledHeuristic(dijkstraDistances(graph, 0, false, true), factor, true));
  return {std::move(graph), "unit-cost seed " + std::to_string(seed) + ", n " + std::to_string(n) +
                                ", factor " + std::to_string(factor)};
}

GrowingInstance::GrowingInstance(std::uint32_t seed) : graph_(2, 0, 1) {
  std::mt19937 rng(seed ^ 0x9e3779b9u);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  const int n = integer(4, 30);
  batches_ = static_cast<std::size_t>(integer(2, 5));
  const int costKind = integer(0, 2);  // 0: integer 1-4, 1: {1, 2}, 2: real
  const double density = uniform(0.08, 0.4);
  // Start 0 and goal 1 are there from batch 0 and never pruned; the others arrive in order of
  // their ids and about one in five is pruned in a later batch.
  arrival_.assign(static_cast<std::size_t>(n), 0);
  for (int v = 2; v < n; ++v) {
    arrival_[v] = static_cast<std::size_t>(integer(0, static_cast<int>(batches_) - 1));
  }
  std::sort(arrival_.begin() + 2, arrival_.end());
  pruned_.assign(static_cast<std::size_t>(n), batches_);
  for (int v = 2; v < n; ++v) {
    if (arrival_[v] + 1 < batches_ && uniform(0.0, 1.0) < 0.2) {
      pruned_[v] = static_cast<std::size_t>(
          integer(static_cast<int>(arrival_[v]) + 1, static_cast<int>(batches_) - 1));
    }
  }
  ExplicitGraph all(static_cast<std::size_t>(n), 0, 1);  // the union, for the heuristics
  for (int u = 0; u < n; ++u) {
    for (int v = 0; v < n; ++v) {
      if (u == v || uniform(0.0, 1.0) >= density) {
        continue;
      }
      double cost = costKind == 0   ? integer(1, 4)
                    : costKind == 1 ? integer(1, 2)
                                    : uniform(0.1, 10.0);
      UniverseArc a{static_cast<VertexId>(u),  static_cast<VertexId>(v),           cost,
                    uniform(0.0, 1.0) >= 0.15, std::max(arrival_[u], arrival_[v]), batches_};
      if (a.firstBatch + 1 < batches_ && uniform(0.0, 1.0) < 0.2) {
        ++a.firstBatch;  // an arc that appears after both ends (a neighbourhood that grew)
      }
      if (a.firstBatch + 1 < batches_ && uniform(0.0, 1.0) < 0.15) {
        a.endBatch = static_cast<std::size_t>(
            integer(static_cast<int>(a.firstBatch) + 1, static_cast<int>(batches_) - 1));
      }
      all.addArc(a.from, a.to, cost, a.valid);
      universe_.push_back(a);
    }
  }
  const int heuristicKind = integer(0, 3);  // 0: zero, 1: exact, 2: half, 3: random factor
  const double factor = heuristicKind == 0   ? 0.0
                        : heuristicKind == 1 ? 1.0
                        : heuristicKind == 2 ? 0.5
                                             : uniform(0.0, 1.0);
  const bool floorValues = costKind != 2;
  hForward_ = scaledHeuristic(dijkstraDistances(all, 1, true, true), factor, floorValues);
  hBackward_ = scaledHeuristic(dijkstraDistances(all, 0, false, true), factor, floorValues);
  graph_.setHeuristics(Direction::Forward, {hForward_[0], hForward_[1]});
  graph_.setHeuristics(Direction::Backward, {hBackward_[0], hBackward_[1]});
  applyBatch(0);
  const char* costs[] = {"integer 1-4", "{1,2}", "real"};
  description_ = "growing seed " + std::to_string(seed) + ", n " + std::to_string(n) + ", " +
                 std::to_string(batches_) + " batches, costs " + costs[costKind] +
                 ", heuristic factor " + std::to_string(factor);
}

bool GrowingInstance::present(const UniverseArc& a, std::size_t b) const {
  return a.firstBatch <= b && b < a.endBatch && b < pruned_[a.from] && b < pruned_[a.to];
}

void GrowingInstance::applyBatch(std::size_t b) {
  for (std::size_t v = graph_.vertexCount(); v < arrival_.size() && arrival_[v] <= b; ++v) {
    graph_.addVertex(hForward_[v], hBackward_[v]);
  }
  for (const UniverseArc& a : universe_) {
    const bool was = b > 0 && present(a, b - 1);
    const bool is = present(a, b);
    if (was && !is) {
      graph_.removeArc(a.from, a.to);
    } else if (is && !was) {
      graph_.addArc(a.from, a.to, a.cost, a.valid);
    }
  }
  batch_ = b;
}

bool GrowingInstance::advance() {
  if (batch_ + 1 >= batches_) {
    return false;
  }
  applyBatch(batch_ + 1);
  return true;
}

}  // namespace btit::btitstar::testing
