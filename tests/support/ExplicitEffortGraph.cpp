#include "tests/support/ExplicitEffortGraph.h"

#include <algorithm>
#include <stdexcept>

namespace btit::eitstar {

ExplicitEffortGraph::ExplicitEffortGraph(std::size_t vertexCount) : adjacency_(vertexCount) {}

VertexId ExplicitEffortGraph::addVertex() {
  adjacency_.emplace_back();
  return static_cast<VertexId>(adjacency_.size() - 1);
}

void ExplicitEffortGraph::connect(VertexId a, VertexId b, const Edge& ab, const Edge& ba) {
  if (a == b || a >= adjacency_.size() || b >= adjacency_.size()) {
    throw std::invalid_argument("ExplicitEffortGraph::connect: bad pair");
  }
  if (edges_.count({a, b}) == 0) {
    adjacency_[a].push_back(b);
    adjacency_[b].push_back(a);
  }
  edges_[{a, b}] = ab;
  edges_[{b, a}] = ba;
}

bool ExplicitEffortGraph::valid(VertexId a, VertexId b) const {
  const auto it = edges_.find({a, b});
  return it != edges_.end() && it->second.invalidRanks.empty();
}

std::vector<std::pair<VertexId, VertexId>> ExplicitEffortGraph::directedEdges() const {
  std::vector<std::pair<VertexId, VertexId>> out;
  for (const auto& [pair, e] : edges_) out.push_back(pair);
  return out;
}

std::vector<int> ExplicitEffortGraph::rankEvaluations(VertexId a, VertexId b) const {
  const auto it = evaluations_.find({a, b});
  if (it != evaluations_.end()) return it->second;
  return std::vector<int>(static_cast<std::size_t>(edge(a, b).checks), 0);
}

double ExplicitEffortGraph::heuristicCost(VertexId a, VertexId b) {
  if (heuristic_) return heuristic_(a, b);
  const auto it = edges_.find({a, b});
  return it == edges_.end() ? 0.0 : it->second.cost;
}

double ExplicitEffortGraph::estimatedCost(VertexId a, VertexId b) {
  return estimate_ ? estimate_(a, b) : heuristicCost(a, b);
}

double ExplicitEffortGraph::trueCost(VertexId a, VertexId b) {
  const auto evaluated = rankEvaluations(a, b);
  if (std::any_of(evaluated.begin(), evaluated.end(), [](int n) { return n == 0; })) {
    ++uncheckedCostQueries_;
  }
  return edge(a, b).cost;
}

int ExplicitEffortGraph::fullChecks(VertexId a, VertexId b) {
  const auto it = edges_.find({a, b});
  return it == edges_.end() ? 1 : it->second.checks;
}

int ExplicitEffortGraph::check(VertexId a, VertexId b, int begin, int end) {
  const Edge& e = edge(a, b);
  log_.push_back({a, b, begin, end});
  if (begin < 0 || end > e.checks || begin >= end) {
    throw std::out_of_range("ExplicitEffortGraph::check: ranks outside [0, E)");
  }
  auto& evaluated = evaluations_[{a, b}];
  evaluated.resize(static_cast<std::size_t>(e.checks), 0);
  for (int rank = begin; rank < end; ++rank) {
    ++evaluated[static_cast<std::size_t>(rank)];
    if (std::find(e.invalidRanks.begin(), e.invalidRanks.end(), rank) != e.invalidRanks.end()) {
      return rank;
    }
  }
  return end;
}

}  // namespace btit::eitstar
