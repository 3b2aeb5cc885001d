#include "tests/algorithms/TestSupport.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <sstream>

namespace btit::algorithms::testing {

namespace {

// Every test process (CTest runs each test case in its own) gets the same seed before any
// OMPL random generator exists, so sampled results are reproducible.
const bool kSeeded = [] {
  ompl::RNG::setSeed(20240611);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return true;
}();

}  // namespace

std::string sourcePath(const std::string& relative) {
  (void)kSeeded;
  return std::string(BTIT_SOURCE_DIR) + "/" + relative;
}

std::string dataPath(const std::string& name) {
  return sourcePath("tests/algorithms/data/" + name);
}

environments::World emptyWorld2d(double width, double height, double radius) {
  environments::World world;
  world.name = "test_empty";
  world.dimension = 2;
  world.lower = Eigen::Vector2d(0.0, 0.0);
  world.upper = Eigen::Vector2d(width, height);
  world.robotRadius = radius;
  return world;
}

Problem makeProblem(const std::string& system, const environments::World& world,
                    const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
  Problem problem;
  problem.source = "test";
  problem.system = dynamics::makeSystem(system);
  for (int i = 0; i < world.dimension; ++i) {
    problem.system.lower(i) = world.lower(i);
    problem.system.upper(i) = world.upper(i);
  }
  problem.world = world;
  problem.start = start;
  problem.goal = goal;
  return problem;
}

double distanceToBox(const Eigen::Vector3d& p, const environments::Box& b) {
  const Eigen::Vector3d local = b.rotation.transpose() * (p - b.center);
  const Eigen::Vector3d half = 0.5 * b.size;
  const Eigen::Vector3d outside = (local.cwiseAbs() - half).cwiseMax(0.0);
  return outside.norm();
}

Recheck recheckSolution(const Problem& problem, const std::vector<Eigen::VectorXd>& waypoints,
                        int statesPerSegment) {
  Recheck check;
  const auto fail = [&check](const std::string& why) {
    if (check.ok) {
      check.failure = why;
    }
    check.ok = false;
  };
  if (waypoints.size() < 2) {
    fail("fewer than two waypoints");
    return check;
  }
  if (waypoints.front() != problem.start) {
    fail("first waypoint is not the start");
  }
  if (waypoints.back() != problem.goal) {
    fail("last waypoint is not the goal");
  }
  const dynamics::Steering steering(problem.system);
  const auto& world = problem.world;
  const int k = world.dimension;
  const double r = world.robotRadius;
  for (std::size_t s = 0; s + 1 < waypoints.size(); ++s) {
    const auto result = steering.solve(waypoints[s], waypoints[s + 1]);
    check.cost += result.cost;
    const auto trajectory = steering.trajectory(waypoints[s], waypoints[s + 1]);
    for (int i = 0; i <= statesPerSegment; ++i) {
      const double t = result.tau * i / statesPerSegment;
      const Eigen::VectorXd x = trajectory.state(t);
      std::ostringstream where;
      where << "segment " << s << " at t = " << t << ": ";
      for (int j = 0; j < x.size(); ++j) {
        if (x(j) < problem.system.lower(j) - 1e-9 || x(j) > problem.system.upper(j) + 1e-9) {
          fail(where.str() + problem.system.stateNames[static_cast<std::size_t>(j)] + " = " +
               std::to_string(x(j)) + " out of bounds");
        }
      }
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int j = 0; j < k; ++j) {
        p(j) = x(j);
        if (p(j) < world.lower(j) + r || p(j) > world.upper(j) - r) {
          fail(where.str() + "robot leaves the world");
        }
      }
      for (std::size_t b = 0; b < world.boxes.size(); ++b) {
        if (distanceToBox(p, world.boxes[b]) <= r) {
          fail(where.str() + "collides with box " + std::to_string(b));
        }
      }
    }
  }
  return check;
}

}  // namespace btit::algorithms::testing
