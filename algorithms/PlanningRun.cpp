#include "algorithms/PlanningRun.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <chrono>
#include <cmath>
#include <string>

namespace btit::algorithms {

namespace {

using Clock = std::chrono::steady_clock;

// The setup's counters of steering requests, motion, state and collision checks at one moment.
struct Counters {
  std::uint64_t steeringCalls = 0;
  std::uint64_t steeringSolves = 0;
  std::uint64_t motionChecks = 0;
  std::uint64_t stateChecks = 0;
  std::uint64_t collisionChecks = 0;
};

Counters countersOf(kinodynamic::KinodynamicSetup& setup) {
  return {setup.model()->steeringCalls(), setup.model()->steeringSolves(),
          setup.motionValidator()->motionChecks(), setup.motionValidator()->stateChecks(),
          setup.collisionChecker()->checks()};
}

// Records the costs a planner reports into an outcome, with their times since start() and the
// motions checked by then: from the intermediate-solution callback (record) and from the
// problem definition's solutions (poll, see runPlanner).
class CostRecorder {
 public:
  CostRecorder(kinodynamic::KinodynamicSetup& setup, RunOutcome& outcome)
      : setup_(setup), outcome_(outcome), motionsBefore_(setup.motionValidator()->motionChecks()) {}

  // Times are measured from now on.
  void start() { started_ = Clock::now(); }
  // Seconds since start().
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

  // A reported cost: every finite one is kept in reported, the improving ones in improvements.
  void record(double cost) {
    if (!std::isfinite(cost)) {
      return;
    }
    const CostEvent event{elapsed(), cost,
                          setup_.motionValidator()->motionChecks() - motionsBefore_};
    outcome_.reported.push_back(event);
    if (!outcome_.improvements.empty() && !(cost < outcome_.improvements.back().cost)) {
      return;
    }
    outcome_.improvements.push_back(event);
  }

  // A planner's new solution shows as a new entry in the problem definition, to which every
  // planner adds its solutions. poll() runs at every evaluation of the termination condition,
  // which BTIT* evaluates before every edge check, so it must be cheap: the solution count is
  // a lock and a compare. (Reading the `best cost` progress property instead formats a double
  // into a string at every evaluation: 15% of a 2 s BTIT* run on lab_dir and about 3% of
  // ABIT*'s, measured with perf; it biased every planning time, BTIT*'s most.)
  void poll() {
    const auto& pdef = setup_.problemDefinition();
    const std::size_t count = pdef->getSolutionCount();
    if (count == solutionsSeen_) {
      return;
    }
    solutionsSeen_ = count;
    // The problem definition keeps its solutions best first.
    for (const auto& solution : pdef->getSolutions()) {
      if (!solution.approximate_) {
        record(solution.opt_ ? solution.cost_.value()
                             : solution.path_->cost(pdef->getOptimizationObjective()).value());
        return;
      }
    }
  }

 private:
  kinodynamic::KinodynamicSetup& setup_;
  RunOutcome& outcome_;
  const std::uint64_t motionsBefore_;
  Clock::time_point started_ = Clock::now();
  std::size_t solutionsSeen_ = 0;
};

// The states of the problem definition's solution path, start to goal.
std::vector<Eigen::VectorXd> solutionWaypoints(kinodynamic::KinodynamicSetup& setup) {
  std::vector<Eigen::VectorXd> waypoints;
  const auto& pdef = setup.problemDefinition();
  const auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
  const int n = setup.model()->stateDimension();
  for (const auto* state : path->getStates()) {
    const double* x = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    waypoints.emplace_back(Eigen::Map<const Eigen::VectorXd>(x, n));
  }
  return waypoints;
}

}  // namespace

ompl::base::PlannerTerminationCondition deadlineIn(double seconds) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(seconds));
  return ompl::base::PlannerTerminationCondition([deadline] { return Clock::now() >= deadline; });
}

RunOutcome runPlanner(kinodynamic::KinodynamicSetup& setup, const ompl::base::PlannerPtr& planner,
                      const ompl::base::PlannerTerminationCondition& limit) {
  const auto& pdef = setup.problemDefinition();
  RunOutcome outcome;
  const Counters before = countersOf(setup);

  // A setup may be run more than once; solutions of an earlier run must not count in this one.
  pdef->clearSolutionPaths();
  planner->setProblemDefinition(pdef);
  planner->setup();

  CostRecorder recorder(setup, outcome);
  pdef->setIntermediateSolutionCallback(
      [&recorder](const ompl::base::Planner*, const std::vector<const ompl::base::State*>&,
                  const ompl::base::Cost cost) { recorder.record(cost.value()); });
  const ompl::base::PlannerTerminationCondition condition([&] {
    recorder.poll();
    return limit();
  });
  setup.objective()->setSamplingStop([&limit] { return limit(); });

  recorder.start();
  const auto status = planner->solve(condition);
  outcome.planningTime = recorder.elapsed();
  recorder.poll();

  setup.objective()->setSamplingStop({});
  pdef->setIntermediateSolutionCallback({});

  outcome.solved = status == ompl::base::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (outcome.solved && outcome.improvements.empty()) {
    recorder.record(pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value());
  }
  if (outcome.solved) {
    outcome.waypoints = solutionWaypoints(setup);
  }
  const Counters after = countersOf(setup);
  outcome.steeringCalls = after.steeringCalls - before.steeringCalls;
  outcome.steeringSolves = after.steeringSolves - before.steeringSolves;
  outcome.motionChecks = after.motionChecks - before.motionChecks;
  outcome.stateChecks = after.stateChecks - before.stateChecks;
  outcome.collisionChecks = after.collisionChecks - before.collisionChecks;
  return outcome;
}

}  // namespace btit::algorithms
