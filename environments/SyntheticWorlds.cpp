#include "environments/SyntheticWorlds.h"

#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace btit::environments {

World emptyWorld(int dimension) {
  if (dimension != 2 && dimension != 3) {
    throw std::invalid_argument("emptyWorld: dimension must be 2 or 3");
  }
  World world;
  world.name = "empty_" + std::to_string(dimension) + "d";
  world.dimension = dimension;
  world.robotRadius = 0.2;
  world.lower = Eigen::VectorXd::Zero(dimension);
  world.upper.resize(dimension);
  if (dimension == 2) {
    world.upper << 14.0, 8.0;
  } else {
    world.upper << 18.0, 10.0, 8.0;
  }
  return world;
}

World oneWallWorld(int dimension) {
  World world = emptyWorld(dimension);
  world.name = "one_wall_" + std::to_string(dimension) + "d";
  Box wall;
  const double midX = world.upper[0] / 2.0;
  const double midY = world.upper[1] / 2.0;
  if (dimension == 2) {
    wall.center = Eigen::Vector3d(midX, midY, 0.0);
    wall.size = Eigen::Vector3d(0.3, 0.6 * world.upper[1], kPlanarBoxHeight);
  } else {
    wall.center = Eigen::Vector3d(midX, midY, world.upper[2] / 2.0);
    wall.size = Eigen::Vector3d(0.3, 0.6 * world.upper[1], world.upper[2]);
  }
  world.boxes.push_back(wall);
  return world;
}

World clutteredWorld(int dimension, int boxCount, std::uint64_t seed) {
  World world = emptyWorld(dimension);
  world.name = "cluttered_" + std::to_string(dimension) + "d_" + std::to_string(boxCount);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> side(0.3, 2.0);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int b = 0; b < boxCount; ++b) {
    Box box;
    for (int i = 0; i < dimension; ++i) {
      box.center[i] = world.lower[i] + unit(random) * (world.upper[i] - world.lower[i]);
      box.size[i] = side(random);
    }
    if (dimension == 2) {
      box.size[2] = kPlanarBoxHeight;
    }
    if (b % 2 == 1) {
      // Drawn one per statement: argument evaluation order would make the world compiler-dependent.
      const double yaw = angle(random);
      if (dimension == 2) {
        box.rotation = rotationFromYaw(yaw);
      } else {
        const double pitch = angle(random);
        const double roll = angle(random);
        box.rotation = rotationFromRpy(roll, pitch, yaw);
      }
    }
    world.boxes.push_back(box);
  }
  return world;
}

}  // namespace btit::environments
