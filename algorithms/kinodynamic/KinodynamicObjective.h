// The kinodynamic optimisation objective: the optimal steering cost of each directed edge.
#pragma once

#include <ompl/base/OptimizationObjective.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "algorithms/kinodynamic/HeuristicMode.h"
#include "algorithms/kinodynamic/KinodynamicStateSpace.h"
#include "algorithms/kinodynamic/PositionLowerBound.h"
#include "algorithms/kinodynamic/SteeringModel.h"

namespace btit::algorithms::kinodynamic {

/// Options of the samplers: the distribution every sampler of the adapter draws from (the
/// space's default sampler and the informed sampler), and the informed sampler's own options,
/// set through the objective that allocates it.
struct SamplerOptions {
  /// The sampling distribution (KinodynamicSetup gives it to the state space); unset is the
  /// system's defaultSampling, which KinodynamicSetup::options() then reports.
  std::optional<SamplingDistribution> distribution;
  /// Uniform draws tried per sampleUniform call before giving up (bounded on purpose).
  unsigned int attemptsPerCall = 200;
  /// Seed of the samplers' own generators (informed and default state samplers); unset draws
  /// it from OMPL's global seed sequence
  /// (ompl::RNG::setSeed), set makes sampling independent of what else used OMPL's RNGs.
  std::optional<std::uint32_t> seed;
};

/// Cost of a path = sum over its edges of c*(x_i, x_i+1), the optimal steering cost (the
/// paper, Eq. 3). State costs are the identity (zero). The cost-to-go heuristic is
/// c*(x, goal) and the informed sampler is InformedSteeringSampler; the edge heuristic
/// depends on the HeuristicMode (see HeuristicMode.h).
class KinodynamicObjective : public ompl::base::OptimizationObjective {
 public:
  /// The objective of model's problem with the given edge heuristic.
  KinodynamicObjective(const ompl::base::SpaceInformationPtr& si,
                       std::shared_ptr<const SteeringModel> model, HeuristicMode mode,
                       SamplerOptions samplerOptions = {});

  /// Zero: the cost is entirely in the edges.
  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  /// c*(s1, s2), directed.
  ompl::base::Cost motionCost(const ompl::base::State* s1,
                              const ompl::base::State* s2) const override;
  /// c*(s1, s2) in Steering mode, PositionLowerBound in SymmetricPositionBound mode,
  /// min(c*(s1, s2), c*(s2, s1)) in SymmetricSteering mode.
  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1,
                                       const ompl::base::State* s2) const override;
  /// The steering cost is directed.
  bool isSymmetric() const override { return false; }
  /// An InformedSteeringSampler over the exact informed set h_S(x) + h_G(x) < C.
  ompl::base::InformedSamplerPtr allocInformedStateSampler(
      const ompl::base::ProblemDefinitionPtr& probDefn, unsigned int maxNumberCalls) const override;

  /// The edge heuristic in use.
  HeuristicMode heuristicMode() const { return mode_; }
  /// The model shared with the rest of the adapter.
  const std::shared_ptr<const SteeringModel>& model() const { return model_; }
  /// Makes every sampler allocated by this objective give up at once while stop() is true:
  /// samplers get no termination condition from OMPL, and time limits must hold.
  void setSamplingStop(std::function<bool()> stop);

 private:
  std::shared_ptr<const SteeringModel> model_;
  HeuristicMode mode_;
  PositionLowerBound bound_;
  SamplerOptions samplerOptions_;
  // Shared with the samplers, which may be allocated before the stop is set.
  std::shared_ptr<std::function<bool()>> samplingStop_;
};

}  // namespace btit::algorithms::kinodynamic
