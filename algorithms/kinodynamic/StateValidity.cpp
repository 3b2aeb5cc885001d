#include "algorithms/kinodynamic/StateValidity.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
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

int KinodynamicValidityChecker::rowsFor(const dynamics::Trajectory* trajectory, int* coordinates,
                                        std::uint8_t* testBounds) const {
  const auto& system = model_->problem().system;
  // The collision checker reads the first dimension() coordinates: the position.
  const int positions = collision_->dimension();
  int rows = 0;
  for (int i = 0; i < system.stateDimension(); ++i) {
    const bool tested =
        checkStateBounds_ &&
        (trajectory == nullptr || !trajectory->staysWithin(i, system.lower(i), system.upper(i)));
    if (i < positions || tested) {
      coordinates[rows] = i;
      testBounds[rows] = tested;
      ++rows;
    }
  }
  return rows;
}

void KinodynamicValidityChecker::inStateBounds(const StateRows& states, int count,
                                               std::uint8_t* inside) const {
  const auto& system = model_->problem().system;
  // 64-bit flags, as wide as the values: the loops vectorise (NaN fails both tests).
  constexpr int kChunk = 64;
  std::int64_t flags[kChunk];
  for (int start = 0; start < count; start += kChunk) {
    const int chunk = std::min(kChunk, count - start);
    for (int k = 0; k < chunk; ++k) {
      flags[k] = 1;
    }
    for (int r = 0; r < states.rows; ++r) {
      if (!states.testBounds[r]) {
        continue;
      }
      const double lower = system.lower(states.coordinates[r]);
      const double upper = system.upper(states.coordinates[r]);
      const double* row = states.values + static_cast<std::size_t>(r) * states.stride + start;
      for (int k = 0; k < chunk; ++k) {
        flags[k] &= static_cast<std::int64_t>((row[k] >= lower) & (row[k] <= upper));
      }
    }
    for (int k = 0; k < chunk; ++k) {
      inside[start + k] = static_cast<std::uint8_t>(flags[k]);
    }
  }
}

void KinodynamicValidityChecker::isValid(const StateRows& states, int count, std::uint8_t* valid,
                                         std::uint8_t* reachedCollision) const {
  inStateBounds(states, count, reachedCollision);
  collision_->validity(states.values, states.stride, count, reachedCollision, valid);
}

bool KinodynamicValidityChecker::coordinateWithin(int i, double lower, double upper) const {
  const auto& system = model_->problem().system;
  return !checkStateBounds_ || (lower >= system.lower(i) && upper <= system.upper(i));
}

bool KinodynamicValidityChecker::boxValid(const int* coordinates, const double* lower,
                                          const double* upper, int rows) const {
  for (int r = 0; r < rows; ++r) {
    if (!coordinateWithin(coordinates[r], lower[r], upper[r])) {
      return false;
    }
  }
  return collision_->boxIsFree(lower, upper);
}

bool KinodynamicValidityChecker::isValidUncounted(const double* x, bool& reachedCollision) const {
  reachedCollision = !checkStateBounds_ || inStateBounds(x);
  return reachedCollision && collision_->inBounds(x) && !collision_->touchesObstacle(x);
}

bool KinodynamicValidityChecker::isValid(const double* x) const {
  if (checkStateBounds_ && !inStateBounds(x)) {
    return false;
  }
  return collision_->isValid(x);
}

}  // namespace btit::algorithms::kinodynamic
