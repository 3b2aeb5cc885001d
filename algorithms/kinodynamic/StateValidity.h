// Validity of a single kinodynamic state: the robot's position is free and the state is inside
// the problem's full state bounds.
#pragma once

#include <ompl/base/StateValidityChecker.h>

#include <memory>

#include "algorithms/kinodynamic/SteeringModel.h"
#include "environments/CollisionChecker.h"

namespace btit::algorithms::kinodynamic {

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
  /// True when every coordinate lies inside the state bounds.
  bool inStateBounds(const double* x) const;

 private:
  std::shared_ptr<const SteeringModel> model_;
  std::shared_ptr<const environments::CollisionChecker> collision_;
  bool checkStateBounds_;
};

}  // namespace btit::algorithms::kinodynamic
