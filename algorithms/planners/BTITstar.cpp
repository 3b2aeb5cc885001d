#include "algorithms/planners/BTITstar.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "algorithms/btitstar/BidirectionalSearch.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/planners/MotionChecks.h"
#include "algorithms/planners/PlannerCommon.h"
#include "common/Error.h"

namespace btit::planners {

namespace ob = ompl::base;
using btitstar::Arc;
using btitstar::Direction;
using btitstar::VertexId;

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

struct PairHash {
  std::size_t operator()(const std::pair<const ob::State*, const ob::State*>& key) const {
    const auto a = reinterpret_cast<std::uintptr_t>(key.first);
    const auto b = reinterpret_cast<std::uintptr_t>(key.second);
    return std::hash<std::uintptr_t>()(a * 0x9E3779B97F4A7C15ULL ^ b);
  }
};

}  // namespace

// The random geometric graph of the current batch, seen by the search. Edge costs and
// validity are cached per directed edge (keyed by the two states, which live until pruning);
// neighbour sets are cached per vertex for the batch.
class BTITstar::Graph : public btitstar::SearchGraph {
 public:
  explicit Graph(BTITstar& planner) : planner_(planner) {}

  VertexId root(Direction d) const override { return d == Direction::Forward ? 0 : 1; }
  std::size_t vertexCount() const override { return planner_.vertices_.size(); }
  double heuristic(Direction d, VertexId v) const override {
    const Vertex& vertex = planner_.vertices_[v];
    return d == Direction::Forward ? vertex.costToGoal : vertex.costFromStart;
  }

  void neighbours(Direction d, VertexId v, std::vector<Arc>& out) override {
    out.clear();
    const std::vector<VertexId>& near = near_[v].computed ? near_[v].ids : computeNear(v);
    for (VertexId y : near) {
      const bool forward = d == Direction::Forward;
      out.push_back({y, cost(forward ? v : y, forward ? y : v)});
    }
    // Most promising successor first (smallest c + h): the search checks the edges it would
    // improve in generation order, so a direct edge to the other root (h = 0, and by the
    // triangle inequality no detour is cheaper) is validated first instead of after every
    // other neighbour, which matters for first-intersection stops and in 10D, where the
    // r-disc neighbourhood holds most samples.
    std::sort(out.begin(), out.end(), [&](const Arc& a, const Arc& b) {
      return a.cost + heuristic(d, a.target) < b.cost + heuristic(d, b.target);
    });
  }

  bool isValid(Direction d, VertexId v, VertexId y) override {
    const bool forward = d == Direction::Forward;
    const ob::State* from = planner_.vertices_[forward ? v : y].state;
    const ob::State* to = planner_.vertices_[forward ? y : v].state;
    const auto key = std::make_pair(from, to);
    const auto found = validity_.find(key);
    if (found != validity_.end()) return found->second;
    ++planner_.collisionChecks_;
    // collision_states with btit's validator; the space's resolution otherwise (MotionChecks).
    const int states = planner_.checks_->statesPerEdge(from, to);
    const bool valid = planner_.checks_->check(from, to, 0, states) == states;
    validity_.emplace(key, valid);
    return valid;
  }

  // A new batch: neighbour sets change with n and the radius.
  void startBatch(double radius, unsigned int k) {
    radius_ = radius;
    k_ = k;
    near_.assign(planner_.vertices_.size(), {});
  }

  // Drops cached edges that touch a state about to be freed.
  void forget(std::vector<const ob::State*> removed) {
    std::sort(removed.begin(), removed.end());
    const auto gone = [&](const ob::State* s) {
      return std::binary_search(removed.begin(), removed.end(), s);
    };
    for (auto it = costs_.begin(); it != costs_.end();) {
      it = gone(it->first.first) || gone(it->first.second) ? costs_.erase(it) : std::next(it);
    }
    for (auto it = validity_.begin(); it != validity_.end();) {
      it = gone(it->first.first) || gone(it->first.second) ? validity_.erase(it) : std::next(it);
    }
  }

  void clear() {
    costs_.clear();
    validity_.clear();
    near_.clear();
  }

 private:
  struct Near {
    bool computed = false;
    std::vector<VertexId> ids;
  };

  double cost(VertexId from, VertexId to) {
    const ob::State* a = planner_.vertices_[from].state;
    const ob::State* b = planner_.vertices_[to].state;
    const auto key = std::make_pair(a, b);
    const auto found = costs_.find(key);
    if (found != costs_.end()) return found->second;
    ++planner_.steeringEvaluations_;
    const double value = planner_.opt_->motionCost(a, b).value();
    costs_.emplace(key, value);
    return value;
  }

  const std::vector<VertexId>& computeNear(VertexId v) {
    std::vector<VertexId> found;
    if (planner_.useKNearest_) {
      planner_.nearest_->nearestK(v, k_ + 1, found);
    } else {
      planner_.nearest_->nearestR(v, radius_, found);
    }
    Near& entry = near_[v];
    entry.computed = true;
    entry.ids.clear();
    for (VertexId y : found) {
      if (y != v) entry.ids.push_back(y);
    }
    return entry.ids;
  }

  BTITstar& planner_;
  double radius_ = 0.0;
  unsigned int k_ = 0;
  std::vector<Near> near_;
  std::unordered_map<std::pair<const ob::State*, const ob::State*>, double, PairHash> costs_;
  std::unordered_map<std::pair<const ob::State*, const ob::State*>, bool, PairHash> validity_;
};

BTITstar::BTITstar(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "BTITstar"),
      bestCost_(std::numeric_limits<double>::infinity()),
      prunedAt_(std::numeric_limits<double>::infinity()) {
  specs_.optimizingPaths = true;
  specs_.directed = true;
  specs_.approximateSolutions = false;
  specs_.recognizedGoal = ob::GOAL_STATE;
  specs_.canReportIntermediateSolutions = true;

  declareParam<std::string>("termination", this, &BTITstar::setTermination,
                            &BTITstar::getTermination);
  declareParam<std::string>("heuristic_update", this, &BTITstar::setHeuristicUpdate,
                            &BTITstar::getHeuristicUpdate);
  declareParam<std::string>("sampling", this, &BTITstar::setSampling, &BTITstar::getSampling);
  declareParam<std::string>("connection", this, &BTITstar::setConnection,
                            &BTITstar::getConnection);
  declareParam<unsigned int>("samples_per_batch", this, &BTITstar::setSamplesPerBatch,
                             &BTITstar::getSamplesPerBatch, "1:1:1000000");
  declareParam<double>("rewire_factor", this, &BTITstar::setRewireFactor,
                       &BTITstar::getRewireFactor, "1.0:0.01:3.0");
  declareParam<bool>("prune", this, &BTITstar::setPruning, &BTITstar::getPruning, "0,1");
  declareParam<unsigned int>("collision_states", this, &BTITstar::setCollisionStates,
                             &BTITstar::getCollisionStates, "1:1:100000");
  declareParam<unsigned int>("max_batches", this, &BTITstar::setMaxBatches,
                             &BTITstar::getMaxBatches, "0:1:1000000");

  const auto count = [](const std::uint64_t& value) {
    return [&value] { return std::to_string(value); };
  };
  addPlannerProgressProperty("best cost DOUBLE", [this] { return std::to_string(bestCost_); });
  addPlannerProgressProperty("iterations INTEGER", count(iterations_));
  addPlannerProgressProperty("batches INTEGER", count(batches_));
  addPlannerProgressProperty("samples INTEGER", count(samples_));
  addPlannerProgressProperty("vertex expansions INTEGER", count(expansions_));
  addPlannerProgressProperty("edges evaluated INTEGER", count(edgesEvaluated_));
  addPlannerProgressProperty("collision checks INTEGER", count(collisionChecks_));
  addPlannerProgressProperty("steering evaluations INTEGER", count(steeringEvaluations_));
  addPlannerProgressProperty("termination checks INTEGER", count(terminationChecks_));
}

BTITstar::~BTITstar() { clear(); }

void BTITstar::setTermination(const std::string& name) {
  const auto names = btitstar::terminationPolicyNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw InputError("btitstar: termination: unknown policy '" + name + "' (allowed: " +
                     joined(names) + ")");
  }
  termination_ = name;
}

void BTITstar::setHeuristicUpdate(const std::string& value) {
  if (value != "on" && value != "off") {
    throw InputError("btitstar: heuristic_update: must be 'on' or 'off', got '" + value + "'");
  }
  heuristicUpdate_ = value == "on";
}

void BTITstar::setSampling(const std::string& value) {
  if (value != "informed" && value != "uniform") {
    throw InputError("btitstar: sampling: must be 'informed' or 'uniform', got '" + value + "'");
  }
  informedSampling_ = value == "informed";
}

void BTITstar::setConnection(const std::string& value) {
  if (value != "r-disc" && value != "k-nearest") {
    throw InputError("btitstar: connection: must be 'r-disc' or 'k-nearest', got '" + value +
                     "'");
  }
  useKNearest_ = value == "k-nearest";
}

void BTITstar::setSamplesPerBatch(unsigned int samples) {
  if (samples == 0) throw InputError("btitstar: samples_per_batch: must be >= 1, got 0");
  samplesPerBatch_ = samples;
}

void BTITstar::setRewireFactor(double factor) {
  if (!(factor >= 1.0) || !std::isfinite(factor)) {
    throw InputError("btitstar: rewire_factor: must be a finite number >= 1, got " +
                     std::to_string(factor));
  }
  rewireFactor_ = factor;
}

void BTITstar::setCollisionStates(unsigned int states) {
  if (states == 0) {
    throw InputError("btitstar: collision_states: must be >= 1 (states checked per edge), got 0");
  }
  collisionStates_ = states;
  // Edges checked at another resolution are not the same checks: start the caches afresh.
  if (checks_) {
    checks_ = std::make_unique<MotionChecks>(si_, static_cast<int>(collisionStates_));
    if (graph_) graph_->clear();
  }
}

void BTITstar::setup() {
  ob::Planner::setup();
  if (!pdef_) return;
  // A problem BTIT* cannot handle fails here with OMPL_ERROR; solve() then returns a status.
  setup_ = false;
  if (pdef_->getStartStateCount() != 1 || !pdef_->getGoal() ||
      !pdef_->getGoal()->hasType(ob::GOAL_STATE)) {
    OMPL_ERROR("%s: needs exactly one start state and a GoalState goal", getName().c_str());
    return;
  }
  opt_ = plannableObjective(*this);
  if (!opt_) return;
  nearest_ = std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<VertexId>>();
  nearest_->setDistanceFunction([this](const VertexId& a, const VertexId& b) {
    return si_->distance(vertices_[a].state, vertices_[b].state);
  });
  informedSampler_.reset();
  if (informedSampling_) {
    informedSampler_ = informedSamplerOf(*this, opt_, 100u);
    if (!informedSampler_) {
      OMPL_ERROR("%s: no informed sampler (sampling=uniform plans without one)", getName().c_str());
      return;
    }
  }
  try {
    uniformSampler_ = si_->allocStateSampler();
  } catch (const std::exception& error) {
    OMPL_ERROR("%s: the state space gives no sampler: %s", getName().c_str(), error.what());
    return;
  }
  graph_ = std::make_unique<Graph>(*this);
  checks_ = std::make_unique<MotionChecks>(si_, static_cast<int>(collisionStates_));
  setup_ = true;
}

void BTITstar::clear() {
  ob::Planner::clear();
  for (Vertex& v : vertices_) si_->freeState(v.state);
  vertices_.clear();
  for (ob::State* s : bestPath_) si_->freeState(s);
  bestPath_.clear();
  if (nearest_) nearest_->clear();
  if (graph_) graph_->clear();
  bestCost_ = prunedAt_ = std::numeric_limits<double>::infinity();
  rootsSearched_ = false;
  iterations_ = batches_ = samples_ = expansions_ = edgesEvaluated_ = collisionChecks_ = 0;
  steeringEvaluations_ = terminationChecks_ = 0;
}

ob::PlannerStatus BTITstar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  if (!setup_) {
    const bool goalState = pdef_->getGoal()->hasType(ob::GOAL_STATE);
    return goalState ? ob::PlannerStatus::ABORT : ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (vertices_.empty()) {
    const ob::State* start = pdef_->getStartState(0);
    const ob::State* goal = pdef_->getGoal()->as<ob::GoalState>()->getState();
    // As OMPL's planners do (PlannerInputStates): the roots must be valid states in the bounds.
    if (!si_->satisfiesBounds(start) || !si_->isValid(start)) {
      OMPL_ERROR("%s: the start state is invalid or outside the bounds", getName().c_str());
      return ob::PlannerStatus::INVALID_START;
    }
    if (!si_->satisfiesBounds(goal) || !si_->isValid(goal)) {
      OMPL_ERROR("%s: the goal state is invalid or outside the bounds", getName().c_str());
      return ob::PlannerStatus::INVALID_GOAL;
    }
    for (const ob::State* s : {start, goal}) {
      Vertex v;
      v.state = si_->cloneState(s);
      vertices_.push_back(v);
    }
    for (Vertex& v : vertices_) {
      v.costToGoal = opt_->motionCostHeuristic(v.state, vertices_[1].state).value();
      v.costFromStart = opt_->motionCostHeuristic(vertices_[0].state, v.state).value();
    }
    nearest_->add(0u);
    nearest_->add(1u);
  }

  // Before the first batch, search the complete graph of the two roots: a valid direct
  // start-goal edge is found at once (BIT* finds it in its first iteration too), whatever the
  // radius of the first batch would be.
  if (!rootsSearched_) {
    rootsSearched_ = true;
    search(ptc, /*complete=*/true);
  }
  // As OMPL's optimizing planners: stop when the objective is satisfied, or when nothing can
  // beat the incumbent (it costs the heuristic start-goal cost).
  const auto improvable = [this] {
    return !opt_->isSatisfied(ob::Cost(bestCost_)) &&
           !(bestCost_ <= vertices_[0].costToGoal);
  };
  while (!ptc() && improvable() && (maxBatches_ == 0 || batches_ < maxBatches_)) {
    if (prune_ && bestCost_ < prunedAt_) prune();
    addBatch(ptc);
    if (ptc()) break;
    ++batches_;
    search(ptc, /*complete=*/false);
  }
  return std::isfinite(bestCost_) ? ob::PlannerStatus::EXACT_SOLUTION
                                  : ob::PlannerStatus::TIMEOUT;
}

void BTITstar::search(const ob::PlannerTerminationCondition& ptc, bool complete) {
  // Alg. 1 l. 7-13 on the current graph, from the incumbent: only cheaper paths are reported.
  lastRadius_ = complete ? std::numeric_limits<double>::infinity() : neighbourhoodRadius();
  lastK_ = complete ? static_cast<unsigned int>(vertices_.size()) : neighbourhoodK();
  graph_->startBatch(lastRadius_, lastK_);
  btitstar::SearchOptions options;
  options.termination = termination_;
  options.heuristicUpdate = heuristicUpdate_;
  options.initialIncumbent = bestCost_;
  options.abort = [&ptc] { return ptc(); };
  options.onImprovement = [this](double cost, const std::vector<VertexId>& path) {
    recordImprovement(cost, path);
  };
  btitstar::BidirectionalSearch search(*graph_, options);
  const btitstar::SearchResult result = search.run();
  iterations_ += result.totalExpansions();
  expansions_ += result.totalExpansions();
  edgesEvaluated_ += result.edgesEvaluated;
  terminationChecks_ += result.terminationChecks;
}

void BTITstar::recordImprovement(double cost, const std::vector<VertexId>& path) {
  if (!(cost < bestCost_)) return;
  bestCost_ = cost;
  std::vector<const ob::State*> states;
  for (VertexId v : path) states.push_back(vertices_[v].state);
  registerSolution(*this, opt_, states, cost, bestPath_);
}

void BTITstar::addBatch(const ob::PlannerTerminationCondition& ptc) {
  // Alg. 1 l. 5: m informed samples; each draw is bounded (the sampler gives up), so a batch
  // ends after at most 10 m draws even when the informed set is nearly empty.
  const ob::Cost maxCost(bestCost_);
  ob::State* state = si_->allocState();
  unsigned int added = 0;
  for (unsigned int attempt = 0; attempt < 10 * samplesPerBatch_ && added < samplesPerBatch_;
       ++attempt) {
    if ((attempt & 15u) == 0 && ptc()) break;
    bool drawn = true;
    if (informedSampling_ && informedSampler_) {
      drawn = informedSampler_->sampleUniform(state, maxCost);
    } else {
      uniformSampler_->sampleUniform(state);
    }
    if (!drawn || !si_->isValid(state)) continue;
    Vertex v;
    v.state = si_->cloneState(state);
    v.costToGoal = opt_->motionCostHeuristic(v.state, vertices_[1].state).value();
    v.costFromStart = opt_->motionCostHeuristic(vertices_[0].state, v.state).value();
    if (informedSampling_ && !(v.costFromStart + v.costToGoal < bestCost_)) {
      si_->freeState(v.state);
      continue;
    }
    vertices_.push_back(v);
    nearest_->add(static_cast<VertexId>(vertices_.size() - 1));
    ++added;
    ++samples_;
  }
  si_->freeState(state);
}

void BTITstar::prune() {
  // Alg. 1 Prune: samples whose admissible start-x-goal cost reaches the incumbent cannot
  // improve it. Ids are renumbered; cached edges keyed by surviving states stay valid.
  std::vector<Vertex> kept;
  std::vector<ob::State*> removed;
  kept.reserve(vertices_.size());
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Vertex& v = vertices_[i];
    if (i < 2 || v.costFromStart + v.costToGoal < bestCost_) {
      kept.push_back(v);
    } else {
      removed.push_back(v.state);
    }
  }
  graph_->forget(std::vector<const ob::State*>(removed.begin(), removed.end()));
  for (ob::State* s : removed) si_->freeState(s);
  vertices_ = std::move(kept);
  nearest_->clear();
  std::vector<VertexId> ids(vertices_.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<VertexId>(i);
  nearest_->add(ids);
  prunedAt_ = bestCost_;
}

double BTITstar::neighbourhoodRadius() const {
  // PRM*'s radius (Karaman and Frazzoli 2011), as OMPL's BIT* uses it:
  // r = eta 2 [(1 + 1/d) (lambda / zeta_d) (log n / n)]^(1/d), lambda the measure of the
  // informed set once there is an incumbent. The authors' code puts the factor 2 inside the
  // root (BTIT_REFERENCE.md), a radius 2^(1 - 1/d) times smaller (1.68x in 4D) than the one
  // that guarantees asymptotic optimality, and than BIT*'s in the same comparison.
  double measure = si_->getSpaceMeasure();
  if (informedSampling_ && informedSampler_ && std::isfinite(bestCost_)) {
    measure = std::min(measure, informedSampler_->getInformedMeasure(ob::Cost(bestCost_)));
  }
  return rdiscRadius(rewireFactor_, si_->getStateDimension(), measure, densityCount());
}

unsigned int BTITstar::neighbourhoodK() const {
  // k = ceil(eta (e + e / d) log n).
  return kNearest(rewireFactor_, si_->getStateDimension(), densityCount());
}

double BTITstar::densityCount() const {
  // The n that goes with the measure. Informed: the kept samples, all inside the informed set
  // whose measure is used. Uniform: every sample drawn so far (plus the two roots), pruned ones
  // included, because the measure is the whole space's: the kept samples are exactly the draws
  // of one uniform process that fall in the informed set, so counting only them would
  // understate the density and inflate the radius after each pruning.
  return informedSampling_ ? static_cast<double>(vertices_.size())
                           : static_cast<double>(samples_ + 2);
}

void BTITstar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    if (i == 0) {
      data.addStartVertex(ob::PlannerDataVertex(vertices_[i].state));
    } else if (i == 1) {
      data.addGoalVertex(ob::PlannerDataVertex(vertices_[i].state));
    } else {
      data.addVertex(ob::PlannerDataVertex(vertices_[i].state));
    }
  }
  for (std::size_t i = 0; i + 1 < bestPath_.size(); ++i) {
    data.addEdge(ob::PlannerDataVertex(bestPath_[i]), ob::PlannerDataVertex(bestPath_[i + 1]));
  }
}

}  // namespace btit::planners
