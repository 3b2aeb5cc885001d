#include "tests/planners/PlannerTestSupport.h"

#include <algorithm>

#include "common/Error.h"
#include "common/ShortestPaths.h"
#include "tests/algorithms/TestSupport.h"

namespace btit::planners::testing {

algorithms::Problem freeSpaceDi() {
  Eigen::VectorXd start(4), goal(4);
  start << 1.0, 4.0, 0.0, 0.0;
  goal << 13.0, 4.0, 0.0, 0.0;
  return algorithms::testing::makeProblem(
      "double_integrator_2d", algorithms::testing::emptyWorld2d(14.0, 8.0), start, goal);
}

ShortestPath rggDijkstra(std::size_t n,
                         const std::function<const ompl::base::State*(std::size_t)>& state,
                         const std::function<bool(std::size_t)>& root, double radius,
                         const ompl::base::SpaceInformationPtr& si, std::size_t source,
                         std::size_t target,
                         const std::function<double(std::size_t, std::size_t)>& price,
                         const std::function<bool(std::size_t, std::size_t)>& valid) {
  const auto adjacent = [&](std::size_t v, std::size_t y) {
    return (root(v) && root(y)) || si->distance(state(v), state(y)) <= radius;
  };
  return graphDijkstra(n, state, adjacent, source, target, price, valid);
}

ShortestPath graphDijkstra(std::size_t n,
                           const std::function<const ompl::base::State*(std::size_t)>& state,
                           const std::function<bool(std::size_t, std::size_t)>& adjacent,
                           std::size_t source, std::size_t target,
                           const std::function<double(std::size_t, std::size_t)>& price,
                           const std::function<bool(std::size_t, std::size_t)>& valid) {
  const ShortestPaths paths = dijkstra(
      n, {source},
      [&](std::size_t v, const auto& visit) {
        for (std::size_t y = 0; y < n; ++y) {
          if (y != v && state(y) != nullptr && adjacent(v, y)) visit(y, price(v, y));
        }
      },
      valid, target);
  ShortestPath result;
  result.cost = paths.distance[target];
  result.parent.assign(n, n);
  for (std::size_t v = 0; v < n; ++v) {
    if (paths.parent[v] != ShortestPaths::kNone) result.parent[v] = paths.parent[v];
  }
  return result;
}

std::vector<std::vector<bool>> symmetricKNearest(
    std::size_t n, const std::function<const ompl::base::State*(std::size_t)>& state,
    unsigned int k, const ompl::base::SpaceInformationPtr& si) {
  std::vector<std::vector<bool>> near(n, std::vector<bool>(n, false));
  for (std::size_t x = 0; x < n; ++x) {
    if (state(x) == nullptr) continue;
    std::vector<std::pair<double, std::size_t>> byDistance;
    for (std::size_t y = 0; y < n; ++y) {
      if (y != x && state(y) != nullptr)
        byDistance.push_back({si->distance(state(x), state(y)), y});
    }
    std::sort(byDistance.begin(), byDistance.end());
    for (std::size_t i = 0; i < k && i < byDistance.size(); ++i) {
      near[x][byDistance[i].second] = true;
      near[byDistance[i].second][x] = true;
    }
  }
  return near;
}

void expectRefused(ompl::base::Planner& planner, const std::string& name, const std::string& value,
                   const std::string& fragment) {
  try {
    planner.params().setParam(name, value);
    ADD_FAILURE() << name << "=" << value << " was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

}  // namespace btit::planners::testing
