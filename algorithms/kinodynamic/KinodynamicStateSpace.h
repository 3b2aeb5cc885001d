// The state space of a kinodynamic problem: the box of resolved state bounds, with
// interpolation along the optimal steering trajectory.
#pragma once

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <memory>

#include "algorithms/kinodynamic/SteeringModel.h"

namespace btit::algorithms::kinodynamic {

/// R^n with the problem's state bounds. interpolate(from, to, t) is the state of the optimal
/// steering trajectory from `from` to `to` at time t * tau*, so anything OMPL builds by
/// interpolation follows the dynamics.
///
/// distance() stays RealVectorStateSpace's Euclidean distance over the full state on purpose:
/// planners use it only to find neighbours, GNAT (hard-coded in AIT*) needs a true metric, and
/// BIT*'s r-disc radius is computed from the space measure in the same units. The steering
/// cost is neither symmetric nor a metric, so it cannot serve; costs come from the objective.
class KinodynamicStateSpace : public ompl::base::RealVectorStateSpace {
 public:
  /// Builds the space from the model's resolved bounds and names its dimensions.
  explicit KinodynamicStateSpace(std::shared_ptr<const SteeringModel> model);

  /// State at time t * tau* of the optimal trajectory from `from` to `to` (t in [0, 1]).
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  /// Steering trajectories are directed: interpolate(a, b, t) != interpolate(b, a, 1 - t).
  bool hasSymmetricInterpolate() const override { return false; }

 private:
  std::shared_ptr<const SteeringModel> model_;
};

}  // namespace btit::algorithms::kinodynamic
