// An explicit EffortGraph, the test fixture of the EIT* search core: given vertices, symmetric
// adjacency, and per directed edge a cost, a check count and the ranks at which it is invalid.
#pragma once

#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "algorithms/eitstar/EffortGraph.h"

namespace btit::eitstar {

/// A fixed graph with deterministic validity. Both directions of a connected pair are separate
/// directed edges with their own cost, E and invalid ranks. The heuristic defaults to the true
/// cost on edges and 0 elsewhere; tests that need h_s and h_g to be informative set their own
/// (it must be admissible and obey the triangle inequality). Every check call is logged.
class ExplicitEffortGraph : public EffortGraph {
 public:
  /// One directed edge a => b.
  struct Edge {
    double cost = 1.0;              ///< c(a => b) > 0
    int checks = 1;                 ///< E(a => b) >= 1
    std::vector<int> invalidRanks;  ///< ranks in [0, E) whose state is invalid (empty: valid)
  };

  /// A graph with vertexCount isolated vertices.
  explicit ExplicitEffortGraph(std::size_t vertexCount = 0);

  /// Adds a vertex; returns its id.
  VertexId addVertex();
  /// Sets the start vertices.
  void setStarts(std::vector<VertexId> starts) { starts_ = std::move(starts); }
  /// Sets the goal vertices.
  void setGoals(std::vector<VertexId> goals) { goals_ = std::move(goals); }
  /// Makes a and b neighbours, with the directed edges a => b and b => a.
  void connect(VertexId a, VertexId b, const Edge& ab, const Edge& ba);
  /// The directed edge a => b (the pair must be connected).
  Edge& edge(VertexId a, VertexId b) { return edges_.at({a, b}); }
  const Edge& edge(VertexId a, VertexId b) const { return edges_.at({a, b}); }
  /// Whether a => b is an edge with no invalid rank.
  bool valid(VertexId a, VertexId b) const;
  /// Every connected directed pair, in order.
  std::vector<std::pair<VertexId, VertexId>> directedEdges() const;
  /// Replaces the admissible estimate h^(a => b) (default: c on edges, 0 elsewhere).
  void setHeuristic(std::function<double(VertexId, VertexId)> heuristic) {
    heuristic_ = std::move(heuristic);
  }
  /// Replaces the best estimate e^(a => b) (default: the admissible one).
  void setEstimate(std::function<double(VertexId, VertexId)> estimate) {
    estimate_ = std::move(estimate);
  }

  /// One call to check().
  struct CheckCall {
    VertexId a, b;
    int begin, end;
  };
  /// Every check() call so far.
  const std::vector<CheckCall>& checkLog() const { return log_; }
  /// How many times each rank of a => b was evaluated.
  std::vector<int> rankEvaluations(VertexId a, VertexId b) const;
  /// Number of trueCost() calls on edges not every rank of which was checked (must stay 0).
  int uncheckedCostQueries() const { return uncheckedCostQueries_; }

  std::size_t vertexCount() const override { return adjacency_.size(); }
  const std::vector<VertexId>& starts() const override { return starts_; }
  const std::vector<VertexId>& goals() const override { return goals_; }
  const std::vector<VertexId>& neighbours(VertexId v) override { return adjacency_[v]; }
  double heuristicCost(VertexId a, VertexId b) override;
  double estimatedCost(VertexId a, VertexId b) override;
  double trueCost(VertexId a, VertexId b) override;
  int fullChecks(VertexId a, VertexId b) override;
  int check(VertexId a, VertexId b, int begin, int end) override;

 private:
  std::vector<std::vector<VertexId>> adjacency_;
  std::map<std::pair<VertexId, VertexId>, Edge> edges_;
  std::map<std::pair<VertexId, VertexId>, std::vector<int>> evaluations_;
  std::vector<VertexId> starts_, goals_;
  std::function<double(VertexId, VertexId)> heuristic_, estimate_;
  std::vector<CheckCall> log_;
  int uncheckedCostQueries_ = 0;
};

}  // namespace btit::eitstar
