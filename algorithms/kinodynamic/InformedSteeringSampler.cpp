#include "algorithms/kinodynamic/InformedSteeringSampler.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace btit::algorithms::kinodynamic {

namespace {

const double* valuesOf(const ompl::base::State* state) {
  return state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}

double* valuesOf(ompl::base::State* state) {
  return state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}

// The stop condition is a std::function that may read a clock; evaluating it once per this
// many draws keeps its cost negligible while still stopping within microseconds.
constexpr unsigned int kStopCheckPeriod = 8;

}  // namespace

InformedSteeringSampler::InformedSteeringSampler(const ompl::base::ProblemDefinitionPtr& probDefn,
                                                 unsigned int attemptsPerCall,
                                                 std::shared_ptr<const SteeringModel> model,
                                                 std::shared_ptr<const std::function<bool()>> stop,
                                                 std::optional<std::uint32_t> seed)
    : ompl::base::InformedSampler(probDefn, attemptsPerCall),
      model_(std::move(model)),
      stop_(std::move(stop)),
      kinodynamicSpace_(dynamic_cast<const KinodynamicStateSpace*>(space_.get())),
      attemptsPerCall_(std::max(1u, attemptsPerCall)),
      fullMeasure_(space_->getMeasure()) {
  if (seed) {
    rng_.setLocalSeed(*seed);
  }
  if (kinodynamicSpace_ == nullptr) {
    throw std::invalid_argument("InformedSteeringSampler needs a KinodynamicStateSpace");
  }
  const auto& problem = model_->problem();
  minimumCost_ = model_->steering().solve(problem.start.data(), problem.goal.data()).cost;
}

double InformedSteeringSampler::solutionCostThrough(const double* x, double maxCost) const {
  const auto& problem = model_->problem();
  const double toState = model_->solve(problem.start.data(), x).cost;
  if (!(toState < maxCost)) {
    return toState;
  }
  return toState + model_->solve(x, problem.goal.data()).cost;
}

void InformedSteeringSampler::drawUniform(double* x) {
  kinodynamicSpace_->drawState(rng_, x);
}

void InformedSteeringSampler::record(Tally& tally, double cost, bool accepted, double weight) {
  if (tally.cost != cost) {
    tally = Tally{cost, 0.0, 0.0};
  }
  tally.draws += weight;
  if (accepted) {
    tally.accepted += weight;
  }
}

bool InformedSteeringSampler::sampleUniform(ompl::base::State* statePtr,
                                            const ompl::base::Cost& maxCost) {
  return sampleUniform(statePtr, ompl::base::Cost(-std::numeric_limits<double>::infinity()),
                       maxCost);
}

bool InformedSteeringSampler::sampleUniform(ompl::base::State* statePtr,
                                            const ompl::base::Cost& minCost,
                                            const ompl::base::Cost& maxCost) {
  const double upper = maxCost.value();
  if (!std::isfinite(upper)) {
    drawUniform(valuesOf(statePtr));
    return true;
  }
  // A tiny relative margin: states on the optimal start-goal trajectory have h equal to
  // c*(start, goal) up to rounding, and must not be excluded by a lower limit at that value.
  const double lower = minCost.value();
  const bool lowerActive = lower > minimumCost_ * (1.0 + 1e-9);
  double* x = valuesOf(statePtr);
  for (unsigned int attempt = 0; attempt < attemptsPerCall_; ++attempt) {
    // Drawn before the stop check so that the state never holds stale memory: AIT* 1.5.2 keeps
    // calling until the state it gets is valid, whatever sampleUniform returns.
    drawUniform(x);
    ++totalDraws_;
    if (attempt % kStopCheckPeriod == 0 && stop_ && *stop_ && (*stop_)()) {
      return false;
    }
    const double cost = solutionCostThrough(x, upper);
    const bool belowUpper = cost < upper;
    const double weight = kinodynamicSpace_->uniformWeight(x);
    record(upperTally_, upper, belowUpper, weight);
    if (lowerActive) {
      record(lowerTally_, lower, cost < lower, weight);
    }
    if (belowUpper && (!lowerActive || cost >= lower)) {
      ++totalAccepted_;
      return true;
    }
  }
  return false;
}

double InformedSteeringSampler::acceptanceRate() const {
  // Before any draw at this cost the rate of the previous (larger) cost is the best guess; it
  // can only overestimate the measure, which makes the r-disc radius err on the large side.
  const Tally& tally = upperTally_;
  if (tally.draws == 0.0) {
    return 1.0;
  }
  return (tally.accepted + 1.0) / (tally.draws + 2.0);
}

double InformedSteeringSampler::getInformedMeasure(const ompl::base::Cost& currentCost) const {
  if (!std::isfinite(currentCost.value())) {
    return fullMeasure_;
  }
  if (!(currentCost.value() > minimumCost_)) {
    return 0.0;
  }
  return fullMeasure_ * acceptanceRate();
}

double InformedSteeringSampler::getInformedMeasure(const ompl::base::Cost& minCost,
                                                   const ompl::base::Cost& maxCost) const {
  const double upperMeasure = getInformedMeasure(maxCost);
  if (!(minCost.value() > minimumCost_ * (1.0 + 1e-9))) {
    return upperMeasure;
  }
  double lowerMeasure = 0.0;
  if (lowerTally_.cost == minCost.value() && lowerTally_.draws > 0.0) {
    lowerMeasure = fullMeasure_ * lowerTally_.accepted / lowerTally_.draws;
  }
  return std::max(upperMeasure - lowerMeasure, 0.0);
}

ompl::base::Cost InformedSteeringSampler::heuristicSolnCost(
    const ompl::base::State* statePtr) const {
  return ompl::base::Cost(
      solutionCostThrough(valuesOf(statePtr), std::numeric_limits<double>::infinity()));
}

}  // namespace btit::algorithms::kinodynamic
