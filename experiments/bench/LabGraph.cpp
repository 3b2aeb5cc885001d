#include "experiments/bench/LabGraph.h"

#include <ompl/base/goals/GoalState.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include <algorithm>

#include "algorithms/Problem.h"
#include "algorithms/planners/MotionChecks.h"
#include "algorithms/planners/PlannerCommon.h"
#include "common/Error.h"

namespace btit::bench {

namespace ob = ompl::base;
using btitstar::Arc;
using btitstar::Direction;
using btitstar::VertexId;

std::string sourcePath(const std::string& relative) {
  return std::string(BTIT_SOURCE_DIR) + "/" + relative;
}

LabGraph::LabGraph(const LabGraphOptions& options) : options_(options) {
  algorithms::kinodynamic::AdapterOptions adapter;
  adapter.statesPerEdge = options.statesPerEdge;
  adapter.sampler.seed = options.seed;
  adapter.steeringCacheSize = 0;  // steer() times a real solve, as BTIT* caches per edge itself
  setup_ = std::make_unique<algorithms::kinodynamic::KinodynamicSetup>(
      algorithms::loadProblem(sourcePath(options.problem)), adapter);
  const ob::SpaceInformationPtr& si = setup_->spaceInformation();
  const ob::ProblemDefinitionPtr& pdef = setup_->problemDefinition();
  states_.push_back(si->cloneState(pdef->getStartState(0)));
  states_.push_back(si->cloneState(pdef->getGoal()->as<ob::GoalState>()->getState()));
  // The planner's first batch: no incumbent, so its informed sampler draws from the adapter's
  // whole sampling distribution, which is the space's default sampler too.
  const ob::StateSamplerPtr sampler = si->allocStateSampler();
  ob::State* draw = si->allocState();
  for (std::size_t attempts = 0; states_.size() < options.samples + 2; ++attempts) {
    if (attempts > 1000 * static_cast<std::size_t>(options.samples + 2)) {
      throw InputError(options.problem + ": no valid samples drawn");
    }
    sampler->sampleUniform(draw);
    if (si->isValid(draw)) states_.push_back(si->cloneState(draw));
  }
  si->freeState(draw);
  const auto& objective = setup_->objective();
  for (Direction d : btitstar::kDirections) h_[btitstar::index(d)].resize(states_.size());
  for (std::size_t v = 0; v < states_.size(); ++v) {
    h_[0][v] = objective->motionCostHeuristic(states_[v], states_[1]).value();
    h_[1][v] = objective->motionCostHeuristic(states_[0], states_[v]).value();
  }
  nearest_ = std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<VertexId>>();
  nearest_->setDistanceFunction([this](const VertexId& a, const VertexId& b) {
    return setup_->spaceInformation()->distance(states_[a], states_[b]);
  });
  std::vector<VertexId> ids(states_.size());
  for (std::size_t v = 0; v < ids.size(); ++v) ids[v] = static_cast<VertexId>(v);
  nearest_->add(ids);
  const double n = static_cast<double>(states_.size());
  radius_ = planners::rdiscRadius(options.rewireFactor, si->getStateDimension(),
                                  si->getSpaceMeasure(), n);
  k_ = planners::kNearest(options.rewireFactor, si->getStateDimension(), n);
  checks_ = std::make_unique<planners::MotionChecks>(si, options.statesPerEdge);
  clearCaches();
}

LabGraph::~LabGraph() {
  nearest_.reset();
  for (ob::State* s : states_) setup_->spaceInformation()->freeState(s);
}

VertexId LabGraph::root(Direction d) const {
  return d == Direction::Forward ? 0 : 1;
}

double LabGraph::heuristic(Direction d, VertexId v) const {
  return h_[btitstar::index(d)][v];
}

void LabGraph::nearR(VertexId v, std::vector<VertexId>& out) const {
  nearest_->nearestR(v, radius_, out);
  out.erase(std::remove(out.begin(), out.end(), v), out.end());
}

void LabGraph::nearK(VertexId v, std::vector<VertexId>& out) const {
  nearest_->nearestK(v, k_ + 1, out);
  out.erase(std::remove(out.begin(), out.end(), v), out.end());
}

double LabGraph::steer(VertexId from, VertexId to) const {
  return setup_->objective()->motionCost(states_[from], states_[to]).value();
}

bool LabGraph::validate(VertexId from, VertexId to) const {
  const int n = options_.statesPerEdge;
  return checks_->check(states_[from], states_[to], 0, n) == n;
}

void LabGraph::clearCaches() {
  near_.assign(states_.size(), {});
  nearComputed_.assign(states_.size(), 0);
  costs_.clear();
  validity_.clear();
}

const std::vector<VertexId>& LabGraph::near(VertexId v) {
  if (!nearComputed_[v]) {
    if (options_.kNearest) {
      nearK(v, near_[v]);
    } else {
      nearR(v, near_[v]);
    }
    nearComputed_[v] = 1;
  }
  return near_[v];
}

double LabGraph::cachedCost(VertexId from, VertexId to) {
  const auto [it, inserted] = costs_.try_emplace(pairKey(from, to), 0.0);
  if (inserted) it->second = steer(from, to);
  return it->second;
}

void LabGraph::neighbours(Direction d, VertexId v, std::vector<Arc>& out) {
  out.clear();
  const bool forward = d == Direction::Forward;
  for (VertexId y : near(v)) {
    out.push_back({y, forward ? cachedCost(v, y) : cachedCost(y, v)});
  }
  // As BTITstar::Graph: the most promising successor (smallest c + h) first.
  std::sort(out.begin(), out.end(), [&](const Arc& a, const Arc& b) {
    return a.cost + heuristic(d, a.target) < b.cost + heuristic(d, b.target);
  });
}

bool LabGraph::isValid(Direction d, VertexId v, VertexId y) {
  const bool forward = d == Direction::Forward;
  const VertexId from = forward ? v : y;
  const VertexId to = forward ? y : v;
  const auto [it, inserted] = validity_.try_emplace(pairKey(from, to), false);
  if (inserted) it->second = validate(from, to);
  return it->second;
}

}  // namespace btit::bench
