// A planning world: workspace bounds, a sphere robot and box obstacles, read from the World
// JSON contract of docs/ARCHITECTURE.md.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace btit::environments {

/// Side length along z given to every box of a 2D world. Any positive value makes the sphere at
/// z = 0 behave exactly like a disc against a rectangle. It is kept small on purpose: with a
/// huge z side FCL's AABB tree splits along z and a 40-box world checks 5x slower.
inline constexpr double kPlanarBoxHeight = 1.0;

/// The most obstacles a world may hold. The collision checker's memory is proportional to the
/// obstacles (environments/README.md gives the measured bound), and a world file of this many
/// boxes is about 80 MB of JSON, below the 256 MiB btit reads (common/Files.h).
inline constexpr std::size_t kMaxObstacles = 1000000;

/// A box obstacle: centre, full side lengths, rotation (identity when axis-aligned).
struct Box {
  /// Centre in world coordinates (z = 0 in 2D worlds).
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /// Full side lengths along the box's own axes (z = kPlanarBoxHeight in 2D worlds).
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  /// Box frame to world frame: Rz(yaw) in 2D, Rz(yaw) Ry(pitch) Rx(roll) in 3D.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// A world: bounds, sphere robot radius, box obstacles. 2D worlds keep z = 0 in centres and use
/// z size kPlanarBoxHeight internally.
struct World {
  /// Name from the file, used in reports.
  std::string name;
  /// Workspace dimension, 2 or 3.
  int dimension = 2;
  /// Lower workspace corner (dimension entries).
  Eigen::VectorXd lower;
  /// Upper workspace corner (dimension entries).
  Eigen::VectorXd upper;
  /// Radius of the sphere (disc in 2D) robot; 0 is a point robot.
  double robotRadius = 0.0;
  /// Box obstacles.
  std::vector<Box> boxes;
};

/// Reads and parses a world file; every error (missing file, bad JSON, bad field) is an
/// InputError that names the file.
World loadWorld(const std::string& path);

/// Parses a world from JSON; source (a file name) prefixes every error message.
World parseWorld(const nlohmann::json& j, const std::string& source);

/// Writes a world in the World JSON format; round-trips through parseWorld.
nlohmann::json worldToJson(const World& w);

/// Rotation about z by yaw radians.
Eigen::Matrix3d rotationFromYaw(double yaw);

/// R = Rz(yaw) Ry(pitch) Rx(roll), the convention of the "rpy" field.
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);

}  // namespace btit::environments
