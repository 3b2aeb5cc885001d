#include "algorithms/kinodynamic/KinodynamicObjective.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <utility>

#include "algorithms/kinodynamic/InformedSteeringSampler.h"

namespace btit::algorithms::kinodynamic {

namespace {

const double* valuesOf(const ompl::base::State* state) {
  return state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}

}  // namespace

KinodynamicObjective::KinodynamicObjective(const ompl::base::SpaceInformationPtr& si,
                                           std::shared_ptr<const SteeringModel> model,
                                           HeuristicMode mode, SamplerOptions samplerOptions)
    : ompl::base::OptimizationObjective(si),
      model_(std::move(model)),
      mode_(mode),
      bound_(model_->problem().system),
      samplerOptions_(samplerOptions),
      samplingStop_(std::make_shared<std::function<bool()>>()) {
  description_ = "Optimal steering cost (" + toString(mode_) + " edge heuristic)";
  // The cost-to-go heuristic follows the edge heuristic, so that a planner using both sees
  // one consistent pair (in SymmetricPositionBound mode, c*(x, goal) would be a second,
  // asymmetric heuristic).
  const auto* goalValues = model_->problem().goal.data();
  setCostToGoHeuristic([this, goalValues](const ompl::base::State* state, const ompl::base::Goal*) {
    const double* x = valuesOf(state);
    switch (mode_) {
      case HeuristicMode::Steering:
        return ompl::base::Cost(model_->solve(x, goalValues).cost);
      case HeuristicMode::SymmetricSteering:
        return ompl::base::Cost(
            std::min(model_->solve(x, goalValues).cost, model_->solve(goalValues, x).cost));
      case HeuristicMode::SymmetricPositionBound:
        break;
    }
    return ompl::base::Cost(bound_(x, goalValues));
  });
}

ompl::base::Cost KinodynamicObjective::stateCost(const ompl::base::State*) const {
  return identityCost();
}

ompl::base::Cost KinodynamicObjective::motionCost(const ompl::base::State* s1,
                                                  const ompl::base::State* s2) const {
  return ompl::base::Cost(model_->solve(valuesOf(s1), valuesOf(s2)).cost);
}

ompl::base::Cost KinodynamicObjective::motionCostHeuristic(const ompl::base::State* s1,
                                                           const ompl::base::State* s2) const {
  switch (mode_) {
    case HeuristicMode::Steering:
      return motionCost(s1, s2);
    case HeuristicMode::SymmetricSteering:
      return ompl::base::Cost(std::min(motionCost(s1, s2).value(), motionCost(s2, s1).value()));
    case HeuristicMode::SymmetricPositionBound:
      break;
  }
  return ompl::base::Cost(bound_(valuesOf(s1), valuesOf(s2)));
}

ompl::base::InformedSamplerPtr KinodynamicObjective::allocInformedStateSampler(
    const ompl::base::ProblemDefinitionPtr& probDefn, unsigned int maxNumberCalls) const {
  const unsigned int attempts = std::min(maxNumberCalls, samplerOptions_.attemptsPerCall);
  return std::make_shared<InformedSteeringSampler>(probDefn, attempts, model_, samplingStop_,
                                                   samplerOptions_.seed);
}

void KinodynamicObjective::setSamplingStop(std::function<bool()> stop) {
  *samplingStop_ = std::move(stop);
}

}  // namespace btit::algorithms::kinodynamic
