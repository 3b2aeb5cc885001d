// Rejection sampling of the exact kinodynamic informed set, with a bounded number of attempts.
#pragma once

#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "algorithms/kinodynamic/KinodynamicStateSpace.h"
#include "algorithms/kinodynamic/SteeringModel.h"

namespace btit::algorithms::kinodynamic {

/// Samples states x with h_S(x) + h_G(x) < C, h_S = c*(start, x), h_G = c*(x, goal): the exact
/// set of states that could lie on a solution better than C (steering ignores obstacles, so
/// both terms are admissible). Draws uniformly in the state bounds and rejects; h_G is only
/// computed when h_S < C. "Uniform draws" are draws of the space's SamplingDistribution
/// (uniform when it is set to be); the acceptance counts are importance-weighted by
/// KinodynamicStateSpace::uniformWeight so that they estimate uniform measure either way.
///
/// Each call tries at most attemptsPerCall draws and returns false when they are used up or
/// when the stop condition holds; the state then holds the last uniform draw (a call always
/// makes at least one, so the state never holds stale memory). BIT* and ABIT*
/// discard a state when sampleUniform returns false (their batch loop allows 2 tries per
/// wanted sample), while AIT* 1.5.2 ignores the return value and keeps any valid state, so
/// for AIT* an exhausted call yields a uniform sample instead of a hang.
///
/// getInformedMeasure is the full measure times the acceptance rate observed for that cost
/// (Laplace-smoothed: (accepted + 1) / (draws + 2)), so BIT*'s r-disc radius shrinks with the
/// informed set instead of staying at the full-space radius as RejectionInfSampler's does.
class InformedSteeringSampler : public ompl::base::InformedSampler {
 public:
  /// A sampler for probDefn's space; start and goal come from model's problem; seed, when
  /// given, seeds its generator (else OMPL's global seed sequence does).
  InformedSteeringSampler(const ompl::base::ProblemDefinitionPtr& probDefn,
                          unsigned int attemptsPerCall, std::shared_ptr<const SteeringModel> model,
                          std::shared_ptr<const std::function<bool()>> stop,
                          std::optional<std::uint32_t> seed = std::nullopt);

  /// A state with h_S + h_G < maxCost (uniform when maxCost is infinite).
  bool sampleUniform(ompl::base::State* statePtr, const ompl::base::Cost& maxCost) override;
  /// A state with minCost <= h_S + h_G < maxCost; minCost at or below c*(start, goal) is no
  /// constraint (BIT* passes its start-goal lower bound as the first batch's minimum).
  bool sampleUniform(ompl::base::State* statePtr, const ompl::base::Cost& minCost,
                     const ompl::base::Cost& maxCost) override;
  /// The measure is estimated, not exact.
  bool hasInformedMeasure() const override { return true; }
  /// Full measure times the acceptance rate observed at currentCost (see class comment).
  double getInformedMeasure(const ompl::base::Cost& currentCost) const override;
  /// Estimate of the measure of {minCost <= h_S + h_G < maxCost}.
  double getInformedMeasure(const ompl::base::Cost& minCost,
                            const ompl::base::Cost& maxCost) const override;
  /// h_S(x) + h_G(x), the admissible cost of the best solution through x.
  ompl::base::Cost heuristicSolnCost(const ompl::base::State* statePtr) const override;

  /// Uniform draws made against a finite cost so far.
  std::uint64_t draws() const { return totalDraws_; }
  /// Draws accepted so far.
  std::uint64_t accepted() const { return totalAccepted_; }

 private:
  // Acceptance statistics of draws against one cost level; reset when the level changes.
  // Counts are sums of importance weights (1 each for the plain uniform distribution).
  struct Tally {
    double cost = 0.0;
    double draws = 0.0;
    double accepted = 0.0;
  };
  double solutionCostThrough(const double* x, double maxCost) const;
  double acceptanceRate() const;
  void record(Tally& tally, double cost, bool accepted, double weight);

  std::shared_ptr<const SteeringModel> model_;
  std::shared_ptr<const std::function<bool()>> stop_;
  void drawUniform(double* x);

  ompl::RNG rng_;
  const KinodynamicStateSpace* kinodynamicSpace_;
  unsigned int attemptsPerCall_;
  double fullMeasure_;
  double minimumCost_;  // c*(start, goal)
  Tally upperTally_;
  Tally lowerTally_;
  std::uint64_t totalDraws_ = 0;
  std::uint64_t totalAccepted_ = 0;
};

}  // namespace btit::algorithms::kinodynamic
