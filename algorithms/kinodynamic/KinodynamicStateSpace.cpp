#include "algorithms/kinodynamic/KinodynamicStateSpace.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "common/Error.h"

namespace btit::algorithms::kinodynamic {

namespace {

std::string shown(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Draws from the space's SamplingDistribution; near and Gaussian draws stay OMPL's.
class MixtureStateSampler : public ompl::base::RealVectorStateSampler {
 public:
  MixtureStateSampler(const KinodynamicStateSpace* space, std::optional<std::uint32_t> seed)
      : ompl::base::RealVectorStateSampler(space), kinodynamic_(space) {
    if (seed) {
      rng_.setLocalSeed(*seed);
    }
  }

  void sampleUniform(ompl::base::State* state) override {
    kinodynamic_->drawState(rng_, state->as<ompl::base::RealVectorStateSpace::StateType>()->values);
  }

 private:
  const KinodynamicStateSpace* kinodynamic_;
};

}  // namespace

void SamplingDistribution::validate() const {
  if (!(fullShare > 0.0 && fullShare <= 1.0)) {
    throw InputError(describeInput("sampler", "full_share",
                                   "must be in (0, 1] (full support), got " + shown(fullShare)));
  }
  if (!(restFraction > 0.0 && restFraction <= 1.0)) {
    throw InputError(
        describeInput("sampler", "rest_fraction", "must be in (0, 1], got " + shown(restFraction)));
  }
}

SamplingDistribution defaultSampling(const dynamics::LtiSystem& system) {
  // By structure, not by name, so that a system from a problem file gets the same choice as a
  // built-in model of its kind: deeper than a double integrator (the quadrotor: 4) -> mixture.
  if (dynamics::controllabilityIndex(system) > 2) {
    return SamplingDistribution{};
  }
  return SamplingDistribution{1.0, 1.0};
}

KinodynamicStateSpace::KinodynamicStateSpace(std::shared_ptr<const SteeringModel> model,
                                             SamplingDistribution sampling,
                                             double nonPositionWeight,
                                             std::optional<std::uint32_t> samplerSeed)
    : ompl::base::RealVectorStateSpace(static_cast<unsigned int>(model->stateDimension())),
      model_(std::move(model)),
      sampling_(sampling),
      weight_(nonPositionWeight),
      samplerSeed_(samplerSeed),
      positions_(model_->positionDimension()) {
  sampling_.validate();
  if (!(weight_ > 0.0 && std::isfinite(weight_))) {
    throw InputError(describeInput("adapter", "distance_weight",
                                   "must be positive and finite, got " + shown(weight_)));
  }
  const auto& system = model_->problem().system;
  ompl::base::RealVectorBounds bounds(static_cast<unsigned int>(system.stateDimension()));
  double restVolumeRatio = 1.0;
  for (int i = 0; i < system.stateDimension(); ++i) {
    bounds.setLow(static_cast<unsigned int>(i), system.lower(i));
    bounds.setHigh(static_cast<unsigned int>(i), system.upper(i));
    setDimensionName(static_cast<unsigned int>(i), system.stateNames[static_cast<std::size_t>(i)]);
    if (i < positions_) {
      continue;
    }
    // Rest (zero) is inside the bounds of every shipped problem; a range that excludes it is
    // not narrowed, so the rest box always lies inside the bounds.
    const bool containsRest = system.lower(i) <= 0.0 && 0.0 <= system.upper(i);
    const double fraction = containsRest ? sampling_.restFraction : 1.0;
    restLower_.push_back(containsRest ? fraction * system.lower(i) : system.lower(i));
    restUpper_.push_back(containsRest ? fraction * system.upper(i) : system.upper(i));
    restVolumeRatio *= fraction;
  }
  restDensityRatio_ = sampling_.fullShare + (1.0 - sampling_.fullShare) / restVolumeRatio;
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

double KinodynamicStateSpace::distance(const ompl::base::State* state1,
                                       const ompl::base::State* state2) const {
  return distance(state1->as<StateType>()->values, state2->as<StateType>()->values);
}

double KinodynamicStateSpace::getMeasure() const {
  double measure = 1.0;
  for (unsigned int i = 0; i < dimension_; ++i) {
    const double width = bounds_.high[i] - bounds_.low[i];
    measure *= static_cast<int>(i) < positions_ ? width : weight_ * width;
  }
  return measure;
}

double KinodynamicStateSpace::getMaximumExtent() const {
  double squared = 0.0;
  for (unsigned int i = 0; i < dimension_; ++i) {
    const double width = bounds_.high[i] - bounds_.low[i];
    squared += static_cast<int>(i) < positions_ ? width * width : weight_ * weight_ * width * width;
  }
  return std::sqrt(squared);
}

ompl::base::StateSamplerPtr KinodynamicStateSpace::allocDefaultStateSampler() const {
  // Not the informed sampler's seed: the two generators must not draw the same sequence.
  const auto seed =
      samplerSeed_ ? std::optional<std::uint32_t>(*samplerSeed_ ^ 0x9e3779b9u) : std::nullopt;
  return std::make_shared<MixtureStateSampler>(this, seed);
}

void KinodynamicStateSpace::drawState(ompl::RNG& rng, double* x) const {
  const bool full = sampling_.uniform() || rng.uniform01() < sampling_.fullShare;
  for (unsigned int i = 0; i < dimension_; ++i) {
    const auto rest = static_cast<std::size_t>(static_cast<int>(i) - positions_);
    if (full || static_cast<int>(i) < positions_) {
      x[i] = rng.uniformReal(bounds_.low[i], bounds_.high[i]);
    } else {
      x[i] = rng.uniformReal(restLower_[rest], restUpper_[rest]);
    }
  }
}

double KinodynamicStateSpace::uniformWeight(const double* x) const {
  for (std::size_t k = 0; k < restLower_.size(); ++k) {
    const double value = x[static_cast<std::size_t>(positions_) + k];
    if (value < restLower_[k] || value > restUpper_[k]) {
      return 1.0 / sampling_.fullShare;
    }
  }
  return 1.0 / restDensityRatio_;
}

}  // namespace btit::algorithms::kinodynamic
