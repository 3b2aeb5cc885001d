#include "algorithms/planners/EITstar.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "algorithms/planners/PlannerCommon.h"
#include "algorithms/planners/RandomGeometricGraph.h"
#include "common/Error.h"

namespace btit::planners {

namespace ob = ompl::base;
using eitstar::kInfinity;
using eitstar::kNoVertex;
using eitstar::VertexId;

namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

// The searches' view of the shared random geometric graph: EIT*'s starts and goals, the
// symmetric neighbour sets, costs per ordered pair, and sparse checks by rank.
class EITstar::Graph : public eitstar::EffortGraph {
 public:
  explicit Graph(EITstar& planner) : planner_(planner) {}

  std::size_t vertexCount() const override { return planner_.rgg_->vertexCount(); }
  const std::vector<VertexId>& starts() const override { return planner_.starts_; }
  const std::vector<VertexId>& goals() const override { return planner_.goals_; }
  const std::vector<VertexId>& neighbours(VertexId v) override {
    return planner_.rgg_->neighbours(v);
  }
  double heuristicCost(VertexId a, VertexId b) override {
    return planner_.rgg_->heuristicCost(a, b);
  }
  // The best-estimate cost e^ is the admissible h^ (OMPL 1.5.2 has no motionCostBestEstimate).
  double estimatedCost(VertexId a, VertexId b) override {
    return planner_.rgg_->heuristicCost(a, b);
  }
  double trueCost(VertexId a, VertexId b) override { return planner_.rgg_->trueCost(a, b); }
  // N of the edge: fixed on btit's adapter, the space's resolution otherwise.
  int fullChecks(VertexId a, VertexId b) override { return planner_.rgg_->statesPerEdge(a, b); }
  int check(VertexId a, VertexId b, int begin, int end) override {
    return planner_.rgg_->checkRanks(a, b, begin, end);
  }

 private:
  EITstar& planner_;
};

EITstar::EITstar(const ob::SpaceInformationPtr& si) : ob::Planner(si, "EITstar") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.multithreaded = false;
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = true;
  specs_.directed = true;
  specs_.canReportIntermediateSolutions = true;

  declareParam<unsigned int>("batch_size", this, &EITstar::setBatchSize, &EITstar::getBatchSize,
                             "1:1:10000");
  declareParam<double>("rewire_factor", this, &EITstar::setRewireFactor, &EITstar::getRewireFactor,
                       "1.0:0.01:3.0");
  declareParam<bool>("use_k_nearest", this, &EITstar::setUseKNearest, &EITstar::getUseKNearest,
                     "0,1");
  declareParam<bool>("use_graph_pruning", this, &EITstar::setUseGraphPruning,
                     &EITstar::getUseGraphPruning, "0,1");
  declareParam<bool>("find_approximate_solutions", this, &EITstar::setTrackApproximateSolutions,
                     &EITstar::getTrackApproximateSolutions, "0,1");
  declareParam<unsigned int>("set_max_num_goals", this, &EITstar::setMaxNumberOfGoals,
                             &EITstar::getMaxNumberOfGoals, "1:1:1000");
  declareParam<unsigned int>("max_batches", this, &EITstar::setMaxBatches, &EITstar::getMaxBatches,
                             "0:1:1000000");

  const auto count = [](const std::uint64_t& value) {
    return [&value] { return std::to_string(value); };
  };
  // Read at every termination check by btit's runner (to see improvements): formatted only
  // when the cost changes.
  addPlannerProgressProperty("best cost DOUBLE", [this] {
    const double cost = bestCost();
    if (!(cost == bestCostShown_) || bestCostText_.empty()) {
      bestCostShown_ = cost;
      bestCostText_ = std::to_string(cost);
    }
    return bestCostText_;
  });
  addPlannerProgressProperty("iterations INTEGER", count(iterations_));
  addPlannerProgressProperty("batches INTEGER", count(batches_));
  addPlannerProgressProperty("samples INTEGER",
                             [this] { return std::to_string(rgg_ ? rgg_->samples() : 0); });
  addPlannerProgressProperty("state collision checks INTEGER",
                             [this] { return std::to_string(rgg_ ? rgg_->draws() : 0); });
  addPlannerProgressProperty("edge collision checks INTEGER", [this] {
    return std::to_string(search_ ? search_->counters().edgesWhitelisted : 0);
  });
  addPlannerProgressProperty("motion state checks INTEGER", [this] {
    return std::to_string(search_ ? search_->counters().stateChecks : 0);
  });
  addPlannerProgressProperty("reverse search restarts INTEGER", [this] {
    return std::to_string(search_ ? search_->restarts().size() : 0);
  });
  addPlannerProgressProperty("nearest neighbour calls INTEGER",
                             [this] { return std::to_string(rgg_ ? rgg_->nearestCalls() : 0); });
  addPlannerProgressProperty("steering evaluations INTEGER", [this] {
    return std::to_string(rgg_ ? rgg_->steeringEvaluations() : 0);
  });
}

EITstar::~EITstar() {
  clear();
}

void EITstar::setBatchSize(unsigned int size) {
  if (size < 1 || size > 10000) {
    throw InputError("eitstar: batch_size: must be in 1..10000, got " + std::to_string(size));
  }
  batchSize_ = size;
}

void EITstar::setRewireFactor(double factor) {
  if (!(factor >= 1.0 && factor <= 3.0)) {
    throw InputError("eitstar: rewire_factor: must be in [1, 3], got " + number(factor));
  }
  rewireFactor_ = factor;
  if (rgg_) rgg_->setRewireFactor(factor);
}

void EITstar::setMaxNumberOfGoals(unsigned int goals) {
  if (goals < 1 || goals > 1000) {
    throw InputError("eitstar: set_max_num_goals: must be in 1..1000, got " +
                     std::to_string(goals));
  }
  maxGoals_ = goals;
}

void EITstar::setInitialSparseLevel(int level) {
  if (level < 1) {
    throw InputError("eitstar: initial sparse level: must be >= 1, got " + std::to_string(level));
  }
  initialSparse_ = level;
}

void EITstar::setSuboptimalityFactor(double epsilon) {
  if (!(epsilon >= 1.0)) {
    throw InputError("eitstar: suboptimality factor: must be >= 1 (or infinity), got " +
                     number(epsilon));
  }
  initialEpsilon_ = epsilon;
}

void EITstar::setup() {
  ob::Planner::setup();
  if (!pdef_) return;
  // A problem EIT* cannot handle fails here with OMPL_ERROR; solve() then returns a status.
  setup_ = false;
  if (!pdef_->getGoal() || !pdef_->getGoal()->hasType(ob::GOAL_SAMPLEABLE_REGION)) {
    OMPL_ERROR("%s: the goal must be a GoalSampleableRegion", getName().c_str());
    return;
  }
  opt_ = plannableObjective(*this);
  if (!opt_) return;
  // The graph makes its informed sampler, bounded: each call gives up after at most 100 draws
  // (EIT_SPEC Sec. 5, #1195); one it cannot make refuses the problem.
  if (!rgg_) {
    try {
      rgg_ = std::make_unique<RandomGeometricGraph>(si_, opt_, pdef_, true);
    } catch (const std::exception& error) {
      OMPL_ERROR("%s: %s", getName().c_str(), error.what());
      return;
    }
  }
  rgg_->setRewireFactor(rewireFactor_);
  rgg_->setUseKNearest(useKNearest_);
  checks_ = std::make_unique<MotionChecks>(si_, MotionChecks::statesPerEdgeOf(si_, 200));
  rgg_->setChecks(checks_.get());
  if (!graph_) graph_ = std::make_unique<Graph>(*this);
  if (!search_) createSearch();
  setup_ = true;
}

void EITstar::createSearch() {
  eitstar::SearchOptions options;
  options.initialSparseLevel = initialSparse_;
  options.initialEpsilon = initialEpsilon_;
  search_ = std::make_unique<eitstar::EffortSearch>(*graph_, options);
  search_->setSolutionCallback(
      [this](double cost, const std::vector<VertexId>& path) { recordImprovement(cost, path); });
  search_->setEvents(events_);
  started_ = false;
}

void EITstar::clear() {
  ob::Planner::clear();
  if (rgg_) rgg_->clear();
  vertices_.clear();
  starts_.clear();
  goals_.clear();
  for (ob::State* s : bestPath_) si_->freeState(s);
  bestPath_.clear();
  search_.reset();
  started_ = false;
  prunedAt_ = minStartGoal_ = kInfinity;
  iterations_ = batches_ = 0;
}

VertexId EITstar::addRoot(ob::State* state, bool start, bool goal) {
  const VertexId id = rgg_->addRoot(state);
  vertices_.resize(rgg_->vertexCount());
  vertices_[id] = {start, goal};
  if (start) starts_.push_back(id);
  if (goal) goals_.push_back(id);
  recordVertex(id);
  return id;
}

void EITstar::recordVertex(VertexId v) {
  if (!events_) return;
  std::vector<double> values;
  si_->getStateSpace()->copyToReals(values, rgg_->state(v));
  events_->vertexAdded(v, values);
}

void EITstar::setEvents(PlannerEvents* events) {
  events_ = events;
  if (search_) search_->setEvents(events);
}

bool EITstar::addStartsAndGoals(const ob::PlannerTerminationCondition& ptc) {
  bool added = false;
  while (const ob::State* s = pis_.nextStart()) {
    addRoot(si_->cloneState(s), true, false);
    added = true;
  }
  // The first goal waits under the solve's condition (EIT_SPEC Sec. 5, #994); more come only
  // when they are ready.
  while (goals_.size() < maxGoals_ && pis_.haveMoreGoalStates()) {
    const ob::State* g = goals_.empty() ? pis_.nextGoal(ptc) : pis_.nextGoal();
    if (g == nullptr) break;
    addRoot(si_->cloneState(g), false, true);
    added = true;
  }
  if (goals_.empty() && !ptc()) {
    if (const ob::State* g = pis_.nextGoal(ptc)) {
      addRoot(si_->cloneState(g), false, true);
      added = true;
    }
  }
  if (added) {
    minStartGoal_ = kInfinity;
    for (VertexId s : starts_) {
      for (VertexId g : goals_) {
        minStartGoal_ = std::min(minStartGoal_,
                                 opt_->motionCostHeuristic(rgg_->state(s), rgg_->state(g)).value());
      }
    }
  }
  return added;
}

bool EITstar::continueSolving(const ob::PlannerTerminationCondition& ptc) const {
  const double best = bestCost();
  if (ptc() || opt_->isSatisfied(ob::Cost(best))) return false;
  // Nothing can beat an incumbent that costs the least possible start-goal cost.
  return !(minStartGoal_ >= best && !pis_.haveMoreStartStates() && !pis_.haveMoreGoalStates());
}

ob::PlannerStatus EITstar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  if (!setup_ || !graph_ || !rgg_) {
    const bool sampleable =
        pdef_->getGoal() && pdef_->getGoal()->hasType(ob::GOAL_SAMPLEABLE_REGION);
    return sampleable ? ob::PlannerStatus::ABORT : ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (!search_) createSearch();  // after clear()
  addStartsAndGoals(ptc);
  if (starts_.empty()) return ob::PlannerStatus::INVALID_START;
  if (goals_.empty()) return ob::PlannerStatus::INVALID_GOAL;
  if (!started_) {
    // Before any sampling: the complete graph of starts and goals.
    started_ = true;
    rgg_->useCompleteGraph();
    if (events_) events_->batchStarted(0, bestCost(), rgg_->radius(), rgg_->k());
    search_->startBatch();
  }
  while (continueSolving(ptc)) {
    ++iterations_;
    if (search_->iterate() != eitstar::EffortSearch::Step::NeedsBatch) continue;
    if (maxBatches_ != 0 && batches_ >= maxBatches_) break;
    if (!improveApproximation(ptc)) break;
  }
  return finish();
}

bool EITstar::improveApproximation(const ob::PlannerTerminationCondition& ptc) {
  if (rgg_->pendingCount() == 0) {
    pruneGraph();
    addStartsAndGoals(ob::plannerAlwaysTerminatingCondition());
  }
  // m informed samples (at most 10 m draws per batch; the condition is checked before every
  // draw). Samples drawn when the condition fires carry over to the next solve(). With an
  // incumbent, a sample must be able to beat it through some start and goal.
  const double best = bestCost();
  const auto admit = [&](const ob::State* state) {
    if (!std::isfinite(best)) return true;
    double hs = kInfinity, hg = kInfinity;
    for (VertexId s : starts_) {
      hs = std::min(hs, opt_->motionCostHeuristic(rgg_->state(s), state).value());
    }
    for (VertexId g : goals_) {
      hg = std::min(hg, opt_->motionCostHeuristic(state, rgg_->state(g)).value());
    }
    return !(hs + hg > best);
  };
  if (!rgg_->sampleBatch(batchSize_, best, ptc, admit)) return false;
  commitBatch();
  return true;
}

void EITstar::pruneGraph() {
  const double best = bestCost();
  if (!prune_ || !std::isfinite(best) || !(best < prunedAt_)) return;
  prunedAt_ = best;
  const std::vector<VertexId> removed = search_->prune();
  rgg_->remove(removed);
  if (events_) {
    for (VertexId v : removed) events_->vertexPruned(v);
  }
}

void EITstar::commitBatch() {
  // The radius from the informed measure and n = states kept after pruning plus the batch; k
  // from n; k-nearest sets symmetrised (EIT_SPEC Sec. 3.4 item 6), so the reverse search runs
  // on the forward graph's exact transpose.
  const std::vector<VertexId> added = rgg_->commitBatch(bestCost());
  vertices_.resize(rgg_->vertexCount());
  const auto& goal = pdef_->getGoal();
  for (VertexId v : added) {
    // A sample that satisfies the goal becomes a goal (not limited by set_max_num_goals).
    if (goal->isSatisfied(rgg_->state(v))) {
      vertices_[v].goal = true;
      goals_.push_back(v);
    }
  }
  ++batches_;
  if (events_) {
    events_->batchStarted(batches_, bestCost(),
                          useKNearest_ ? std::numeric_limits<double>::quiet_NaN() : rgg_->radius(),
                          useKNearest_ ? rgg_->k() : 0);
    for (VertexId v : added) recordVertex(v);
  }
  search_->startBatch();
}

void EITstar::recordImprovement(double cost, const std::vector<VertexId>& path) {
  std::vector<const ob::State*> states;
  for (VertexId v : path) states.push_back(rgg_->state(v));
  registerSolution(*this, opt_, states, cost, bestPath_);
}

ob::PlannerStatus EITstar::finish() {
  const double best = bestCost();
  if (std::isfinite(best)) {
    // Re-register the incumbent when the problem definition lost it (clearSolutionPaths).
    if (!pdef_->hasExactSolution()) recordImprovement(best, search_->bestPath());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (!trackApproximate_) return ob::PlannerStatus::TIMEOUT;
  // The tree vertex closest to a goal by h_g (EIT_SPEC Sec. 3.4 item 8: no true costs).
  VertexId closest = kNoVertex;
  double gap = kInfinity;
  for (VertexId v = 0; v < rgg_->vertexCount(); ++v) {
    if (rgg_->state(v) == nullptr || v >= search_->vertexCount() ||
        !std::isfinite(search_->costToCome(v))) {
      continue;
    }
    const double h = search_->costToGoals(v);
    if (h < gap) {
      gap = h;
      closest = v;
    }
  }
  if (closest == kNoVertex) return ob::PlannerStatus::TIMEOUT;
  auto geometric = std::make_shared<ompl::geometric::PathGeometric>(si_);
  for (VertexId x : pathFromRoot(closest, [this](VertexId v) { return search_->forwardParent(v); }))
    geometric->append(rgg_->state(x));
  ob::PlannerSolution solution(geometric);
  solution.setPlannerName(getName());
  solution.setApproximate(gap);
  pdef_->addSolutionPath(solution);
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

std::size_t EITstar::vertexCount() const {
  return rgg_ ? rgg_->vertexCount() : 0;
}

const ob::State* EITstar::vertexState(std::size_t i) const {
  return rgg_->state(static_cast<VertexId>(i));
}

double EITstar::lastRadius() const {
  return rgg_ ? rgg_->radius() : kInfinity;
}

unsigned int EITstar::lastK() const {
  return rgg_ ? rgg_->k() : 0;
}

std::vector<VertexId> EITstar::neighboursOf(std::size_t i) const {
  return rgg_->neighbours(static_cast<VertexId>(i));
}

void EITstar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  for (VertexId v = 0; rgg_ && v < rgg_->vertexCount(); ++v) {
    const ob::State* s = rgg_->state(v);
    if (s == nullptr) continue;
    if (vertices_[v].start) {
      data.addStartVertex(ob::PlannerDataVertex(s));
    } else if (vertices_[v].goal) {
      data.addGoalVertex(ob::PlannerDataVertex(s));
    } else {
      data.addVertex(ob::PlannerDataVertex(s));
    }
  }
  if (!search_) return;
  // Only validated directed edges: the forward tree.
  for (VertexId v = 0; v < search_->vertexCount(); ++v) {
    const VertexId parent = rgg_->state(v) != nullptr ? search_->forwardParent(v) : kNoVertex;
    if (parent == kNoVertex) continue;
    data.addEdge(ob::PlannerDataVertex(rgg_->state(parent)), ob::PlannerDataVertex(rgg_->state(v)));
  }
}

}  // namespace btit::planners
