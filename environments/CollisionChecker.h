// Collision checking of a sphere robot's position against a World's bounds and boxes.
#pragma once

#include <cstddef>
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
  /// isValid for count positions at once, given as a structure of arrays (coordinate i of
  /// position k at positions[i * stride + k]): valid[k] = 1 when position k is valid, else 0.
  /// Only positions with consider[k] != 0 are tested (the others get 0). The same answers as
  /// isValid, not counted: a caller adds what its own loop would have counted (addChecks).
  void validity(const double* positions, std::size_t stride, int count,
                const std::uint8_t* consider, std::uint8_t* valid) const;
  /// True when isValid is true for every position p with lower <= p <= upper (dimension()
  /// values each; the box's corners included): the box lies inside the bounds and no
  /// obstacle's reach meets it. False when that is not so or is not known (the answer of a
  /// broad phase: FCL's backend, and boxes spanning many grid cells, always give false).
  bool boxIsFree(const double* lower, const double* upper) const;
  /// Adds count to checks(), for queries answered by validity().
  void addChecks(std::uint64_t count) const;
  /// Number of isValid calls so far (a progress counter, exact under concurrent calls), and
  /// the checks added by addChecks.
  std::uint64_t checks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace btit::environments
