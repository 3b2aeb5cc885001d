#include "algorithms/planners/PlannerCommon.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/GeometricEquations.h>

#include <boost/math/constants/constants.hpp>
#include <cmath>

namespace btit::planners {

namespace ob = ompl::base;

double rdiscRadius(double rewireFactor, unsigned int dimension, double measure, double n) {
  const double d = static_cast<double>(dimension);
  const double unitBall = ompl::unitNBallMeasure(dimension);
  return rewireFactor * 2.0 *
         std::pow((1.0 + 1.0 / d) * (measure / unitBall) * (std::log(n) / n), 1.0 / d);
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

}  // namespace btit::planners
