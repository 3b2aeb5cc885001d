#include "algorithms/planners/EITstar.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "algorithms/kinodynamic/KinodynamicObjective.h"
#include "algorithms/planners/PlannerCommon.h"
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

// The random geometric graph of the current batch, seen by the searches. Costs are cached per
// ordered pair of vertex ids (ids are never reused); neighbour sets per vertex and graph tag.
class EITstar::Graph : public eitstar::EffortGraph {
 public:
  explicit Graph(EITstar& planner) : planner_(planner) {}

  std::size_t vertexCount() const override { return planner_.vertices_.size(); }
  const std::vector<VertexId>& starts() const override { return planner_.starts_; }
  const std::vector<VertexId>& goals() const override { return planner_.goals_; }

  const std::vector<VertexId>& neighbours(VertexId v) override {
    const std::size_t count = planner_.vertices_.size();
    if (near_.size() < count) near_.resize(count);
    Near& entry = near_[v];
    if (entry.tag == tag_) return entry.ids;
    if (complete_) {
      // Before the first batch: every pair of starts and goals (the direct edge is tried first).
      entry.ids.clear();
      for (VertexId y = 0; y < count; ++y) {
        if (y != v && planner_.vertices_[y].state != nullptr) entry.ids.push_back(y);
      }
      entry.radius = kInfinity;
    } else if (entry.tag != 0 && entry.radius >= planner_.radius_) {
      // The set of an earlier graph with a radius at least as large holds every old neighbour
      // within the new radius; the rest can only be vertices added since. Same set as a query
      // (r-disc is symmetric by itself), for a few distance evaluations.
      const auto within = [&](VertexId y) {
        return planner_.vertices_[y].state != nullptr &&
               planner_.si_->distance(state(v), state(y)) <= planner_.radius_;
      };
      entry.ids.erase(std::remove_if(entry.ids.begin(), entry.ids.end(),
                                     [&](VertexId y) { return !within(y); }),
                      entry.ids.end());
      for (auto y = static_cast<VertexId>(entry.limit); y < count; ++y) {
        if (y != v && within(y)) entry.ids.push_back(y);
      }
      entry.radius = planner_.radius_;
    } else {
      ++planner_.nearestCalls_;
      planner_.nearest_->nearestR(v, planner_.radius_, entry.ids);
      entry.ids.erase(std::remove(entry.ids.begin(), entry.ids.end(), v), entry.ids.end());
      entry.radius = planner_.radius_;
    }
    entry.tag = tag_;
    entry.limit = count;
    return entry.ids;
  }

  // A new graph: complete (starts and goals only) or the batch's r-disc / k-nearest RGG.
  void newTag(bool complete) {
    ++tag_;
    complete_ = complete;
    if (complete || !planner_.useKNearest_) return;
    // k-nearest is not symmetric: y is a neighbour of x when either is among the other's k
    // nearest (EIT_SPEC Sec. 3.4 item 6), so the reverse search runs on the forward graph's
    // exact transpose.
    near_.assign(planner_.vertices_.size(), {});
    std::vector<VertexId> found;
    for (VertexId v = 0; v < planner_.vertices_.size(); ++v) {
      near_[v].tag = tag_;
      near_[v].radius = -1.0;  // never reused as an r-disc set
      if (planner_.vertices_[v].state == nullptr) continue;
      ++planner_.nearestCalls_;
      planner_.nearest_->nearestK(v, planner_.k_ + 1, found);
      for (VertexId y : found) {
        if (y == v) continue;
        near_[v].ids.push_back(y);
        near_[y].ids.push_back(v);
      }
    }
    for (Near& entry : near_) {
      std::sort(entry.ids.begin(), entry.ids.end());
      entry.ids.erase(std::unique(entry.ids.begin(), entry.ids.end()), entry.ids.end());
    }
  }

  double heuristicCost(VertexId a, VertexId b) override {
    Costs& costs = costsOf(a, b);
    if (std::isnan(costs.heuristic)) {
      ++planner_.steeringEvaluations_;
      costs.heuristic = planner_.opt_->motionCostHeuristic(state(a), state(b)).value();
    }
    return costs.heuristic;
  }

  double estimatedCost(VertexId a, VertexId b) override {
    return planner_.estimate_ ? planner_.estimate_(state(a), state(b)) : heuristicCost(a, b);
  }

  double trueCost(VertexId a, VertexId b) override {
    // The kinodynamic objective in Steering mode: h^ is c* itself, one solve serves both.
    if (planner_.heuristicIsCost_) return heuristicCost(a, b);
    Costs& costs = costsOf(a, b);
    if (std::isnan(costs.cost)) {
      ++planner_.steeringEvaluations_;
      costs.cost = planner_.opt_->motionCost(state(a), state(b)).value();
    }
    return costs.cost;
  }

  int fullChecks(VertexId a, VertexId b) override {
    return planner_.checks_->statesPerEdge(state(a), state(b));
  }

  int check(VertexId a, VertexId b, int begin, int end) override {
    return planner_.checks_->check(state(a), state(b), begin, end);
  }

  void clear() {
    near_.clear();
    costs_.clear();
    tag_ = 1;
  }

 private:
  struct Near {
    std::uint64_t tag = 0;   // graph the set belongs to (0: none yet)
    double radius = -1.0;    // its r-disc radius (infinity: complete graph; < 0: k-nearest)
    std::size_t limit = 0;   // vertex ids below this existed when it was computed
    std::vector<VertexId> ids;
  };
  struct Costs {
    double heuristic = std::numeric_limits<double>::quiet_NaN();
    double cost = std::numeric_limits<double>::quiet_NaN();
  };

  const ob::State* state(VertexId v) const { return planner_.vertices_[v].state; }
  Costs& costsOf(VertexId a, VertexId b) { return costs_[eitstar::pairKey(a, b)]; }

  EITstar& planner_;
  std::uint64_t tag_ = 1;
  bool complete_ = true;
  std::vector<Near> near_;
  std::unordered_map<std::uint64_t, Costs> costs_;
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
  declareParam<double>("rewire_factor", this, &EITstar::setRewireFactor,
                       &EITstar::getRewireFactor, "1.0:0.01:3.0");
  declareParam<bool>("use_k_nearest", this, &EITstar::setUseKNearest, &EITstar::getUseKNearest,
                     "0,1");
  declareParam<bool>("use_graph_pruning", this, &EITstar::setUseGraphPruning,
                     &EITstar::getUseGraphPruning, "0,1");
  declareParam<bool>("find_approximate_solutions", this, &EITstar::setTrackApproximateSolutions,
                     &EITstar::getTrackApproximateSolutions, "0,1");
  declareParam<unsigned int>("set_max_num_goals", this, &EITstar::setMaxNumberOfGoals,
                             &EITstar::getMaxNumberOfGoals, "1:1:1000");
  declareParam<unsigned int>("max_batches", this, &EITstar::setMaxBatches,
                             &EITstar::getMaxBatches, "0:1:1000000");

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
  addPlannerProgressProperty("samples INTEGER", count(samples_));
  addPlannerProgressProperty("state collision checks INTEGER", count(stateChecks_));
  addPlannerProgressProperty("edge collision checks INTEGER", [this] {
    return std::to_string(search_ ? search_->counters().edgesWhitelisted : 0);
  });
  addPlannerProgressProperty("motion state checks INTEGER", [this] {
    return std::to_string(search_ ? search_->counters().stateChecks : 0);
  });
  addPlannerProgressProperty("reverse search restarts INTEGER", [this] {
    return std::to_string(search_ ? search_->restarts().size() : 0);
  });
  addPlannerProgressProperty("nearest neighbour calls INTEGER", count(nearestCalls_));
  addPlannerProgressProperty("steering evaluations INTEGER", count(steeringEvaluations_));
}

EITstar::~EITstar() { clear(); }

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
  const auto* kinodynamic =
      dynamic_cast<const algorithms::kinodynamic::KinodynamicObjective*>(opt_.get());
  heuristicIsCost_ = kinodynamic != nullptr &&
                     kinodynamic->heuristicMode() == algorithms::kinodynamic::HeuristicMode::Steering;
  // A bounded sampler: each call gives up after at most 100 draws (EIT_SPEC Sec. 5, #1195).
  sampler_ = informedSamplerOf(*this, opt_, 100u);
  if (!sampler_) return;
  nearest_ = std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<VertexId>>();
  nearest_->setDistanceFunction([this](const VertexId& a, const VertexId& b) {
    return si_->distance(vertices_[a].state, vertices_[b].state);
  });
  for (VertexId v = 0; v < vertices_.size(); ++v) {
    if (vertices_[v].state != nullptr) nearest_->add(v);
  }
  checks_ = std::make_unique<MotionChecks>(si_, MotionChecks::statesPerEdgeOf(si_, 200));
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
  started_ = false;
}

void EITstar::clear() {
  ob::Planner::clear();
  for (Vertex& v : vertices_) {
    if (v.state != nullptr) si_->freeState(v.state);
  }
  vertices_.clear();
  starts_.clear();
  goals_.clear();
  for (ob::State* s : pending_) si_->freeState(s);
  pending_.clear();
  for (ob::State* s : bestPath_) si_->freeState(s);
  bestPath_.clear();
  if (nearest_) nearest_->clear();
  if (graph_) graph_->clear();
  search_.reset();
  started_ = false;
  prunedAt_ = radius_ = minStartGoal_ = kInfinity;
  k_ = 0;
  iterations_ = batches_ = samples_ = stateChecks_ = nearestCalls_ = steeringEvaluations_ = 0;
}

VertexId EITstar::addVertex(ob::State* state, bool start, bool goal) {
  const auto id = static_cast<VertexId>(vertices_.size());
  vertices_.push_back({state, start, goal});
  if (start) starts_.push_back(id);
  if (goal) goals_.push_back(id);
  nearest_->add(id);
  return id;
}

bool EITstar::addStartsAndGoals(const ob::PlannerTerminationCondition& ptc) {
  bool added = false;
  while (const ob::State* s = pis_.nextStart()) {
    addVertex(si_->cloneState(s), true, false);
    added = true;
  }
  // The first goal waits under the solve's condition (EIT_SPEC Sec. 5, #994); more come only
  // when they are ready.
  while (goals_.size() < maxGoals_ && pis_.haveMoreGoalStates()) {
    const ob::State* g = goals_.empty() ? pis_.nextGoal(ptc) : pis_.nextGoal();
    if (g == nullptr) break;
    addVertex(si_->cloneState(g), false, true);
    added = true;
  }
  if (goals_.empty() && !ptc()) {
    if (const ob::State* g = pis_.nextGoal(ptc)) {
      addVertex(si_->cloneState(g), false, true);
      added = true;
    }
  }
  if (added) {
    minStartGoal_ = kInfinity;
    for (VertexId s : starts_) {
      for (VertexId g : goals_) {
        minStartGoal_ = std::min(
            minStartGoal_, opt_->motionCostHeuristic(vertices_[s].state, vertices_[g].state).value());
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
  if (!setup_ || !graph_) {
    const bool sampleable = pdef_->getGoal()->hasType(ob::GOAL_SAMPLEABLE_REGION);
    return sampleable ? ob::PlannerStatus::ABORT : ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (!search_) createSearch();  // after clear()
  addStartsAndGoals(ptc);
  if (starts_.empty()) return ob::PlannerStatus::INVALID_START;
  if (goals_.empty()) return ob::PlannerStatus::INVALID_GOAL;
  if (!started_) {
    // Before any sampling: the complete graph of starts and goals.
    started_ = true;
    radius_ = kInfinity;
    k_ = static_cast<unsigned int>(vertices_.size());
    graph_->newTag(/*complete=*/true);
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
  if (pending_.empty()) {
    pruneGraph();
    addStartsAndGoals(ob::plannerAlwaysTerminatingCondition());
  }
  // m informed samples, each draw bounded (the sampler gives up after 100 tries), at most 10 m
  // draws per batch; the condition is checked before every draw. Samples drawn when the
  // condition fires carry over to the next solve().
  const double best = bestCost();
  ob::State* state = si_->allocState();
  for (unsigned int attempt = 0; pending_.size() < batchSize_ && attempt < 10 * batchSize_;
       ++attempt) {
    if (ptc()) {
      si_->freeState(state);
      return false;
    }
    if (!sampler_->sampleUniform(state, ob::Cost(best))) continue;
    ++stateChecks_;
    if (!si_->isValid(state)) continue;
    if (std::isfinite(best)) {
      double hs = kInfinity, hg = kInfinity;
      for (VertexId s : starts_) {
        hs = std::min(hs, opt_->motionCostHeuristic(vertices_[s].state, state).value());
      }
      for (VertexId g : goals_) {
        hg = std::min(hg, opt_->motionCostHeuristic(state, vertices_[g].state).value());
      }
      if (hs + hg > best) continue;
    }
    pending_.push_back(si_->cloneState(state));
  }
  si_->freeState(state);
  commitBatch();
  return true;
}

void EITstar::pruneGraph() {
  const double best = bestCost();
  if (!prune_ || !std::isfinite(best) || !(best < prunedAt_)) return;
  prunedAt_ = best;
  const std::vector<VertexId> removed = search_->prune();
  if (removed.empty()) return;
  for (VertexId v : removed) {
    si_->freeState(vertices_[v].state);
    vertices_[v].state = nullptr;
  }
  nearest_->clear();
  std::vector<VertexId> alive;
  for (VertexId v = 0; v < vertices_.size(); ++v) {
    if (vertices_[v].state != nullptr) alive.push_back(v);
  }
  nearest_->add(alive);
}

void EITstar::commitBatch() {
  const auto& goal = pdef_->getGoal();
  for (ob::State* s : pending_) {
    // A sample that satisfies the goal becomes a goal (not limited by set_max_num_goals).
    addVertex(s, false, goal->isSatisfied(s));
    ++samples_;
  }
  pending_.clear();
  ++batches_;
  // n = states kept after pruning plus the batch.
  const double n = static_cast<double>(nearest_->size());
  const double best = bestCost();
  double measure = si_->getSpaceMeasure();
  if (std::isfinite(best) && sampler_->hasInformedMeasure()) {
    measure = std::min(measure, sampler_->getInformedMeasure(ob::Cost(best)));
  }
  radius_ = rdiscRadius(rewireFactor_, si_->getStateDimension(), measure, n);
  // The constant e + e/d stays a float (EIT_SPEC Sec. 5: upstream truncates it).
  k_ = kNearest(rewireFactor_, si_->getStateDimension(), n);
  graph_->newTag(/*complete=*/false);
  search_->startBatch();
}

void EITstar::recordImprovement(double cost, const std::vector<VertexId>& path) {
  std::vector<const ob::State*> states;
  for (VertexId v : path) states.push_back(vertices_[v].state);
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
  for (VertexId v = 0; v < vertices_.size(); ++v) {
    if (vertices_[v].state == nullptr || v >= search_->vertexCount() ||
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
  std::vector<VertexId> path;
  for (VertexId x = closest; x != kNoVertex; x = search_->forwardParent(x)) path.push_back(x);
  auto geometric = std::make_shared<ompl::geometric::PathGeometric>(si_);
  for (auto it = path.rbegin(); it != path.rend(); ++it) geometric->append(vertices_[*it].state);
  ob::PlannerSolution solution(geometric);
  solution.setPlannerName(getName());
  solution.setApproximate(gap);
  pdef_->addSolutionPath(solution);
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

std::vector<VertexId> EITstar::neighboursOf(std::size_t i) const {
  return graph_->neighbours(static_cast<VertexId>(i));
}

void EITstar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  for (const Vertex& v : vertices_) {
    if (v.state == nullptr) continue;
    if (v.start) {
      data.addStartVertex(ob::PlannerDataVertex(v.state));
    } else if (v.goal) {
      data.addGoalVertex(ob::PlannerDataVertex(v.state));
    } else {
      data.addVertex(ob::PlannerDataVertex(v.state));
    }
  }
  if (!search_) return;
  // Only validated directed edges: the forward tree.
  for (VertexId v = 0; v < search_->vertexCount(); ++v) {
    const VertexId parent = vertices_[v].state != nullptr ? search_->forwardParent(v) : kNoVertex;
    if (parent == kNoVertex) continue;
    data.addEdge(ob::PlannerDataVertex(vertices_[parent].state),
                 ob::PlannerDataVertex(vertices_[v].state));
  }
}

}  // namespace btit::planners
