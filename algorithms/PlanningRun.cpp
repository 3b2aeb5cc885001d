#include "algorithms/PlanningRun.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <chrono>
#include <cmath>
#include <string>

namespace btit::algorithms {

RunOutcome runPlanner(kinodynamic::KinodynamicSetup& setup, const ompl::base::PlannerPtr& planner,
                      const ompl::base::PlannerTerminationCondition& limit) {
  using Clock = std::chrono::steady_clock;
  const auto& pdef = setup.problemDefinition();
  RunOutcome outcome;
  const auto steeringBefore = setup.model()->steeringCalls();
  const auto solvesBefore = setup.model()->steeringSolves();
  const auto motionsBefore = setup.motionValidator()->motionChecks();
  const auto statesBefore = setup.motionValidator()->stateChecks();
  const auto collisionsBefore = setup.collisionChecker()->checks();

  // A setup may be run more than once; solutions of an earlier run must not count in this one.
  pdef->clearSolutionPaths();
  planner->setProblemDefinition(pdef);
  planner->setup();

  Clock::time_point started = Clock::now();
  const auto elapsed = [&started] {
    return std::chrono::duration<double>(Clock::now() - started).count();
  };
  const auto& validator = setup.motionValidator();
  const auto record = [&outcome, &elapsed, &validator, motionsBefore](double cost) {
    if (!std::isfinite(cost)) {
      return;
    }
    const CostEvent event{elapsed(), cost, validator->motionChecks() - motionsBefore};
    outcome.reported.push_back(event);
    if (!outcome.improvements.empty() && !(cost < outcome.improvements.back().cost)) {
      return;
    }
    outcome.improvements.push_back(event);
  };
  pdef->setIntermediateSolutionCallback(
      [&record](const ompl::base::Planner*, const std::vector<const ompl::base::State*>&,
                const ompl::base::Cost cost) { record(cost.value()); });

  // A planner's new solution shows as a new entry in the problem definition, to which every
  // planner adds its solutions (kept best first). The poll runs at every evaluation of the
  // termination condition, which BTIT* evaluates before every edge check, so it must be cheap:
  // the solution count is a lock and a compare. (Reading the `best cost` progress property
  // instead formats a double into a string at every evaluation: 15% of a 2 s BTIT* run on
  // lab_dir and about 3% of ABIT*'s, measured with perf; that biased every planning time.)
  const auto costOf = [&pdef](const ompl::base::PlannerSolution& solution) {
    return solution.opt_ ? solution.cost_.value()
                         : solution.path_->cost(pdef->getOptimizationObjective()).value();
  };
  std::size_t solutionsSeen = 0;
  const auto poll = [&] {
    const std::size_t count = pdef->getSolutionCount();
    if (count == solutionsSeen) {
      return;
    }
    solutionsSeen = count;
    for (const auto& solution : pdef->getSolutions()) {
      if (!solution.approximate_) {
        record(costOf(solution));
        return;
      }
    }
  };
  const ompl::base::PlannerTerminationCondition condition([&] {
    poll();
    return limit();
  });
  setup.objective()->setSamplingStop([&limit] { return limit(); });

  started = Clock::now();
  const auto status = planner->solve(condition);
  outcome.planningTime = elapsed();
  poll();

  setup.objective()->setSamplingStop({});
  pdef->setIntermediateSolutionCallback({});

  outcome.solved = status == ompl::base::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (outcome.solved && outcome.improvements.empty()) {
    record(pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value());
  }
  if (outcome.solved) {
    const auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    const int n = setup.model()->stateDimension();
    for (const auto* state : path->getStates()) {
      const double* x = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
      outcome.waypoints.emplace_back(Eigen::Map<const Eigen::VectorXd>(x, n));
    }
  }
  outcome.steeringCalls = setup.model()->steeringCalls() - steeringBefore;
  outcome.steeringSolves = setup.model()->steeringSolves() - solvesBefore;
  outcome.motionChecks = setup.motionValidator()->motionChecks() - motionsBefore;
  outcome.stateChecks = setup.motionValidator()->stateChecks() - statesBefore;
  outcome.collisionChecks = setup.collisionChecker()->checks() - collisionsBefore;
  return outcome;
}

}  // namespace btit::algorithms
