#include "algorithms/kinodynamic/KinodynamicStateSpace.h"

#include <algorithm>
#include <utility>

namespace btit::algorithms::kinodynamic {

KinodynamicStateSpace::KinodynamicStateSpace(std::shared_ptr<const SteeringModel> model)
    : ompl::base::RealVectorStateSpace(static_cast<unsigned int>(model->stateDimension())),
      model_(std::move(model)) {
  const auto& system = model_->problem().system;
  ompl::base::RealVectorBounds bounds(static_cast<unsigned int>(system.stateDimension()));
  for (int i = 0; i < system.stateDimension(); ++i) {
    bounds.setLow(static_cast<unsigned int>(i), system.lower(i));
    bounds.setHigh(static_cast<unsigned int>(i), system.upper(i));
    setDimensionName(static_cast<unsigned int>(i), system.stateNames[static_cast<std::size_t>(i)]);
  }
  setBounds(bounds);
  setName("Kinodynamic" + system.name);
}

void KinodynamicStateSpace::interpolate(const ompl::base::State* from, const ompl::base::State* to,
                                        double t, ompl::base::State* state) const {
  const double* x0 = from->as<StateType>()->values;
  const double* x1 = to->as<StateType>()->values;
  double* out = state->as<StateType>()->values;
  const auto result = model_->solve(x0, x1);
  if (result.tau <= 0.0) {
    std::copy(x1, x1 + dimension_, out);
    return;
  }
  // Endpoints are copied exactly so that interpolate(a, b, 0) == a and (a, b, 1) == b bit for
  // bit, which OMPL's path code assumes.
  if (t <= 0.0) {
    std::copy(x0, x0 + dimension_, out);
  } else if (t >= 1.0) {
    std::copy(x1, x1 + dimension_, out);
  } else {
    model_->trajectory(x0, x1, result).state(t * result.tau, out);
  }
}

}  // namespace btit::algorithms::kinodynamic
