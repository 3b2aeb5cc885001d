#include "algorithms/planners/PlannerCommon.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/GeometricEquations.h>

#include <boost/math/constants/constants.hpp>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

namespace btit::planners {

namespace ob = ompl::base;

double rdiscRadius(double rewireFactor, unsigned int dimension, double measure, double n) {
  const double d = static_cast<double>(dimension);
  const double unitBall = ompl::unitNBallMeasure(dimension);
  return rewireFactor * 2.0 *
         std::pow((1.0 + 1.0 / d) * (measure / unitBall) * (std::log(n) / n), 1.0 / d);
}

double referenceRdiscRadius(double rewireFactor, unsigned int dimension, double measure, double n) {
  const double d = static_cast<double>(dimension);
  return rdiscRadius(rewireFactor, dimension, measure, n) * std::pow(2.0, 1.0 / d) / 2.0;
}

unsigned int kNearest(double rewireFactor, unsigned int dimension, double n) {
  const double d = static_cast<double>(dimension);
  const double e = boost::math::constants::e<double>();
  return static_cast<unsigned int>(std::ceil(rewireFactor * (e + e / d) * std::log(n)));
}

void registerSolution(const ob::Planner& planner, const ob::OptimizationObjectivePtr& objective,
                      const std::vector<const ob::State*>& states, double cost,
                      std::vector<ob::State*>& copies) {
  const auto& si = planner.getSpaceInformation();
  for (ob::State* s : copies) si->freeState(s);
  copies.clear();
  auto geometric = std::make_shared<ompl::geometric::PathGeometric>(si);
  std::vector<const ob::State*> copied;
  for (const ob::State* s : states) {
    copies.push_back(si->cloneState(s));
    geometric->append(copies.back());
    copied.push_back(copies.back());
  }
  ob::PlannerSolution solution(geometric);
  solution.setPlannerName(planner.getName());
  solution.setOptimized(objective, ob::Cost(cost), objective->isSatisfied(ob::Cost(cost)));
  const auto& pdef = planner.getProblemDefinition();
  pdef->addSolutionPath(solution);
  if (const auto& callback = pdef->getIntermediateSolutionCallback()) {
    callback(&planner, copied, ob::Cost(cost));
  }
}

ob::OptimizationObjectivePtr plannableObjective(const ob::Planner& planner) {
  const char* name = planner.getName().c_str();
  const auto& pdef = planner.getProblemDefinition();
  const auto& si = planner.getSpaceInformation();
  if (!pdef->hasOptimizationObjective()) {
    OMPL_WARN("%s: the problem has no optimization objective; optimizing path length", name);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  }
  ob::OptimizationObjectivePtr objective = pdef->getOptimizationObjective();
  const ob::Cost one(1.0), two(2.0);
  if (objective->identityCost().value() != 0.0 ||
      objective->combineCosts(one, two).value() != 3.0 || !objective->isCostBetterThan(one, two) ||
      !(objective->infiniteCost().value() == std::numeric_limits<double>::infinity())) {
    OMPL_ERROR(
        "%s: the objective '%s' is not a sum of motion costs to minimise (identity 0, "
        "combineCosts a + b, smaller better, infinite cost +inf): not supported",
        name, objective->getDescription().c_str());
    return nullptr;
  }
  const double measure = si->getSpaceMeasure();
  if (!(std::isfinite(measure) && measure > 0.0)) {
    OMPL_ERROR(
        "%s: the state space '%s' has measure %g; the planner needs a finite positive "
        "measure (set the space's bounds)",
        name, si->getStateSpace()->getName().c_str(), measure);
    return nullptr;
  }
  return objective;
}

ob::InformedSamplerPtr informedSamplerOf(const ob::OptimizationObjectivePtr& objective,
                                         const ob::ProblemDefinitionPtr& problem,
                                         unsigned int maxCalls) {
  ob::InformedSamplerPtr sampler;
  try {
    sampler = objective->allocInformedStateSampler(problem, maxCalls);
  } catch (const std::exception& error) {
    throw std::runtime_error("the objective '" + objective->getDescription() +
                             "' cannot sample this problem: " + error.what());
  }
  if (!sampler) {
    throw std::runtime_error("the objective '" + objective->getDescription() +
                             "' gives no informed sampler");
  }
  return sampler;
}

}  // namespace btit::planners
