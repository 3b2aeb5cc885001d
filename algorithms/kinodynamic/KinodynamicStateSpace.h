// The state space of a kinodynamic problem: the box of resolved state bounds, with
// interpolation along the optimal steering trajectory, the sampling distribution every planner
// draws from, and the (optionally position-weighted) distance planners find neighbours with.
#pragma once

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/kinodynamic/SteeringModel.h"

namespace btit::algorithms::kinodynamic {

/// The sampling distribution of the adapter: a mixture that keeps full support. With
/// probability fullShare a draw is uniform in the full state bounds; otherwise the positions
/// are uniform in their bounds and every other coordinate is uniform in its bounds scaled by
/// restFraction towards rest (zero). fullShare = 1 or restFraction = 1 is the plain uniform
/// distribution. Every density stays at least fullShare times the uniform one, so every open
/// set keeps positive probability (what the asymptotic-optimality arguments need). The member
/// defaults are the rest-biased mixture; which distribution a system gets unless told is
/// defaultSampling's choice.
struct SamplingDistribution {
  /// Probability of a draw uniform in the full state bounds, in (0, 1].
  double fullShare = 0.1;
  /// Fraction of each non-position range the other draws use, in (0, 1].
  double restFraction = 0.2;

  /// Throws InputError naming the field and the value when a value is out of range.
  void validate() const;
  /// True for the plain uniform distribution.
  bool uniform() const { return fullShare >= 1.0 || restFraction >= 1.0; }
};

/// The distribution a system samples from unless told otherwise: the rest-biased mixture for
/// systems whose chains of integrators are deeper than a double integrator's (controllability
/// index above 2: the linearized quadrotor, where uniform draws almost never give edges inside
/// its state bounds, or a triple integrator), plain uniform otherwise (the double integrators,
/// where uniform works and the paper's DI experiment is reproduced as it was).
/// algorithms/README.md has the measurements.
SamplingDistribution defaultSampling(const dynamics::LtiSystem& system);

/// R^n with the problem's state bounds. interpolate(from, to, t) is the state of the optimal
/// steering trajectory from `from` to `to` at time t * tau*, so anything OMPL builds by
/// interpolation follows the dynamics.
///
/// distance() is the Euclidean distance with the non-position coordinates scaled by
/// nonPositionWeight (1: OMPL's plain Euclidean distance over the full state). It is a true
/// metric for any positive weight, as GNAT (hard-coded in AIT*) needs, and getMeasure() and
/// getMaximumExtent() are taken in the same scaled units, so BIT*'s and RRT*'s r-disc radii
/// and RRT's default range agree with it. Planners use it only to find neighbours; costs come
/// from the objective (the steering cost is neither symmetric nor a metric).
class KinodynamicStateSpace : public ompl::base::RealVectorStateSpace {
 public:
  /// Builds the space from the model's resolved bounds and names its dimensions; samplerSeed,
  /// when given, seeds every default state sampler (else OMPL's global seed sequence does).
  explicit KinodynamicStateSpace(std::shared_ptr<const SteeringModel> model,
                                 SamplingDistribution sampling = {}, double nonPositionWeight = 1.0,
                                 std::optional<std::uint32_t> samplerSeed = std::nullopt);

  /// State at time t * tau* of the optimal trajectory from `from` to `to` (t in [0, 1]).
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  /// Steering trajectories are directed: interpolate(a, b, t) != interpolate(b, a, 1 - t).
  bool hasSymmetricInterpolate() const override { return false; }

  /// Euclidean distance with the non-position coordinates scaled by nonPositionWeight.
  double distance(const ompl::base::State* state1, const ompl::base::State* state2) const override;
  /// The same distance between two states' values (stateDimension values each); distance()
  /// computes it here, so both give the same bits. For callers that keep states' values in an
  /// array of their own (RandomGeometricGraph's neighbour queries).
  double distance(const double* a, const double* b) const {
    double positions = 0.0;
    double others = 0.0;
    for (int i = 0; i < positions_; ++i) {
      positions += (a[i] - b[i]) * (a[i] - b[i]);
    }
    for (unsigned int i = static_cast<unsigned int>(positions_); i < dimension_; ++i) {
      others += (a[i] - b[i]) * (a[i] - b[i]);
    }
    return std::sqrt(positions + weight_ * weight_ * others);
  }
  /// Product of the state-bound widths in distance units.
  double getMeasure() const override;
  /// Diagonal of the state bounds in distance units.
  double getMaximumExtent() const override;
  /// A sampler drawing from the SamplingDistribution (uniformNear and Gaussian as OMPL's).
  ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;

  /// One draw of the SamplingDistribution into x (stateDimension values).
  void drawState(ompl::RNG& rng, double* x) const;
  /// Uniform density over the mixture's density at x: the importance weight that turns
  /// acceptance counts of mixture draws into estimates of uniform measure.
  double uniformWeight(const double* x) const;
  /// The sampling distribution in use.
  const SamplingDistribution& sampling() const { return sampling_; }
  /// The distance weight of the non-position coordinates.
  double nonPositionWeight() const { return weight_; }

 private:
  std::shared_ptr<const SteeringModel> model_;
  SamplingDistribution sampling_;
  double weight_;
  std::optional<std::uint32_t> samplerSeed_;
  int positions_;
  std::vector<double> restLower_;  // the non-position bounds scaled towards rest
  std::vector<double> restUpper_;
  double restDensityRatio_;  // (mixture density inside the rest box) / (uniform density)
};

}  // namespace btit::algorithms::kinodynamic
