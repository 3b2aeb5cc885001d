// Pieces btit's OMPL planners share: the RGG neighbourhood of a batch, and registering an
// improved solution with the problem definition.
#pragma once

#include <ompl/base/Planner.h>

#include <vector>

namespace btit::planners {

/// PRM*'s r-disc radius (Karaman and Frazzoli 2011), as OMPL's BIT* uses it:
/// r = eta 2 [(1 + 1/d) (measure / zeta_d) (log n / n)]^(1/d), measure the (informed) set's
/// measure in distance units, n the number of states.
double rdiscRadius(double rewireFactor, unsigned int dimension, double measure, double n);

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

}  // namespace btit::planners
