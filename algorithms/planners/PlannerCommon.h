// Pieces btit's OMPL planners share: the RGG neighbourhood of a batch, and registering an
// improved solution with the problem definition.
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/samplers/InformedStateSampler.h>

#include <vector>

namespace btit::planners {

/// PRM*'s r-disc radius (Karaman and Frazzoli 2011), as OMPL's BIT* uses it:
/// r = eta 2 [(1 + 1/d) (measure / zeta_d) (log n / n)]^(1/d), measure the (informed) set's
/// measure in distance units, n the number of states.
double rdiscRadius(double rewireFactor, unsigned int dimension, double measure, double n);

/// The radius of the BTIT* authors' code: the 2 inside the root,
/// r = eta [2 (1 + 1/d) (measure / zeta_d) (log n / n)]^(1/d), smaller than PRM*'s by the
/// factor 2^(1/d) / 2 (0.59 for d = 4, 0.54 for d = 10). Kept for comparison only: below PRM*'s
/// constant the asymptotic-optimality argument no longer holds.
double referenceRdiscRadius(double rewireFactor, unsigned int dimension, double measure, double n);

/// The k-nearest neighbour count k = ceil(eta (e + e/d) log n), the constant kept a float.
unsigned int kNearest(double rewireFactor, unsigned int dimension, double n);

/// Registers states (start first) as an exact solution of cost with the planner's problem
/// definition (optimized, satisfied per objective) and calls its intermediate-solution
/// callback. The states are copied into copies (whose previous states are freed), because a
/// planner may free its own states later (pruning).
void registerSolution(const ompl::base::Planner& planner,
                      const ompl::base::OptimizationObjectivePtr& objective,
                      const std::vector<const ompl::base::State*>& states, double cost,
                      std::vector<ompl::base::State*>& copies);

/// What btit's planners need of a problem before planning, checked in setup() so that a problem
/// they cannot handle fails there with OMPL_ERROR (setup_ stays false and solve() returns
/// ABORT) instead of crashing later. No objective: OMPL_WARN and the path length objective, as
/// OMPL's BIT*, AIT* and EIT* do. The objective must be additive with zero identity and smaller
/// costs better (btit's searches add doubles); the space must have a finite positive measure
/// (r-disc radii, and uniform samples inside its bounds: a RealVectorStateSpace without bounds
/// has measure 0, one with infinite bounds infinity). Returns the objective or nullptr after
/// logging why not.
ompl::base::OptimizationObjectivePtr plannableObjective(const ompl::base::Planner& planner);

/// The objective's informed sampler for problem with maxCalls draws per call. Throws
/// std::runtime_error, naming the objective and why, when the objective cannot make one for this
/// problem (it returns none, or OMPL's sampler throws, e.g. the path length's direct sampler on
/// a space it does not support); RandomGeometricGraph makes its sampler through this.
ompl::base::InformedSamplerPtr informedSamplerOf(
    const ompl::base::OptimizationObjectivePtr& objective,
    const ompl::base::ProblemDefinitionPtr& problem, unsigned int maxCalls);

}  // namespace btit::planners
