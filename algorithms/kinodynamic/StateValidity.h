// Validity of a single kinodynamic state: the robot's position is free and the state is inside
// the problem's full state bounds.
#pragma once

#include <ompl/base/StateValidityChecker.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "algorithms/kinodynamic/SteeringModel.h"
#include "environments/CollisionChecker.h"

namespace btit::algorithms::kinodynamic {

/// A block of states as a structure of arrays, for KinodynamicValidityChecker's block test:
/// row r (values + r * stride, one entry per state) holds coordinate coordinates[r]. The first
/// rows are the positions (the collision checker's dimension() coordinates), in order. Only rows
/// with testBounds[r] set have their state bounds tested; a coordinate without a row, or whose row
/// is not tested, is one the caller knows to be inside its bounds (Trajectory::staysWithin).
struct StateRows {
  const double* values = nullptr;
  std::size_t stride = 0;
  const int* coordinates = nullptr;
  const std::uint8_t* testBounds = nullptr;
  int rows = 0;
};

/// Valid = the sphere robot at the state's position is inside the world and collision-free,
/// and (when checkStateBounds) every coordinate is inside the resolved state bounds.
class KinodynamicValidityChecker : public ompl::base::StateValidityChecker {
 public:
  /// A checker for model's problem using collision (shared with the motion validator).
  KinodynamicValidityChecker(const ompl::base::SpaceInformationPtr& si,
                             std::shared_ptr<const SteeringModel> model,
                             std::shared_ptr<const environments::CollisionChecker> collision,
                             bool checkStateBounds);

  // OMPL's overloads with a clearance output stay visible (they call the one below).
  using ompl::base::StateValidityChecker::isValid;
  /// See the class comment.
  bool isValid(const ompl::base::State* state) const override;
  /// The same test on raw coordinates (stateDimension values).
  bool isValid(const double* x) const;
  /// isValid(x) without counting: reachedCollision says whether x passed the state bounds, so
  /// that isValid would have asked the collision checker (countCollisionChecks adds those).
  bool isValidUncounted(const double* x, bool& reachedCollision) const;
  /// True when every coordinate lies inside the state bounds.
  bool inStateBounds(const double* x) const;
  /// Whether isValid tests the state bounds (else only the collision checker's answer counts).
  bool checksStateBounds() const { return checkStateBounds_; }

  /// The rows a block test of trajectory's states needs (written to coordinates and
  /// testBounds, at most stateDimension; returns how many): the positions, then each other
  /// coordinate whose bounds are checked and that trajectory does not provably keep inside
  /// them. A position row's bounds are tested on the same condition. With a null trajectory
  /// nothing is proven: every coordinate whose bounds are checked has a tested row.
  int rowsFor(const dynamics::Trajectory* trajectory, int* coordinates,
              std::uint8_t* testBounds) const;
  /// isValid(x) for count states at once (StateRows): valid[k] is its answer for state k, and
  /// reachedCollision[k] whether state k passed the state bounds, so that isValid would have
  /// asked the collision checker, which counts its calls. Nothing is counted here: the caller
  /// adds the collision checks of the states it stands for (countCollisionChecks).
  void isValid(const StateRows& states, int count, std::uint8_t* valid,
               std::uint8_t* reachedCollision) const;
  /// Number of position coordinates (the collision checker's dimension()): the first ones.
  int positionDimension() const { return collision_->dimension(); }
  /// True when isValid is true for every state whose coordinates coordinates[r] lie in
  /// [lower[r], upper[r]] (r < rows; the positions first) and whose other coordinates lie
  /// inside their bounds: the box is inside the state bounds (when checked) and its positions
  /// are all valid (CollisionChecker::boxIsFree). False when that is not so or not known.
  bool boxValid(const int* coordinates, const double* lower, const double* upper, int rows) const;
  /// True when coordinate i is inside its bounds wherever it lies in [lower, upper] (or the
  /// bounds are not checked).
  bool coordinateWithin(int i, double lower, double upper) const;
  /// The state bounds part of isValid(StateRows): inside[k] = 1 when every tested row of state
  /// k is inside its bounds (no collision test).
  void inStateBounds(const StateRows& states, int count, std::uint8_t* inside) const;
  /// Adds count to the collision checker's counter: the checks of states answered by the block
  /// test that isValid(x) would have made.
  void countCollisionChecks(std::uint64_t count) const { collision_->addChecks(count); }

 private:
  std::shared_ptr<const SteeringModel> model_;
  std::shared_ptr<const environments::CollisionChecker> collision_;
  bool checkStateBounds_;
};

}  // namespace btit::algorithms::kinodynamic
