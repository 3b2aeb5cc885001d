#include "algorithms/planners/RandomGeometricGraph.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "algorithms/kinodynamic/KinodynamicObjective.h"
#include "algorithms/kinodynamic/KinodynamicStateSpace.h"
#include "algorithms/planners/MotionChecks.h"
#include "algorithms/planners/PlannerCommon.h"

namespace btit::planners {

namespace ob = ompl::base;

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A vertex's table moves, never copies, when the vector of tables grows.
static_assert(std::is_nothrow_move_constructible_v<VertexMap<RandomGeometricGraph::EdgeRecord>>);

// Keeps the members ids[k] of a neighbour set for which keep(k) holds, in order, with their
// distances dist[k] when the set has them (dist.size() == ids.size(); otherwise dist is empty).
template <class Keep>
void keepMembers(std::vector<RandomGeometricGraph::VertexId>& ids, std::vector<double>& dist,
                 Keep&& keep) {
  const bool withDistances = dist.size() == ids.size();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (!keep(k)) continue;
    ids[kept] = ids[k];
    if (withDistances) dist[kept] = dist[k];
    ++kept;
  }
  ids.resize(kept);
  dist.resize(withDistances ? kept : 0);
}
}  // namespace

RandomGeometricGraph::RandomGeometricGraph(ob::SpaceInformationPtr si,
                                           ob::OptimizationObjectivePtr objective,
                                           const ob::ProblemDefinitionPtr& problem,
                                           bool informedSampling)
    : si_(std::move(si)), objective_(std::move(objective)), informedSampling_(informedSampling) {
  // The kinodynamic objective in Steering mode: h^ is c* itself, one solve serves both.
  const auto* kinodynamic =
      dynamic_cast<const algorithms::kinodynamic::KinodynamicObjective*>(objective_.get());
  heuristicIsCost_ = kinodynamic != nullptr && kinodynamic->heuristicMode() ==
                                                   algorithms::kinodynamic::HeuristicMode::Steering;
  // The nearest-neighbour structure first, then the sampler: each takes a seed from OMPL's
  // seed sequence when it is made, and this order keeps the planners' runs identical to those
  // before the graph was shared. The uniform sampler is made only when needed.
  nearest_ = std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<VertexId>>();
  space_ = dynamic_cast<const algorithms::kinodynamic::KinodynamicStateSpace*>(
      si_->getStateSpace().get());
  valuesPerState_ = si_->getStateDimension();
  nearest_->setDistanceFunction(
      [this](const VertexId& a, const VertexId& b) { return distance(a, b); });
  // Bounded draws: each call of the informed sampler gives up after at most 100 tries. A
  // sampler that cannot be made is an error now (the planner's setup() reports it), not a
  // crash at the first batch. The uniform sampler is made here only when it is the one used.
  if (informedSampling_) {
    informedSampler_ = informedSamplerOf(objective_, problem, 100u);
  } else {
    try {
      uniformSampler_ = si_->allocStateSampler();
    } catch (const std::exception& error) {
      throw std::runtime_error(std::string("the state space gives no sampler: ") + error.what());
    }
  }
}

RandomGeometricGraph::~RandomGeometricGraph() {
  clear();
}

void RandomGeometricGraph::setChecks(MotionChecks* checks) {
  checks_ = checks;
  // Checks at another resolution are other checks: what was known about validity is void.
  for (auto& table : records_) {
    table.forEach([](VertexId, EdgeRecord& entry) {
      entry.validRanks = 0;
      entry.invalid = false;
    });
  }
}

double RandomGeometricGraph::distance(VertexId a, VertexId b) const {
  if (space_ != nullptr) {
    return space_->distance(values_.data() + a * valuesPerState_,
                            values_.data() + b * valuesPerState_);
  }
  return si_->distance(states_[a], states_[b]);
}

RandomGeometricGraph::VertexId RandomGeometricGraph::addVertex(ob::State* state, bool root) {
  const auto id = static_cast<VertexId>(states_.size());
  states_.push_back(state);
  if (space_ != nullptr) {
    const double* x = state->as<ob::RealVectorStateSpace::StateType>()->values;
    values_.insert(values_.end(), x, x + valuesPerState_);
  }
  roots_.push_back(root);
  records_.emplace_back();
  partners_.emplace_back();
  ++live_;
  nearest_->add(id);
  return id;
}

RandomGeometricGraph::VertexId RandomGeometricGraph::addRoot(ob::State* state) {
  ++rootCount_;
  return addVertex(state, true);
}

bool RandomGeometricGraph::sampleBatch(unsigned int m, double bestCost,
                                       const ob::PlannerTerminationCondition& ptc,
                                       const std::function<bool(const ob::State*)>& admit) {
  const ob::Cost maxCost(bestCost);
  ob::State* state = si_->allocState();
  bool interrupted = false;
  for (unsigned int attempt = 0; pending_.size() < m && attempt < 10 * m; ++attempt) {
    if (ptc()) {
      interrupted = true;
      break;
    }
    if (informedSampler_) {
      if (!informedSampler_->sampleUniform(state, maxCost)) continue;
    } else {
      if (!uniformSampler_) uniformSampler_ = si_->allocStateSampler();
      uniformSampler_->sampleUniform(state);
    }
    ++draws_;
    if (!si_->isValid(state)) continue;
    if (admit && !admit(state)) continue;
    pending_.push_back(si_->cloneState(state));
  }
  si_->freeState(state);
  return !interrupted;
}

std::vector<RandomGeometricGraph::VertexId> RandomGeometricGraph::commitBatch(double bestCost) {
  std::vector<VertexId> added;
  added.reserve(pending_.size());
  for (ob::State* s : pending_) added.push_back(addVertex(s, false));
  samples_ += pending_.size();
  pending_.clear();
  ++batches_;
  double measure = si_->getSpaceMeasure();
  if (informedSampler_ && std::isfinite(bestCost) && informedSampler_->hasInformedMeasure()) {
    measure = std::min(measure, informedSampler_->getInformedMeasure(ob::Cost(bestCost)));
  }
  const double n = densityCount();
  radius_ = referenceRadius_
                ? referenceRdiscRadius(rewireFactor_, si_->getStateDimension(), measure, n)
                : rdiscRadius(rewireFactor_, si_->getStateDimension(), measure, n);
  // The constant e + e/d stays a float (OMPL truncates it).
  k_ = kNearest(rewireFactor_, si_->getStateDimension(), n);
  ++generation_;
  ++version_;
  complete_ = false;
  if (useKNearest_) symmetriseKNearest();
  return added;
}

void RandomGeometricGraph::useCompleteGraph() {
  ++generation_;
  ++version_;
  complete_ = true;
  radius_ = kInfinity;
  k_ = static_cast<unsigned int>(states_.size());
}

double RandomGeometricGraph::densityCount() const {
  return informedSampling_ ? static_cast<double>(live_)
                           : static_cast<double>(samples_ + rootCount_);
}

void RandomGeometricGraph::symmetriseKNearest() {
  // k-nearest is not symmetric: y is a neighbour of x when either is among the other's k
  // nearest, so a forward search (arcs x -> y) and a backward search (arcs y -> x) over the
  // batch see one graph, and a reverse search runs on the forward graph's exact transpose.
  //
  // Each vertex's own k + 1 nearest (itself included, as GNAT's nearestK(v, k + 1) returns them)
  // come from its list of the last commit where that list still holds them: the vertices added
  // since are measured against it (one distance each) and enter where they are nearer than its
  // last member. Only new vertices, and lists left shorter than k + 1 by pruning or by a larger
  // k, ask GNAT, for kSlack more than needed so that k can grow a little before the next query.
  // Re-querying every vertex at every batch took about 80% of a k-nearest BTIT* run on lab_dir
  // (perf, 50 batches of 200) and grew as n log n per batch with a large constant.
  constexpr std::size_t kSlack = 4;
  const std::size_t count = states_.size();
  const std::size_t want = static_cast<std::size_t>(k_) + 1;
  const std::size_t firstNew = std::min(knnLimit_, count);
  if (knn_.size() < count) knn_.resize(count);
  const auto nearer = [](const Nearest::Member& a, const Nearest::Member& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  };
  std::vector<VertexId> found;
  for (VertexId v = 0; v < count; ++v) {
    Nearest& list = knn_[v];
    if (states_[v] == nullptr) {
      std::vector<Nearest::Member>().swap(list.members);
      continue;
    }
    auto& members = list.members;
    members.erase(
        std::remove_if(members.begin(), members.end(),
                       [&](const Nearest::Member& m) { return states_[m.id] == nullptr; }),
        members.end());
    const bool kept = v < firstNew && !members.empty() && (list.complete || members.size() >= want);
    if (kept) {
      // A complete list takes every new vertex; any other only those nearer than its last
      // member (an old non-member may be nearer than the rest). Beyond the capacity the farthest
      // member goes, and the list is no longer complete.
      for (VertexId y = static_cast<VertexId>(firstNew); y < count; ++y) {
        if (states_[y] == nullptr) continue;
        const Nearest::Member candidate{distance(v, y), y};
        if (!list.complete && !nearer(candidate, members.back())) continue;
        members.insert(std::upper_bound(members.begin(), members.end(), candidate, nearer),
                       candidate);
        if (members.size() > want + kSlack) {
          members.pop_back();
          list.complete = false;
        }
      }
    } else {
      ++nearestCalls_;
      nearest_->nearestK(v, want + kSlack, found);
      members.clear();
      for (VertexId y : found) members.push_back({distance(v, y), y});
      std::sort(members.begin(), members.end(), nearer);
      list.complete = members.size() < want + kSlack;
    }
  }
  knnLimit_ = count;

  if (near_.size() < count) near_.resize(count);
  for (VertexId v = 0; v < count; ++v) {
    Near& entry = near_[v];
    entry.generation = generation_;
    entry.radius = -1.0;  // never reused as an r-disc set
    entry.limit = count;
    entry.ids.clear();
    entry.dist.clear();
  }
  for (VertexId v = 0; v < count; ++v) {
    const auto& members = knn_[v].members;
    const std::size_t n = std::min(members.size(), want);
    for (std::size_t i = 0; i < n; ++i) {
      const VertexId y = members[i].id;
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

std::vector<RandomGeometricGraph::VertexId> RandomGeometricGraph::nearestList(VertexId v) const {
  std::vector<VertexId> ids;
  if (v < knn_.size()) {
    for (const Nearest::Member& m : knn_[v].members) ids.push_back(m.id);
  }
  return ids;
}

const std::vector<RandomGeometricGraph::VertexId>& RandomGeometricGraph::neighbours(VertexId v) {
  const std::size_t count = states_.size();
  if (near_.size() < count) near_.resize(count);
  Near& entry = near_[v];
  if (entry.generation == generation_) return entry.ids;
  if (states_[v] == nullptr) {
    entry.dist.clear();
    entry.ids.clear();  // a tombstone has no neighbours (its state is gone)
    return entry.ids;
  }
  if (!complete_ && useKNearest_) {
    // Added after this batch's symmetrisation (a root between batches): in no k-nearest set.
    entry.ids.clear();
    entry.dist.clear();
    entry.radius = -1.0;
  } else if (complete_) {
    entry.ids.clear();
    entry.dist.clear();
    for (VertexId y = 0; y < count; ++y) {
      if (y != v && states_[y] != nullptr) entry.ids.push_back(y);
    }
    entry.radius = kInfinity;
  } else if (entry.generation != 0 && entry.radius >= radius_) {
    // A set of an earlier graph with a radius at least as large holds every old neighbour
    // within the new radius; the rest can only be vertices added since. The same set as a
    // query (r-disc is symmetric by itself), for a few distance evaluations: the old members'
    // distances are kept with the set, so only the vertices added since are measured.
    std::vector<VertexId>& ids = entry.ids;
    std::vector<double>& dist = entry.dist;
    if (dist.size() != ids.size()) {
      dist.resize(ids.size());
      for (std::size_t k = 0; k < ids.size(); ++k) {
        dist[k] = states_[ids[k]] == nullptr ? kInfinity : distance(v, ids[k]);
      }
    }
    keepMembers(ids, dist,
                [&](std::size_t k) { return states_[ids[k]] != nullptr && dist[k] <= radius_; });
    for (auto y = static_cast<VertexId>(entry.limit); y < count; ++y) {
      if (y == v || states_[y] == nullptr) continue;
      const double d = distance(v, y);
      if (d <= radius_) {
        ids.push_back(y);
        dist.push_back(d);
      }
    }
    entry.radius = radius_;
  } else {
    ++nearestCalls_;
    nearest_->nearestR(v, radius_, entry.ids);
    entry.ids.erase(std::remove(entry.ids.begin(), entry.ids.end(), v), entry.ids.end());
    entry.dist.clear();
    entry.radius = radius_;
  }
  entry.generation = generation_;
  entry.limit = count;
  return entry.ids;
}

std::vector<RandomGeometricGraph::VertexId> RandomGeometricGraph::prune(
    const std::function<bool(VertexId)>& pruned) {
  std::vector<VertexId> removed;
  for (VertexId v = 0; v < states_.size(); ++v) {
    if (states_[v] != nullptr && !roots_[v] && pruned(v)) removed.push_back(v);
  }
  remove(removed);
  return removed;
}

void RandomGeometricGraph::remove(const std::vector<VertexId>& vertices) {
  std::vector<VertexId> removed;
  for (VertexId v : vertices) {
    if (v >= states_.size() || states_[v] == nullptr || roots_[v]) continue;
    si_->freeState(states_[v]);
    states_[v] = nullptr;
    --live_;
    removed.push_back(v);
  }
  if (removed.empty()) return;
  ++version_;
  forget(removed);
  rebuildNearest();
}

void RandomGeometricGraph::forget(const std::vector<VertexId>& removed) {
  // Tombstones leave the cached neighbour sets at once (a search may still ask before the
  // next commit) and their records go (ids are never reused, so this only frees memory).
  for (Near& entry : near_) {
    keepMembers(entry.ids, entry.dist,
                [&](std::size_t k) { return states_[entry.ids[k]] != nullptr; });
  }
  std::vector<VertexId> touched;
  for (VertexId v : removed) {
    // partners_[v]: the tails of records -> v; v's own records -> p are listed in partners_[p].
    for (VertexId p : partners_[v]) {
      records_[p].erase(v);
    }
    records_[v].forEach([&](VertexId p, EdgeRecord&) { touched.push_back(p); });
    records_[v].release();
    std::vector<VertexId>().swap(partners_[v]);
    if (v < near_.size()) {
      near_[v] = Near();  // a tombstone is never asked for its neighbours
    }
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (VertexId p : touched) {
    auto& list = partners_[p];
    list.erase(
        std::remove_if(list.begin(), list.end(), [&](VertexId y) { return states_[y] == nullptr; }),
        list.end());
  }
}

void RandomGeometricGraph::rebuildNearest() {
  nearest_->clear();
  std::vector<VertexId> alive;
  alive.reserve(live_);
  for (VertexId v = 0; v < states_.size(); ++v) {
    if (states_[v] != nullptr) alive.push_back(v);
  }
  nearest_->add(alive);
}

RandomGeometricGraph::EdgeRecord& RandomGeometricGraph::record(VertexId a, VertexId b) {
  const auto [entry, inserted] = records_[a].tryEmplace(b);
  if (inserted) {
    partners_[b].push_back(a);  // so that pruning b finds and drops a -> b
  }
  return *entry;
}

std::size_t RandomGeometricGraph::recordCount() const {
  std::size_t count = 0;
  for (const auto& table : records_) count += table.size();
  return count;
}

const RandomGeometricGraph::EdgeRecord* RandomGeometricGraph::findRecord(VertexId a,
                                                                         VertexId b) const {
  if (a >= records_.size()) return nullptr;
  return records_[a].find(b);
}

double RandomGeometricGraph::heuristicCost(VertexId a, VertexId b) {
  EdgeRecord& entry = record(a, b);
  if (std::isnan(entry.heuristic)) {
    ++steeringEvaluations_;
    entry.heuristic = objective_->motionCostHeuristic(states_[a], states_[b]).value();
  }
  return entry.heuristic;
}

double RandomGeometricGraph::trueCost(VertexId a, VertexId b) {
  if (heuristicIsCost_) return heuristicCost(a, b);
  EdgeRecord& entry = record(a, b);
  if (std::isnan(entry.cost)) {
    ++steeringEvaluations_;
    entry.cost = objective_->motionCost(states_[a], states_[b]).value();
  }
  return entry.cost;
}

double RandomGeometricGraph::edgeCost(VertexId a, VertexId b) {
  ++steeringEvaluations_;
  return objective_->motionCost(states_[a], states_[b]).value();
}

int RandomGeometricGraph::statesPerEdge(VertexId a, VertexId b) const {
  // Fixed on btit's adapter, the space's resolution per edge otherwise (MotionChecks).
  return checks_->statesPerEdge(states_[a], states_[b]);
}

int RandomGeometricGraph::checkRanks(VertexId a, VertexId b, int begin, int end) {
  const int first = checks_->check(states_[a], states_[b], begin, end);
  EdgeRecord& entry = record(a, b);
  if (!entry.invalid && begin <= entry.validRanks) {
    if (first < std::min(end, statesPerEdge(a, b))) {
      entry.invalid = true;
      entry.validRanks = std::max(entry.validRanks, first);
    } else {
      entry.validRanks = std::max(entry.validRanks, first);
    }
  }
  return first;
}

bool RandomGeometricGraph::checkFully(VertexId a, VertexId b) {
  EdgeRecord& entry = record(a, b);
  if (entry.invalid) return false;
  const int n = statesPerEdge(a, b);
  if (entry.validRanks >= n) return true;
  ++edgeChecks_;
  const int first = checks_->check(states_[a], states_[b], entry.validRanks, n);
  if (first < n) {
    entry.invalid = true;
    entry.validRanks = first;
    return false;
  }
  entry.validRanks = n;
  return true;
}

std::optional<bool> RandomGeometricGraph::knownValidity(VertexId a, VertexId b) const {
  const EdgeRecord* entry = findRecord(a, b);
  if (entry == nullptr) return std::nullopt;
  if (entry->invalid) return false;
  if (checks_ != nullptr && entry->validRanks >= statesPerEdge(a, b)) {
    return true;
  }
  return std::nullopt;
}

void RandomGeometricGraph::clear() {
  for (ob::State* s : states_) {
    if (s != nullptr) si_->freeState(s);
  }
  for (ob::State* s : pending_) si_->freeState(s);
  states_.clear();
  values_.clear();
  roots_.clear();
  pending_.clear();
  near_.clear();
  knn_.clear();
  knnLimit_ = 0;
  records_.clear();
  partners_.clear();
  if (nearest_) nearest_->clear();
  live_ = rootCount_ = 0;
  generation_ = 1;
  ++version_;
  complete_ = true;
  radius_ = kInfinity;
  k_ = 0;
  batches_ = samples_ = draws_ = steeringEvaluations_ = edgeChecks_ = nearestCalls_ = 0;
}

}  // namespace btit::planners
