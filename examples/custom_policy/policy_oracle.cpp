// policy_oracle: the example policy against Dijkstra on random explicit graphs, the test btit's
// own policies get (tests/btitstar/OracleTest.cpp), written with the installed package alone:
// btit's search core runs on any btit::btitstar::SearchGraph, and btit::dijkstra
// (common/ShortestPaths.h) is btit's oracle. Checks, on every instance and initial incumbent
// C0: the returned path is valid and costs what the search says, it is never cheaper than the
// optimum and at most 1.05 times it (or nothing, when C0 is already that good), a path is found
// whenever C0 = inf and one exists, and the search expands no more vertices than meet-safe's.
// Exit status 0 when all hold, 1 otherwise.
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "WithinFactorTermination.h"
#include "common/ShortestPaths.h"

namespace {

using btit::btitstar::Arc;
using btit::btitstar::Direction;
using btit::btitstar::VertexId;

// Random points in the unit square, start 0 and goal 1 in opposite corners, an arc each way
// between points closer than the radius with its own cost (distance times 1 to 1.5, so the
// costs are asymmetric and the Euclidean heuristics consistent), 15% of the arcs invalid.
class RandomGraph : public btit::btitstar::SearchGraph {
 public:
  explicit RandomGraph(unsigned int seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::size_t n = 20 + random() % 60;
    points_ = {{0.05, 0.05}, {0.95, 0.95}};
    while (points_.size() < n) points_.push_back({unit(random), unit(random)});
    arcs_.resize(n);
    for (VertexId a = 0; a < n; ++a) {
      for (VertexId b = 0; b < n; ++b) {
        const double d = distance(a, b);
        if (a != b && d < 0.3)
          arcs_[a].push_back({b, d * (1.0 + 0.5 * unit(random)), unit(random) > 0.15});
      }
    }
  }

  VertexId root(Direction d) const override { return d == Direction::Forward ? 0 : 1; }
  std::size_t vertexCount() const override { return points_.size(); }
  double heuristic(Direction d, VertexId v) const override {
    return distance(v, d == Direction::Forward ? 1 : 0);
  }
  void neighbours(Direction d, VertexId v, std::vector<Arc>& out) override {
    out.clear();
    if (d == Direction::Forward) {
      for (const Edge& e : arcs_[v]) out.push_back({e.to, e.cost});
      return;
    }
    for (VertexId u = 0; u < arcs_.size(); ++u) {
      for (const Edge& e : arcs_[u]) {
        if (e.to == v) out.push_back({u, e.cost});
      }
    }
  }
  bool isValid(Direction d, VertexId v, VertexId y) override {
    return edge(d == Direction::Forward ? v : y, d == Direction::Forward ? y : v).valid;
  }

  /// The least cost from start to goal over the valid arcs (infinity when there is none).
  double optimum() const {
    const auto paths = btit::dijkstra(
        points_.size(), {0},
        [&](std::size_t v, auto&& visit) {
          for (const Edge& e : arcs_[v]) visit(e.to, e.cost);
        },
        [&](std::size_t v, std::size_t y) { return edge(v, y).valid; }, 1);
    return paths.distance[1];
  }

  /// The cost of path (start .. goal) over valid arcs, or -1 when it is not such a path.
  double costOf(const std::vector<VertexId>& path) const {
    if (path.empty() || path.front() != 0 || path.back() != 1) return -1.0;
    double cost = 0.0;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const Edge& e = edge(path[k], path[k + 1]);
      if (e.to != path[k + 1] || !e.valid) return -1.0;
      cost += e.cost;
    }
    return cost;
  }

 private:
  struct Edge {
    VertexId to = btit::kNoVertex;
    double cost = 0.0;
    bool valid = false;
  };
  double distance(VertexId a, VertexId b) const {
    return std::hypot(points_[a][0] - points_[b][0], points_[a][1] - points_[b][1]);
  }
  const Edge& edge(VertexId from, VertexId to) const {
    static const Edge none;
    for (const Edge& e : arcs_[from]) {
      if (e.to == to) return e;
    }
    return none;
  }
  std::vector<std::array<double, 2>> points_;
  std::vector<std::vector<Edge>> arcs_;
};

btit::btitstar::SearchResult search(RandomGraph& graph, const std::string& policy, double c0) {
  btit::btitstar::SearchOptions options;
  options.termination = policy;
  options.initialIncumbent = c0;
  return btit::btitstar::BidirectionalSearch(graph, options).run();
}

}  // namespace

int main() {
  example::registerWithinFactorTermination();
  const std::string policy = "meet-safe-within-5pct";
  const double w = example::WithinFactorTermination::kFactor;
  int failures = 0, solvable = 0, above = 0;
  std::size_t expansions = 0, meetSafeExpansions = 0;
  const auto fail = [&](unsigned int seed, double c0, const std::string& what) {
    if (++failures <= 10) std::printf("instance %u, C0 %g: %s\n", seed, c0, what.c_str());
  };
  for (unsigned int seed = 1; seed <= 1000; ++seed) {
    RandomGraph graph(seed);
    const double optimum = graph.optimum();
    if (!std::isfinite(optimum)) continue;
    ++solvable;
    for (const double c0 : {btit::kInfinity, 1.25 * optimum, 1.02 * optimum}) {
      const auto result = search(graph, policy, c0);
      const auto reference = search(graph, "meet-safe", c0);
      expansions += result.totalExpansions();
      meetSafeExpansions += reference.totalExpansions();
      if (result.totalExpansions() > reference.totalExpansions()) {
        fail(seed, c0, "more expansions than meet-safe");
      }
      if (!std::isfinite(result.cost)) {
        // Nothing cheaper than C0 was found: allowed only when C0 is within w of the optimum.
        if (c0 > w * optimum * (1 + 1e-12)) fail(seed, c0, "no path although C0 > w C*");
        continue;
      }
      const double cost = graph.costOf(result.path);
      if (cost < 0.0 || std::abs(cost - result.cost) > 1e-9 * cost) {
        fail(seed, c0, "the returned path is not a valid path of the returned cost");
      } else if (cost < optimum * (1 - 1e-12) || cost > w * optimum * (1 + 1e-12)) {
        fail(seed, c0,
             "cost " + std::to_string(cost) +
                 " outside [C*, w C*], C* = " + std::to_string(optimum));
      }
      above += cost > optimum * (1 + 1e-9) ? 1 : 0;
    }
  }
  std::printf(
      "%s: %d solvable instances x 3 initial incumbents; %d results above the optimum (all "
      "within %.2f of it); %zu expansions against meet-safe's %zu; %d failures\n",
      policy.c_str(), solvable, above, w, expansions, meetSafeExpansions, failures);
  // Vacuity guards: enough instances, and the relaxation made a difference somewhere.
  if (solvable < 300) std::printf("too few solvable instances\n");
  if (expansions >= meetSafeExpansions) std::printf("never stopped earlier than meet-safe\n");
  return failures == 0 && solvable >= 300 && expansions < meetSafeExpansions ? 0 : 1;
}
