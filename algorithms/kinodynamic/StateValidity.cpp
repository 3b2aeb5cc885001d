#include "algorithms/kinodynamic/StateValidity.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <utility>

namespace btit::algorithms::kinodynamic {

KinodynamicValidityChecker::KinodynamicValidityChecker(
    const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const SteeringModel> model,
    std::shared_ptr<const environments::CollisionChecker> collision, bool checkStateBounds)
    : ompl::base::StateValidityChecker(si),
      model_(std::move(model)),
      collision_(std::move(collision)),
      checkStateBounds_(checkStateBounds) {}

bool KinodynamicValidityChecker::isValid(const ompl::base::State* state) const {
  return isValid(state->as<ompl::base::RealVectorStateSpace::StateType>()->values);
}

bool KinodynamicValidityChecker::inStateBounds(const double* x) const {
  const auto& system = model_->problem().system;
  for (int i = 0; i < system.stateDimension(); ++i) {
    if (!(x[i] >= system.lower(i) && x[i] <= system.upper(i))) {
      return false;
    }
  }
  return true;
}

bool KinodynamicValidityChecker::isValid(const double* x) const {
  if (checkStateBounds_ && !inStateBounds(x)) {
    return false;
  }
  return collision_->isValid(x);
}

}  // namespace btit::algorithms::kinodynamic
