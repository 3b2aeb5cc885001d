// Collision checking of a sphere robot's position against a World's bounds and boxes.
#pragma once

#include <cstdint>
#include <memory>

#include "environments/World.h"

namespace btit::environments {

/// How obstacle contact is decided. Both give the same answers (tests cross-check them on
/// random states); Fast is the default because it measured far faster (environments/README.md).
enum class CollisionBackend {
  /// Dependency-free sphere-versus-oriented-box test with a uniform grid as broad phase.
  Fast,
  /// FCL: fcl::Sphere against fcl::Box objects in a DynamicAABBTreeCollisionManager.
  Fcl,
};

/// Decides whether the robot sphere at a position is valid: fully inside the bounds and not
/// touching any box. Touching counts as collision: a sphere whose distance to a box is <= 0
/// (centre-to-box distance <= radius) collides. Radius 0 is a point robot; a point on a box's
/// surface collides. All queries are const and safe to call from several threads at once.
class CollisionChecker {
 public:
  /// Builds the default (Fast) checker for world.
  explicit CollisionChecker(World world);
  /// Builds a checker for world with the chosen backend.
  CollisionChecker(World world, CollisionBackend backend);
  /// Releases the backend's structures.
  ~CollisionChecker();
  /// Moves the checker; the moved-from object must not be queried.
  CollisionChecker(CollisionChecker&& other) noexcept;
  /// Moves the checker; the moved-from object must not be queried.
  CollisionChecker& operator=(CollisionChecker&& other) noexcept;
  /// Not copyable: share one checker (it is thread-safe) through a pointer instead.
  CollisionChecker(const CollisionChecker&) = delete;
  /// Not copyable, as above.
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// The world being checked.
  const World& world() const;
  /// Number of position coordinates a query reads (the world's dimension).
  int dimension() const;
  /// The backend deciding obstacle contact.
  CollisionBackend backend() const;

  /// True when the robot sphere centred at position (dimension() values) is inside the bounds
  /// (sphere fully inside: lower+r <= p <= upper-r) and touches no obstacle.
  bool isValid(const double* position) const;
  /// True when the sphere at position is fully inside the bounds (NaN coordinates are not).
  bool inBounds(const double* position) const;
  /// True when the sphere at position touches or overlaps a box (bounds ignored, not counted).
  bool touchesObstacle(const double* position) const;
  /// Number of isValid calls so far (a progress counter, exact under concurrent calls).
  std::uint64_t checks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace btit::environments
