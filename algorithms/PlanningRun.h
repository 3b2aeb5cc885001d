// One planner run on a kinodynamic setup: solve under a termination condition, record the
// cost of every improvement, and extract the solution's states.
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerTerminationCondition.h>

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "common/SearchEvents.h"

namespace btit::algorithms {

/// A solution cost reached at a time since the start of solve().
struct CostEvent {
  double time = 0.0;               ///< Seconds since solve() started.
  double cost = 0.0;               ///< Cost the planner reported.
  std::uint64_t motionChecks = 0;  ///< Motions checked since solve() started (deterministic).
};

/// The outcome of one run.
struct RunOutcome {
  /// True when the planner found an exact solution (start to the goal state).
  bool solved = false;
  /// The solution's states, start to goal (empty when not solved).
  std::vector<Eigen::VectorXd> waypoints;
  /// Wall time spent in the planner's solve() (s).
  double planningTime = 0.0;
  /// Every improvement, in time order; the first is the initial solution.
  std::vector<CostEvent> improvements;
  /// Every best cost the planner reported, in order, before improvements drops those that do
  /// not improve (a correct anytime planner never reports a worse one; tests check that).
  std::vector<CostEvent> reported;
  /// Steering requests during the run (cache hits included).
  std::uint64_t steeringCalls = 0;
  /// Steering problems actually solved during the run (cache misses).
  std::uint64_t steeringSolves = 0;
  /// Motions checked during the run.
  std::uint64_t motionChecks = 0;
  /// Single states checked by the motion validator during the run.
  std::uint64_t stateChecks = 0;
  /// Collision checks of robot positions during the run (samples and motions).
  std::uint64_t collisionChecks = 0;
};

/// A termination condition that holds once `seconds` have passed from now on the steady clock,
/// read at every evaluation (no thread, so a budget stops within one planner iteration). Not
/// OMPL's timedPlannerTerminationCondition: that reads the system clock, which an adjustment
/// of the machine's time during a long study would move, stretching or cutting a budget.
/// seconds must be small enough that now + seconds is representable (the CLI bounds it).
ompl::base::PlannerTerminationCondition deadlineIn(double seconds);

/// Runs planner on setup until limit holds (or the planner stops by itself).
///
/// Improvements are recorded from the problem definition's intermediate-solution callback
/// (BIT* and ABIT* call it) and, for planners that do not call it (AIT* in OMPL 1.5.2), by
/// watching the planner's "best cost DOUBLE" progress property each time the termination
/// condition is evaluated and, when it changes, reading the exact cost of the solution the
/// planner added to the problem definition. That happens on the planner's own thread between
/// iterations, so it neither races with nor perturbs the search, and its time is exact to one
/// iteration. A planner that reports neither way (RRTConnect) has its solution recorded when
/// solve() returns.
/// The informed samplers of setup stop as soon as limit holds.
///
/// events (null: none) receives the run's events for a recording (`btit plan --record`,
/// docs/RECORDING.md): BTIT* and EIT* send their own (setEvents); any other planner's graph is
/// read through getPlannerData and sent as vertices, pruned vertices and one tree of edges (the
/// Forward side) per snapshot, with each improvement's path: a snapshot each time the planner's
/// "batches" progress property changes (read at most once per millisecond), every 0.1 s for a
/// planner without one, at each improvement and when solve() returns.
RunOutcome runPlanner(kinodynamic::KinodynamicSetup& setup, const ompl::base::PlannerPtr& planner,
                      const ompl::base::PlannerTerminationCondition& limit,
                      PlannerEvents* events = nullptr);

}  // namespace btit::algorithms
