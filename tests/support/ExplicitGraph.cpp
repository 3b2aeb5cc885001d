#include "tests/support/ExplicitGraph.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/Error.h"

namespace btit::btitstar {

ExplicitGraph::ExplicitGraph(std::size_t vertexCount, VertexId start, VertexId goal)
    : roots_{start, goal}, outArcs_(vertexCount), inArcs_(vertexCount) {
  heuristics_[0].assign(vertexCount, 0.0);
  heuristics_[1].assign(vertexCount, 0.0);
  checkVertex(start, "start");
  checkVertex(goal, "goal");
}

void ExplicitGraph::checkVertex(VertexId v, const char* field) const {
  if (v >= outArcs_.size()) {
    throw InputError(describeInput(
        "ExplicitGraph", field,
        "no vertex " + std::to_string(v) + " in a graph of " + std::to_string(outArcs_.size())));
  }
}

void ExplicitGraph::addArc(VertexId from, VertexId to, double cost, bool valid) {
  checkVertex(from, "arc.from");
  checkVertex(to, "arc.to");
  const std::string name = std::to_string(from) + "->" + std::to_string(to);
  if (from == to) {
    throw InputError(describeInput("ExplicitGraph", "arc " + name, "self-loop"));
  }
  if (!(cost > 0.0) || !std::isfinite(cost)) {
    throw InputError(
        describeInput("ExplicitGraph", "arc " + name,
                      "cost must be positive and finite, got " + std::to_string(cost)));
  }
  if (findArc(from, to) != nullptr) {
    throw InputError(describeInput("ExplicitGraph", "arc " + name, "duplicate arc"));
  }
  minimumArcCost_ = arcs_.empty() ? cost : std::min(minimumArcCost_, cost);
  outArcs_[from].push_back(arcs_.size());
  inArcs_[to].push_back(arcs_.size());
  arcs_.push_back({from, to, cost, valid});
}

void ExplicitGraph::addEdge(VertexId u, VertexId v, double cost, bool valid) {
  addArc(u, v, cost, valid);
  addArc(v, u, cost, valid);
}

void ExplicitGraph::setHeuristic(Direction d, VertexId v, double value) {
  checkVertex(v, "heuristic");
  heuristics_[index(d)][v] = value;
}

void ExplicitGraph::setHeuristics(Direction d, const std::vector<double>& values) {
  if (values.size() != vertexCount()) {
    throw InputError(describeInput("ExplicitGraph", std::string("heuristics.") + toString(d),
                                   "expected " + std::to_string(vertexCount()) + " values, got " +
                                       std::to_string(values.size())));
  }
  heuristics_[index(d)] = values;
}

VertexId ExplicitGraph::addVertex(double forwardHeuristic, double backwardHeuristic) {
  const auto v = static_cast<VertexId>(outArcs_.size());
  outArcs_.emplace_back();
  inArcs_.emplace_back();
  heuristics_[0].push_back(forwardHeuristic);
  heuristics_[1].push_back(backwardHeuristic);
  return v;
}

void ExplicitGraph::reindex() {
  for (auto& list : outArcs_) {
    list.clear();
  }
  for (auto& list : inArcs_) {
    list.clear();
  }
  for (std::size_t a = 0; a < arcs_.size(); ++a) {
    outArcs_[arcs_[a].from].push_back(a);
    inArcs_[arcs_[a].to].push_back(a);
  }
}

void ExplicitGraph::removeArc(VertexId from, VertexId to) {
  const auto it = std::find_if(arcs_.begin(), arcs_.end(),
                               [&](const ExplicitArc& a) { return a.from == from && a.to == to; });
  if (it == arcs_.end()) {
    throw InputError(describeInput("ExplicitGraph",
                                   "arc " + std::to_string(from) + "->" + std::to_string(to),
                                   "no such arc to remove"));
  }
  arcs_.erase(it);
  reindex();  // minimumArcCost_ stays a lower bound (over every arc ever added)
}

void ExplicitGraph::isolateVertex(VertexId v) {
  checkVertex(v, "isolateVertex");
  arcs_.erase(std::remove_if(arcs_.begin(), arcs_.end(),
                             [&](const ExplicitArc& a) { return a.from == v || a.to == v; }),
              arcs_.end());
  reindex();
}

bool ExplicitGraph::passedValidation(VertexId from, VertexId to) const {
  const auto it = checked_.find(edgeKey(from, to));
  return it != checked_.end() && it->second;
}

std::optional<bool> ExplicitGraph::knownValidity(Direction d, VertexId v, VertexId y) {
  if (!cachesValidity_) {
    return std::nullopt;
  }
  const auto it = checked_.find(d == Direction::Forward ? edgeKey(v, y) : edgeKey(y, v));
  if (it == checked_.end()) {
    return std::nullopt;
  }
  return it->second;
}

const ExplicitArc* ExplicitGraph::findArc(VertexId from, VertexId to) const {
  if (from >= outArcs_.size()) {
    return nullptr;
  }
  for (std::size_t a : outArcs_[from]) {
    if (arcs_[a].to == to) {
      return &arcs_[a];
    }
  }
  return nullptr;
}

bool ExplicitGraph::heuristicsConsistent(double tolerance) const {
  const auto& hF = heuristics_[0];
  const auto& hB = heuristics_[1];
  if (std::abs(hF[roots_[1]]) > tolerance || std::abs(hB[roots_[0]]) > tolerance) {
    return false;
  }
  for (const ExplicitArc& a : arcs_) {
    if (hF[a.from] > a.cost + hF[a.to] + tolerance) {
      return false;
    }
    if (hB[a.to] > a.cost + hB[a.from] + tolerance) {
      return false;
    }
  }
  return true;
}

void ExplicitGraph::neighbours(Direction d, VertexId v, std::vector<Arc>& out) {
  out.clear();
  const bool forward = d == Direction::Forward;
  for (std::size_t a : forward ? outArcs_[v] : inArcs_[v]) {
    out.push_back({forward ? arcs_[a].to : arcs_[a].from, arcs_[a].cost});
  }
}

bool ExplicitGraph::isValid(Direction d, VertexId v, VertexId y) {
  ++validityChecks_;
  const bool forward = d == Direction::Forward;
  const ExplicitArc* arc = forward ? findArc(v, y) : findArc(y, v);
  const bool valid = arc != nullptr && arc->valid;
  checked_[forward ? edgeKey(v, y) : edgeKey(y, v)] = valid;
  return valid;
}

}  // namespace btit::btitstar
