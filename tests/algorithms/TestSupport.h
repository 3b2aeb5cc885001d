// Helpers shared by the algorithms tests: small problems built in code, and an independent
// re-check of a solution that uses neither the adapter nor the collision checker under test.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "algorithms/Problem.h"
#include "dynamics/Steering.h"
#include "environments/World.h"

namespace btit::algorithms::testing {

/// Path of a file in the repository (BTIT_SOURCE_DIR).
std::string sourcePath(const std::string& relative);
/// Path of a file in tests/algorithms/data.
std::string dataPath(const std::string& name);

/// An empty axis-aligned 2D world [0, width] x [0, height] with a point robot.
environments::World emptyWorld2d(double width, double height, double radius = 0.0);

/// A problem for system in world from start to goal, with position bounds from the world and
/// the system's own bounds elsewhere (as loadProblem resolves them).
Problem makeProblem(const std::string& system, const environments::World& world,
                    const Eigen::VectorXd& start, const Eigen::VectorXd& goal);

/// Distance from point p (3 values) to box b (0 inside or on it), computed in the box frame.
double distanceToBox(const Eigen::Vector3d& p, const environments::Box& b);

/// The result of an independent re-check of a solution.
struct Recheck {
  bool ok = true;       ///< True when every check passed.
  std::string failure;  ///< What failed first.
  double cost = 0.0;    ///< Sum of re-steered segment costs.
};

/// Re-steers every segment with a fresh Steering, checks >= statesPerSegment states per segment
/// against the state bounds (tolerance 1e-9) and, with distanceToBox, against every obstacle
/// and the world bounds; checks that the endpoints are the start and the goal exactly.
Recheck recheckSolution(const Problem& problem, const std::vector<Eigen::VectorXd>& waypoints,
                        int statesPerSegment);

}  // namespace btit::algorithms::testing
