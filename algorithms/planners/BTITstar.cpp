#include "algorithms/planners/BTITstar.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <sstream>

#include "algorithms/btitstar/BidirectionalSearch.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/planners/GraphStrategies.h"
#include "algorithms/planners/MotionChecks.h"
#include "algorithms/planners/PlannerCommon.h"
#include "algorithms/planners/RandomGeometricGraph.h"
#include "algorithms/planners/SortedArcs.h"
#include "common/Error.h"
#include "common/Text.h"

namespace btit::planners {

namespace ob = ompl::base;
using btitstar::Arc;
using btitstar::Direction;
using btitstar::VertexId;

namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// The registered name of a strategy's mode.
template <typename Entry, typename Value>
std::string named(const Registry<Entry>& strategies, Value value) {
  for (const Entry& entry : strategies.entries()) {
    if (entry.value == value) return entry.name;
  }
  return "";
}

}  // namespace

// The search's view of the shared random geometric graph: BTIT*'s roots, its per-vertex
// heuristics (h_F = c*(x, goal), h_B = c*(start, x)), directed arcs whose costs (and known
// validity) are kept with each vertex's arc list, and full (non-sparse) edge checks recorded
// per ordered pair.
class BTITstar::Graph : public btitstar::SearchGraph {
 public:
  explicit Graph(BTITstar& planner) : planner_(planner) {}

  VertexId root(Direction d) const override { return d == Direction::Forward ? 0 : 1; }
  std::size_t vertexCount() const override { return planner_.rgg_->vertexCount(); }
  double heuristic(Direction d, VertexId v) const override {
    return d == Direction::Forward ? planner_.costToGoal_[v] : planner_.costFromStart_[v];
  }

  void neighbours(Direction d, VertexId v, std::vector<Arc>& out) override {
    // Cached per direction and vertex until the graph changes: a lazy search re-runs over the
    // same batch graph, and a persistent one re-walks its trees, asking for the same arcs.
    RandomGeometricGraph& rgg = *planner_.rgg_;
    std::vector<Cached>& cache = arcs_[btitstar::index(d)];
    if (cache.size() < rgg.vertexCount()) cache.resize(rgg.vertexCount());
    Cached& entry = cache[v];
    if (entry.version != rgg.version()) {
      const bool forward = d == Direction::Forward;
      // Most promising successor first (smallest c + h): the search checks the edges it would
      // improve in generation order, so a direct edge to the other root (h = 0, and by the
      // triangle inequality no detour is cheaper) is validated first instead of after every
      // other neighbour, which matters for first-intersection stops and in 10D, where the
      // r-disc neighbourhood holds most samples. After a batch the arcs still in the
      // neighbourhood keep their costs and places, and only the new ones are costed and
      // merged in (SortedArcs: rebuilding every list took about 40% of a 2 s run on lab_dir).
      // A cost is a steering solve, and a vertex may have a thousand neighbours before the
      // first solution: the condition is checked every few costs. When it fires the arcs so
      // far are returned but the entry stays stale: the search relaxes them, asks the same
      // condition before its next edge check or expansion, and stops; a later call adds the
      // missing arcs.
      const bool complete = sorter_.update(
          entry.arcs, rgg.neighbours(v), rgg.vertexCount(),
          [&](VertexId y) { return rgg.edgeCost(forward ? v : y, forward ? y : v); },
          [&](const KnownArc& arc) { return arc.cost + heuristic(d, arc.target); },
          [&] { return planner_.interrupted(); }, kCostsPerCheck);
      entry.version = complete ? rgg.version() : 0;
    }
    out.resize(entry.arcs.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k] = Arc{entry.arcs[k].target, entry.arcs[k].cost};
    }
    last_ = {d, v, 0};
  }

  /// Forgets every cached arc (the graph was cleared: vertex ids start again from 0).
  void clear() {
    for (auto& cache : arcs_) cache.clear();
    sorter_.clear();
    last_ = {};
  }

  /// Frees the cached arcs of pruned vertices (a tombstone is never expanded again).
  void release(const std::vector<VertexId>& pruned) {
    for (auto& cache : arcs_) {
      for (VertexId v : pruned) {
        if (v < cache.size()) cache[v] = Cached();
      }
    }
    last_ = {};
  }

  /// Forgets the validity kept with the arcs (the graph's checks were replaced: what was known
  /// of an edge's validity is void).
  void forgetValidity() {
    for (auto& cache : arcs_) {
      for (Cached& entry : cache) {
        for (KnownArc& arc : entry.arcs) arc.validity = KnownArc::kUnknown;
      }
    }
  }

  // The validity of an arc of the list neighbours() gave last comes from the arc itself once
  // known: a persistent search re-walks its trees after every batch over arcs whose edges were
  // checked before, and looking each one's record up in the graph's per-vertex tables
  // (RandomGeometricGraph::record from checkFully) took 17% of a 2 s run on lab_dir, a cache
  // miss per arc on the backward side, whose records are kept by the arc's other end. The
  // search asks in arc order (knownValidity, then isValid when unknown), so a cursor finds the
  // arc; any other call (a lazy search's path check) asks the graph's records.
  bool isValid(Direction d, VertexId v, VertexId y) override {
    const bool forward = d == Direction::Forward;
    KnownArc* arc = lastArc(d, v, y);
    if (arc != nullptr && arc->validity != KnownArc::kUnknown) {
      return arc->validity == KnownArc::kValid;
    }
    const bool valid = planner_.rgg_->checkFully(forward ? v : y, forward ? y : v);
    if (arc != nullptr) arc->validity = valid ? KnownArc::kValid : KnownArc::kInvalid;
    return valid;
  }

  std::optional<bool> knownValidity(Direction d, VertexId v, VertexId y) override {
    const bool forward = d == Direction::Forward;
    KnownArc* arc = lastArc(d, v, y);
    if (arc != nullptr && arc->validity != KnownArc::kUnknown) {
      return arc->validity == KnownArc::kValid;
    }
    // Known from the record (e.g. checked through the edge's other end's list): kept with the
    // arc, so this list asks the record once.
    const std::optional<bool> known =
        planner_.rgg_->knownValidity(forward ? v : y, forward ? y : v);
    if (arc != nullptr && known) arc->validity = *known ? KnownArc::kValid : KnownArc::kInvalid;
    return known;
  }

 private:
  // An arc and what is known of its edge's validity (the same as the edge's record says).
  struct KnownArc {
    static constexpr std::int8_t kUnknown = 0;
    static constexpr std::int8_t kValid = 1;
    static constexpr std::int8_t kInvalid = 2;
    VertexId target = btitstar::kNoVertex;
    double cost = 0.0;
    std::int8_t validity = kUnknown;
  };
  struct Cached {
    std::uint64_t version = 0;  // RandomGeometricGraph::version() the arcs belong to (0: none)
    std::vector<KnownArc> arcs;
  };
  // The list neighbours() gave last, and where in it the next isValid call is looked for.
  struct Last {
    Direction direction = Direction::Forward;
    VertexId vertex = btitstar::kNoVertex;
    std::size_t cursor = 0;
  };

  // The arc of the last list to y, when (d, v) is that list's and y comes at or after the
  // cursor (the search's order); nullptr otherwise.
  KnownArc* lastArc(Direction d, VertexId v, VertexId y) {
    if (last_.vertex != v || last_.direction != d) return nullptr;
    std::vector<Cached>& cache = arcs_[btitstar::index(d)];
    if (v >= cache.size()) return nullptr;
    std::vector<KnownArc>& arcs = cache[v].arcs;
    for (std::size_t k = last_.cursor; k < arcs.size(); ++k) {
      if (arcs[k].target == y) {
        last_.cursor = k;  // isValid may follow knownValidity for the same arc
        return &arcs[k];
      }
    }
    return nullptr;
  }

  SortedArcsOf<KnownArc> sorter_;  // scratch of neighbours()
  Last last_;
  // Steering solves between two checks of the condition (a check costs far less than one).
  static constexpr std::size_t kCostsPerCheck = 8;
  BTITstar& planner_;
  std::array<std::vector<Cached>, 2> arcs_;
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

  // String parameters carry their allowed values as the range suggestion (--list-params).
  declareParam<std::string>("termination", this, &BTITstar::setTermination,
                            &BTITstar::getTermination,
                            joined(btitstar::terminationPolicyNames(), ","));
  declareParam<std::string>("heuristic_update", this, &BTITstar::setHeuristicUpdate,
                            &BTITstar::getHeuristicUpdate, "on,off");
  declareParam<std::string>("sampling", this, &BTITstar::setSampling, &BTITstar::getSampling,
                            joined(samplingStrategies().names(), ","));
  declareParam<std::string>("connection", this, &BTITstar::setConnection, &BTITstar::getConnection,
                            joined(connectionStrategies().names(), ","));
  declareParam<std::string>("radius", this, &BTITstar::setRadius, &BTITstar::getRadius,
                            "prm-star,reference");
  declareParam<std::string>("tree_reuse", this, &BTITstar::setTreeReuse, &BTITstar::getTreeReuse,
                            joined(btitstar::treeReuseNames(), ","));
  declareParam<std::string>("edge_evaluation", this, &BTITstar::setEdgeEvaluation,
                            &BTITstar::getEdgeEvaluation,
                            joined(btitstar::edgeEvaluationNames(), ","));
  declareParam<double>("inflation", this, &BTITstar::setInflation, &BTITstar::getInflation,
                       "1.0:0.1:1000000.0");
  declareParam<double>("inflation_factor_parameter", this, &BTITstar::setInflationFactorParameter,
                       &BTITstar::getInflationFactorParameter, "0.0:1.0:1000000.0");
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
  // OMPL's "iterations" of BTIT* are its vertex expansions (one per turn of the search loop).
  addPlannerProgressProperty("iterations INTEGER", count(expansions_));
  addPlannerProgressProperty("batches INTEGER", count(batches_));
  addPlannerProgressProperty("samples INTEGER",
                             [this] { return std::to_string(rgg_ ? rgg_->samples() : 0); });
  addPlannerProgressProperty("vertex expansions INTEGER", count(expansions_));
  addPlannerProgressProperty("edges evaluated INTEGER", count(edgesEvaluated_));
  addPlannerProgressProperty("collision checks INTEGER",
                             [this] { return std::to_string(rgg_ ? rgg_->edgeChecks() : 0); });
  addPlannerProgressProperty("steering evaluations INTEGER", [this] {
    return std::to_string(rgg_ ? rgg_->steeringEvaluations() : 0);
  });
  addPlannerProgressProperty("termination checks INTEGER", count(terminationChecks_));
  addPlannerProgressProperty("termination seconds DOUBLE",
                             [this] { return std::to_string(terminationSeconds_); });
  addPlannerProgressProperty("lazy repairs INTEGER", count(lazyRepairs_));
  // The counters at the first solution (0 until there is one): where a first solution's time
  // goes, e.g. how many batches start and goal needed to connect.
  addPlannerProgressProperty("first solution batches INTEGER", count(atFirstSolution_.batches));
  addPlannerProgressProperty("first solution samples INTEGER", count(atFirstSolution_.samples));
  addPlannerProgressProperty("first solution collision checks INTEGER",
                             count(atFirstSolution_.collisionChecks));
  addPlannerProgressProperty("first solution steering evaluations INTEGER",
                             count(atFirstSolution_.steeringEvaluations));
  addPlannerProgressProperty("first solution expansions INTEGER",
                             count(atFirstSolution_.expansions));
}

BTITstar::~BTITstar() {
  clear();
}

void BTITstar::setTermination(const std::string& name) {
  btitstar::terminationPolicies().find(name);  // an InputError naming the registered ones
  termination_ = name;
  search_.reset();
}

void BTITstar::setHeuristicUpdate(const std::string& value) {
  if (value != "on" && value != "off") {
    throw InputError("btitstar: heuristic_update: must be 'on' or 'off', got '" + value + "'");
  }
  heuristicUpdate_ = value == "on";
  search_.reset();
}

void BTITstar::setSampling(const std::string& value) {
  informedSampling_ = samplingStrategies().find(value).value == Sampling::Informed;
}

std::string BTITstar::getSampling() const {
  return named(samplingStrategies(), informedSampling_ ? Sampling::Informed : Sampling::Uniform);
}

void BTITstar::setConnection(const std::string& value) {
  useKNearest_ = connectionStrategies().find(value).value == Connection::KNearest;
  if (rgg_) rgg_->setUseKNearest(useKNearest_);
}

std::string BTITstar::getConnection() const {
  return named(connectionStrategies(), useKNearest_ ? Connection::KNearest : Connection::RDisc);
}

void BTITstar::setRadius(const std::string& value) {
  if (value != "prm-star" && value != "reference") {
    throw InputError("btitstar: radius: must be 'prm-star' or 'reference', got '" + value + "'");
  }
  referenceRadius_ = value == "reference";
  if (rgg_) rgg_->setReferenceRadius(referenceRadius_);
}

void BTITstar::setTreeReuse(const std::string& value) {
  const auto names = btitstar::treeReuseNames();
  if (std::find(names.begin(), names.end(), value) == names.end()) {
    throw InputError("btitstar: tree_reuse: must be one of " + joined(names) + ", got '" + value +
                     "'");
  }
  treeReuse_ = btitstar::treeReuseFromString(value);
  search_.reset();
}

std::string BTITstar::getTreeReuse() const {
  return btitstar::toString(treeReuse_);
}

void BTITstar::setEdgeEvaluation(const std::string& value) {
  const auto names = btitstar::edgeEvaluationNames();
  if (std::find(names.begin(), names.end(), value) == names.end()) {
    throw InputError("btitstar: edge_evaluation: must be one of " + joined(names) + ", got '" +
                     value + "'");
  }
  edgeEvaluation_ = btitstar::edgeEvaluationFromString(value);
  search_.reset();
}

std::string BTITstar::getEdgeEvaluation() const {
  return btitstar::toString(edgeEvaluation_);
}

void BTITstar::setInflation(double factor) {
  if (!(factor >= 1.0) || !std::isfinite(factor)) {
    throw InputError("btitstar: inflation: must be a finite number >= 1, got " + number(factor));
  }
  inflation_ = factor;
}

void BTITstar::setInflationFactorParameter(double parameter) {
  if (!(parameter >= 0.0) || !std::isfinite(parameter)) {
    throw InputError("btitstar: inflation_factor_parameter: must be a finite number >= 0, got " +
                     number(parameter));
  }
  inflationParameter_ = parameter;
}

double BTITstar::batchInflation() const {
  // ABIT*'s policy: the factor of a search on q samples is 1 + p / q, here capped by the
  // initial factor; p = 0 keeps the initial factor for every batch.
  if (inflationParameter_ == 0.0 || !rgg_) return inflation_;
  const double q = static_cast<double>(std::max<std::size_t>(rgg_->liveCount(), 1));
  return std::max(1.0, std::min(inflation_, 1.0 + inflationParameter_ / q));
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
  if (rgg_) rgg_->setRewireFactor(rewireFactor_);
}

void BTITstar::setCollisionStates(unsigned int states) {
  if (states == 0) {
    throw InputError("btitstar: collision_states: must be >= 1 (states checked per edge), got 0");
  }
  collisionStates_ = states;
  // Edges checked at another resolution are not the same checks: the graph forgets them.
  if (checks_) {
    checks_ = std::make_unique<MotionChecks>(si_, static_cast<int>(collisionStates_));
    if (rgg_) rgg_->setChecks(checks_.get());
    if (graph_) graph_->forgetValidity();
  }
}

std::size_t BTITstar::vertexCount() const {
  return rgg_ ? rgg_->vertexCount() : 0;
}

std::size_t BTITstar::liveVertexCount() const {
  return rgg_ ? rgg_->liveCount() : 0;
}

const ob::State* BTITstar::vertexState(std::size_t i) const {
  return rgg_->state(static_cast<VertexId>(i));
}

std::vector<VertexId> BTITstar::neighboursOf(std::size_t i) const {
  return rgg_->neighbours(static_cast<VertexId>(i));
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
  clear();
  rgg_.reset();  // a graph of an earlier setup must not outlive the checks it points to
  checks_ = std::make_unique<MotionChecks>(si_, static_cast<int>(collisionStates_));
  // The graph makes the sampler (informed or uniform); one it cannot make refuses the problem.
  try {
    rgg_ = std::make_unique<RandomGeometricGraph>(si_, opt_, pdef_, informedSampling_);
  } catch (const std::exception& error) {
    OMPL_ERROR("%s: %s%s", getName().c_str(), error.what(),
               informedSampling_ ? " (sampling=uniform plans without an informed sampler)" : "");
    return;
  }
  rgg_->setRewireFactor(rewireFactor_);
  rgg_->setUseKNearest(useKNearest_);
  rgg_->setReferenceRadius(referenceRadius_);
  rgg_->setChecks(checks_.get());
  graph_ = std::make_unique<Graph>(*this);
  setup_ = true;
}

void BTITstar::clear() {
  ob::Planner::clear();
  search_.reset();
  if (rgg_) rgg_->clear();
  if (graph_) graph_->clear();  // its cached arcs name vertices of the cleared graph
  costToGoal_.clear();
  costFromStart_.clear();
  for (ob::State* s : bestPath_) si_->freeState(s);
  bestPath_.clear();
  bestCost_ = prunedAt_ = std::numeric_limits<double>::infinity();
  rootsSearched_ = false;
  batches_ = expansions_ = edgesEvaluated_ = 0;
  atFirstSolution_ = {};
  terminationChecks_ = lazyRepairs_ = 0;
  terminationSeconds_ = 0.0;
}

void BTITstar::addHeuristics() {
  // h_F(x) = c*(x, goal), h_B(x) = c*(start, x) of every vertex added since the last call.
  const ob::State* start = rgg_->state(0);
  const ob::State* goal = rgg_->state(1);
  for (std::size_t v = costToGoal_.size(); v < rgg_->vertexCount(); ++v) {
    const ob::State* s = rgg_->state(static_cast<VertexId>(v));
    costToGoal_.push_back(opt_->motionCostHeuristic(s, goal).value());
    costFromStart_.push_back(opt_->motionCostHeuristic(start, s).value());
  }
}

ob::PlannerStatus BTITstar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  if (!setup_ || !rgg_) {
    const bool goalState = pdef_->getGoal() && pdef_->getGoal()->hasType(ob::GOAL_STATE);
    return goalState ? ob::PlannerStatus::ABORT : ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (rgg_->vertexCount() == 0) {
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
    rgg_->addRoot(si_->cloneState(start));
    rgg_->addRoot(si_->cloneState(goal));
    addHeuristics();
    recordVertices(0);
  }

  // Before the first batch, search the complete graph of the two roots: a valid direct
  // start-goal edge is found at once (BIT* finds it in its first iteration too), whatever the
  // radius of the first batch would be.
  if (!rootsSearched_) {
    rootsSearched_ = true;
    rgg_->useCompleteGraph();
    if (events_) events_->batchStarted(0, bestCost_, rgg_->radius(), rgg_->k());
    search(ptc);
  }
  // As OMPL's optimizing planners: stop when the objective is satisfied, or when nothing can
  // beat the incumbent (it costs the heuristic start-goal cost).
  const auto improvable = [this] {
    return !opt_->isSatisfied(ob::Cost(bestCost_)) && !(bestCost_ <= costToGoal_[0]);
  };
  while (!ptc() && improvable() && (maxBatches_ == 0 || batches_ < maxBatches_)) {
    if (prune_ && bestCost_ < prunedAt_) prune();
    if (!addBatch(ptc)) break;
    ++batches_;
    search(ptc);
  }
  return std::isfinite(bestCost_) ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::TIMEOUT;
}

void BTITstar::search(const ob::PlannerTerminationCondition& ptc) {
  // Alg. 1 l. 7-13 on the current graph, from the incumbent: only cheaper paths are reported.
  // Restart: a new search object per batch. Persist: one object for the whole run, which
  // warm-starts from its trees of the previous batch.
  if (!search_ || treeReuse_ == btitstar::TreeReuse::Restart) {
    btitstar::SearchOptions options;
    options.termination = termination_;
    options.heuristicUpdate = heuristicUpdate_;
    options.treeReuse = treeReuse_;
    options.edgeEvaluation = edgeEvaluation_;
    options.events = events_;
    // The search object may outlive this solve() (persist): it reads the current condition.
    options.abort = [this] { return interrupted(); };
    options.onImprovement = [this](double cost, const std::vector<VertexId>& path,
                                   std::size_t expansions) {
      recordImprovement(cost, path, expansions_ + expansions);
    };
    search_ = std::make_unique<btitstar::BidirectionalSearch>(*graph_, options);
  }
  currentPtc_ = &ptc;
  search_->setInitialIncumbent(bestCost_);
  search_->setInflation(batchInflation());
  const btitstar::SearchResult result = search_->run();
  expansions_ += result.totalExpansions();
  edgesEvaluated_ += result.edgesEvaluated;
  terminationChecks_ += result.terminationChecks;
  terminationSeconds_ += result.terminationSeconds;
  lazyRepairs_ += result.lazyRepairs;
  currentPtc_ = nullptr;
}

void BTITstar::recordImprovement(double cost, const std::vector<VertexId>& path,
                                 std::uint64_t expansions) {
  if (!(cost < bestCost_)) return;
  // Only a path whose every edge was checked valid is reported (lazy evaluation checks a
  // candidate's edges before it is accepted; this makes it a guarantee of the planner).
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const auto known = rgg_->knownValidity(path[i], path[i + 1]);
    if (known == std::optional<bool>(true)) continue;
    OMPL_ERROR("%s: the search reported a path with an edge that was not checked valid",
               getName().c_str());
    return;
  }
  if (!std::isfinite(bestCost_)) {
    atFirstSolution_ = {batches_, rgg_->samples(), rgg_->edgeChecks(), rgg_->steeringEvaluations(),
                        expansions};
  }
  bestCost_ = cost;
  std::vector<const ob::State*> states;
  for (VertexId v : path) states.push_back(rgg_->state(v));
  registerSolution(*this, opt_, states, cost, bestPath_);
}

bool BTITstar::addBatch(const ob::PlannerTerminationCondition& ptc) {
  // Alg. 1 l. 5: m informed samples (or uniform ones), each draw bounded by the sampler.
  // Informed: a sample must be able to improve the incumbent, h_B + h_F < C (the informed
  // sampler draws from that set; the test is exact against the cached heuristics' values).
  const ob::State* start = rgg_->state(0);
  const ob::State* goal = rgg_->state(1);
  const double best = bestCost_;
  const auto admit = [&](const ob::State* s) {
    if (!informedSampling_) return true;
    return opt_->motionCostHeuristic(start, s).value() +
               opt_->motionCostHeuristic(s, goal).value() <
           best;
  };
  if (!rgg_->sampleBatch(samplesPerBatch_, best, ptc, admit)) return false;
  const std::size_t first = rgg_->vertexCount();
  rgg_->commitBatch(best);
  addHeuristics();
  if (events_) {
    // The neighbourhood in use: r-disc's radius, or k-nearest's k.
    events_->batchStarted(batches_ + 1, best,
                          useKNearest_ ? std::numeric_limits<double>::quiet_NaN() : rgg_->radius(),
                          useKNearest_ ? rgg_->k() : 0);
    recordVertices(first);
  }
  return true;
}

void BTITstar::recordVertices(std::size_t first) {
  if (!events_) return;
  std::vector<double> values;
  for (std::size_t v = first; v < rgg_->vertexCount(); ++v) {
    si_->getStateSpace()->copyToReals(values, rgg_->state(static_cast<VertexId>(v)));
    events_->vertexAdded(static_cast<VertexId>(v), values);
  }
}

void BTITstar::setEvents(PlannerEvents* events) {
  events_ = events;
  if (search_) search_->setEvents(events);  // a persistent search keeps its trees
}

void BTITstar::prune() {
  // Alg. 1 Prune: samples whose admissible start-x-goal cost reaches the incumbent cannot
  // improve it. They become tombstones of the graph: ids stay stable (a persistent search keeps
  // per-vertex data by id), and pruned vertices leave every neighbour set.
  const std::vector<VertexId> pruned =
      rgg_->prune([this](VertexId v) { return !(costFromStart_[v] + costToGoal_[v] < bestCost_); });
  graph_->release(pruned);
  prunedAt_ = bestCost_;
  if (events_) {
    for (VertexId v : pruned) events_->vertexPruned(v);
  }
}

void BTITstar::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  for (std::size_t i = 0; rgg_ && i < rgg_->vertexCount(); ++i) {
    const ob::State* s = rgg_->state(static_cast<VertexId>(i));
    if (s == nullptr) continue;
    if (i == 0) {
      data.addStartVertex(ob::PlannerDataVertex(s));
    } else if (i == 1) {
      data.addGoalVertex(ob::PlannerDataVertex(s));
    } else {
      data.addVertex(ob::PlannerDataVertex(s));
    }
  }
  for (std::size_t i = 0; i + 1 < bestPath_.size(); ++i) {
    data.addEdge(ob::PlannerDataVertex(bestPath_[i]), ob::PlannerDataVertex(bestPath_[i + 1]));
  }
}

}  // namespace btit::planners
