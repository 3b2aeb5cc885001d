// Helpers of the planner tests: Dijkstra on a planner's random geometric graph (rebuilt from the
// planner's states and radius, independently of the planner's own neighbours), building a set-up
// planner, and checking that a parameter value is refused with a message.
#pragma once

#include <gtest/gtest.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"

namespace btit::planners::testing {

/// Problems the planner tests share (repository-relative paths).
inline constexpr const char* kWallGapDi = "environments/worlds/wall_gap_di.problem.json";
/// Start and goal on the same side of the wall, the direct edge blocked: needs a real search.
inline constexpr const char* kDetourDi = "tests/algorithms/data/wall_gap_di_detour.problem.json";
inline constexpr const char* kLabDir = "environments/worlds/lab_dir.problem.json";
inline constexpr const char* kWallGapLq = "environments/worlds/wall_gap_lq.problem.json";
/// The goal inside a closed room: no path exists on any graph.
inline constexpr const char* kWalledGoal = "tests/planners/data/walled_goal.problem.json";

/// Free 14 x 8 m DI space, start (1, 4) and goal (13, 4) at rest: the direct 12 m rest-to-rest
/// edge peaks at 2.12 m/s > 2, invalid by the state bounds, so even free space needs a search.
algorithms::Problem freeSpaceDi();

/// A shortest path found by rggDijkstra.
struct ShortestPath {
  double cost = std::numeric_limits<double>::infinity();  ///< infinity: target unreachable
  std::vector<std::size_t> parent;                        ///< towards the source (n: none)
};

/// Dijkstra from source to target over the vertices 0..n-1 whose state is not null, along the
/// pairs adjacent(v, y) accepts; an arc v -> y costs price(v, y) and exists when valid(v, y).
ShortestPath graphDijkstra(std::size_t n,
                           const std::function<const ompl::base::State*(std::size_t)>& state,
                           const std::function<bool(std::size_t, std::size_t)>& adjacent,
                           std::size_t source, std::size_t target,
                           const std::function<double(std::size_t, std::size_t)>& price,
                           const std::function<bool(std::size_t, std::size_t)>& valid);

/// Dijkstra from source to target over the vertices 0..n-1 whose state is not null: y is a
/// neighbour of v when si->distance(v, y) <= radius, or when both are roots (start or goal:
/// the planners search the direct root edge before any batch). An arc v -> y costs price(v, y)
/// and exists when valid(v, y).
ShortestPath rggDijkstra(std::size_t n,
                         const std::function<const ompl::base::State*(std::size_t)>& state,
                         const std::function<bool(std::size_t)>& root, double radius,
                         const ompl::base::SpaceInformationPtr& si, std::size_t source,
                         std::size_t target,
                         const std::function<double(std::size_t, std::size_t)>& price,
                         const std::function<bool(std::size_t, std::size_t)>& valid);

/// The symmetrised k-nearest graph over the vertices 0..n-1 whose state is not null, by a linear
/// scan of si->distance (independent of any planner's nearest-neighbour structure): y is a
/// neighbour of x when either is among the other's k nearest. Entry x holds x's neighbours.
std::vector<std::vector<bool>> symmetricKNearest(
    std::size_t n, const std::function<const ompl::base::State*(std::size_t)>& state,
    unsigned int k, const ompl::base::SpaceInformationPtr& si);

/// rggDijkstra on a planner's graph (vertexCount(), vertexState(i), lastRadius()); root(i) says
/// which vertices are starts and goals.
template <typename Planner>
ShortestPath plannerDijkstra(const Planner& planner, const std::function<bool(std::size_t)>& root,
                             const ompl::base::SpaceInformationPtr& si, std::size_t source,
                             std::size_t target,
                             const std::function<double(std::size_t, std::size_t)>& price,
                             const std::function<bool(std::size_t, std::size_t)>& valid) {
  return rggDijkstra(
      planner.vertexCount(), [&](std::size_t i) { return planner.vertexState(i); }, root,
      planner.lastRadius(), si, source, target, price, valid);
}

/// The directed optimum from vertex 0 (start) to vertex 1 (goal) on a planner's graph: arcs
/// priced by the objective's motionCost and checked by si->checkMotion.
template <typename Planner>
double directedOptimum(const Planner& planner, const std::function<bool(std::size_t)>& root,
                       const ompl::base::SpaceInformationPtr& si,
                       const ompl::base::OptimizationObjectivePtr& objective) {
  const auto state = [&](std::size_t i) { return planner.vertexState(i); };
  return plannerDijkstra(
             planner, root, si, 0, 1,
             [&](std::size_t v, std::size_t y) {
               return objective->motionCost(state(v), state(y)).value();
             },
             [&](std::size_t v, std::size_t y) { return si->checkMotion(state(v), state(y)); })
      .cost;
}

/// What a search that treats edges as symmetric makes of a planner's graph: Dijkstra from the
/// goal (1) to the start (0) in which the reversed arc v -> y (the motion y -> v) is priced
/// c*(v, y) and checked as the motion v -> y, and the true cost and validity of the path it
/// returns, re-evaluated in the direction of travel.
struct SymmetricMistake {
  double claimed = std::numeric_limits<double>::infinity();  ///< the search's cost
  double trueCost = 0.0;                                     ///< sum of c* along the path
  bool valid = true;                                         ///< every motion passes checkMotion
};

template <typename Planner>
SymmetricMistake symmetricMistake(const Planner& planner,
                                  const std::function<bool(std::size_t)>& root,
                                  const ompl::base::SpaceInformationPtr& si,
                                  const ompl::base::OptimizationObjectivePtr& objective) {
  const auto state = [&](std::size_t i) { return planner.vertexState(i); };
  const ShortestPath path = plannerDijkstra(
      planner, root, si, 1, 0,
      [&](std::size_t v, std::size_t y) {
        return objective->motionCost(state(v), state(y)).value();
      },
      [&](std::size_t v, std::size_t y) { return si->checkMotion(state(v), state(y)); });
  SymmetricMistake result;
  result.claimed = path.cost;
  if (!std::isfinite(path.cost)) return result;
  for (std::size_t v = 0; v != 1; v = path.parent[v]) {
    result.trueCost += objective->motionCost(state(v), state(path.parent[v])).value();
    result.valid = result.valid && si->checkMotion(state(v), state(path.parent[v]));
  }
  return result;
}

/// A planner of type Planner for setup with params (each must be accepted), set up.
template <typename Planner>
std::shared_ptr<Planner> makeSetUp(const algorithms::kinodynamic::KinodynamicSetup& setup,
                                   const std::map<std::string, std::string>& params) {
  auto planner = std::make_shared<Planner>(setup.spaceInformation());
  for (const auto& [name, value] : params) {
    EXPECT_TRUE(planner->params().setParam(name, value)) << name << "=" << value;
  }
  planner->setProblemDefinition(setup.problemDefinition());
  planner->setup();
  return planner;
}

/// Expects planner.params().setParam(name, value) to throw an InputError whose message contains
/// fragment.
void expectRefused(ompl::base::Planner& planner, const std::string& name, const std::string& value,
                   const std::string& fragment);

}  // namespace btit::planners::testing
