#include "algorithms/PlanningRun.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "algorithms/planners/BTITstar.h"
#include "algorithms/planners/EITstar.h"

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

// A recording of a planner that does not report its own events (any OMPL planner but btit's):
// its graph (getPlannerData) as snapshots, each one a batch of vertices, pruned vertices and
// one tree of edges, and its improvements' paths. A vertex is known by the exact bits of its
// state, so one that stays in the graph keeps its id from snapshot to snapshot.
class GraphSnapshots {
 public:
  GraphSnapshots(PlannerEvents& events, const ompl::base::PlannerPtr& planner)
      : events_(events), planner_(planner), si_(planner->getSpaceInformation()) {
    const auto& properties = planner->getPlannerProgressProperties();
    const auto batches = properties.find("batches INTEGER");
    if (batches != properties.end()) batches_ = batches->second;
  }

  // At every evaluation of the termination condition (elapsed: seconds since solve started):
  // a snapshot when the planner's batch count changed (read at most once per millisecond) or,
  // without one, every 0.1 s.
  void poll(double elapsed) {
    if (elapsed < nextRead_) return;
    if (batches_) {
      nextRead_ = elapsed + 0.001;
      const std::string count = batches_();
      if (count == lastBatches_) return;
      lastBatches_ = count;
    } else {
      nextRead_ = elapsed + 0.1;
    }
    snapshot();
  }

  // A new solution of cost (its states start first): a snapshot, then the incumbent.
  void improved(double cost, const std::vector<const ompl::base::State*>& states) {
    if (!(cost < best_)) return;  // seen already (the callback and the poll both see it)
    best_ = cost;
    snapshot();
    std::vector<VertexId> path;
    for (const auto* state : states) path.push_back(idOf(state));
    events_.improved(cost, path);
    events_.met(SearchSide::Forward, path.size() > 1 ? path[path.size() - 2] : kNoVertex,
                path.back(), cost, true);
  }

  // Every vertex and edge of the planner's graph now.
  void snapshot() {
    ompl::base::PlannerData data(si_);
    planner_->getPlannerData(data);
    events_.batchStarted(snapshots_++, best_, std::numeric_limits<double>::quiet_NaN(), 0);
    std::vector<VertexId> ids(data.numVertices(), kNoVertex);
    std::set<VertexId> present;
    for (unsigned int i = 0; i < data.numVertices(); ++i) {
      const ompl::base::State* state = data.getVertex(i).getState();
      if (state == nullptr) continue;
      ids[i] = idOf(state);
      present.insert(ids[i]);
    }
    for (auto it = byState_.begin(); it != byState_.end();) {
      if (present.count(it->second) == 0) {
        events_.vertexPruned(it->second);  // ids are never reused: the state gets a new one
        it = byState_.erase(it);
      } else {
        ++it;
      }
    }
    events_.treeCleared(SearchSide::Forward);
    std::vector<unsigned int> targets;
    for (unsigned int i = 0; i < data.numVertices(); ++i) {
      if (ids[i] == kNoVertex) continue;
      if (data.isStartVertex(i)) events_.reached(SearchSide::Forward, ids[i], kNoVertex, 0.0);
      data.getEdges(i, targets);
      for (unsigned int j : targets) {
        if (j < ids.size() && ids[j] != kNoVertex) {
          events_.reached(SearchSide::Forward, ids[j], ids[i],
                          std::numeric_limits<double>::quiet_NaN());
        }
      }
    }
  }

 private:
  VertexId idOf(const ompl::base::State* state) {
    si_->getStateSpace()->copyToReals(values_, state);
    const auto [it, added] = byState_.emplace(values_, next_);
    if (added) {
      events_.vertexAdded(next_, values_);
      ++next_;
    }
    return it->second;
  }

  PlannerEvents& events_;
  ompl::base::PlannerPtr planner_;
  ompl::base::SpaceInformationPtr si_;
  std::function<std::string()> batches_;
  std::string lastBatches_;
  double nextRead_ = 0.0;
  double best_ = std::numeric_limits<double>::infinity();
  std::uint64_t snapshots_ = 0;
  std::map<std::vector<double>, VertexId> byState_;
  VertexId next_ = 0;
  std::vector<double> values_;
};

// The states of a solution path, start to goal.
std::vector<const ompl::base::State*> pathStates(const ompl::base::PathPtr& path) {
  auto* geometric = path->as<ompl::geometric::PathGeometric>();
  return {geometric->getStates().begin(), geometric->getStates().end()};
}

// Records the costs a planner reports into an outcome, with their times since start() and the
// motions checked by then: from the intermediate-solution callback (record) and from the
// problem definition's solutions (poll, see runPlanner).
class CostRecorder {
 public:
  CostRecorder(kinodynamic::KinodynamicSetup& setup, RunOutcome& outcome, GraphSnapshots* snapshots)
      : setup_(setup),
        outcome_(outcome),
        motionsBefore_(setup.motionValidator()->motionChecks()),
        snapshots_(snapshots) {}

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
        const double cost = solution.opt_
                                ? solution.cost_.value()
                                : solution.path_->cost(pdef->getOptimizationObjective()).value();
        record(cost);
        if (snapshots_) snapshots_->improved(cost, pathStates(solution.path_));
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
  GraphSnapshots* snapshots_;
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
                      const ompl::base::PlannerTerminationCondition& limit, PlannerEvents* events) {
  const auto& pdef = setup.problemDefinition();
  RunOutcome outcome;
  const Counters before = countersOf(setup);

  // A setup may be run more than once; solutions of an earlier run must not count in this one.
  pdef->clearSolutionPaths();
  planner->setProblemDefinition(pdef);
  planner->setup();

  // btit's planners report their own events; any other is recorded by snapshots of its graph.
  auto* btitstar = dynamic_cast<planners::BTITstar*>(planner.get());
  auto* eitstar = dynamic_cast<planners::EITstar*>(planner.get());
  std::optional<GraphSnapshots> snapshots;
  if (events != nullptr) {
    if (btitstar != nullptr) {
      btitstar->setEvents(events);
    } else if (eitstar != nullptr) {
      eitstar->setEvents(events);
    } else {
      snapshots.emplace(*events, planner);
    }
  }
  GraphSnapshots* graph = snapshots ? &*snapshots : nullptr;

  CostRecorder recorder(setup, outcome, graph);
  pdef->setIntermediateSolutionCallback(
      [&recorder, graph](const ompl::base::Planner*,
                         const std::vector<const ompl::base::State*>& states,
                         const ompl::base::Cost cost) {
        recorder.record(cost.value());
        if (graph) graph->improved(cost.value(), states);
      });
  const ompl::base::PlannerTerminationCondition condition([&] {
    recorder.poll();
    if (graph) graph->poll(recorder.elapsed());
    return limit();
  });
  setup.objective()->setSamplingStop([&limit] { return limit(); });

  if (events != nullptr) events->runStarted();
  recorder.start();
  const auto status = planner->solve(condition);
  outcome.planningTime = recorder.elapsed();
  recorder.poll();
  if (btitstar != nullptr && events != nullptr) btitstar->setEvents(nullptr);
  if (eitstar != nullptr && events != nullptr) eitstar->setEvents(nullptr);

  setup.objective()->setSamplingStop({});
  pdef->setIntermediateSolutionCallback({});

  outcome.solved = status == ompl::base::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (outcome.solved && outcome.improvements.empty()) {
    const double cost = pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value();
    recorder.record(cost);
    if (graph) graph->improved(cost, pathStates(pdef->getSolutionPath()));
  }
  if (graph) graph->snapshot();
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
