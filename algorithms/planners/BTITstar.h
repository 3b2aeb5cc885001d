// BTIT*: Bidirectional Tight Informed Trees (Wang, Mu, Shokouhi, Thein), as an OMPL planner.
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/datastructures/NearestNeighbors.h>

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "algorithms/btitstar/SearchGraph.h"

namespace btit::planners {

class MotionChecks;

/// BTIT* (paper, Alg. 1 and 2): batches of informed samples define an implicit random geometric
/// graph; on each batch a bidirectional heuristic search (btitstar::BidirectionalSearch, one loop
/// parameterised by direction) runs over it with non-lazy edge checks, the on-the-fly heuristic
/// update (C1), a pluggable termination policy (C2) and informed sampling (C3).
///
/// Departures from the authors' code (docs/BTIT_REFERENCE.md): edges are directed
/// (forward c*(x, n), backward c*(n, x)) with validity and cost cached per directed edge; a
/// found solution is never discarded (each batch's search starts from the incumbent and only
/// looks for cheaper paths); the returned path has no repeated state. Each batch runs its search
/// from the roots over the whole current graph instead of re-walking persistent trees: with
/// every edge result cached this reaches the same optimum on the graph without re-checking an
/// edge, and makes Theorem 1 testable against a Dijkstra oracle on the same graph.
///
/// Every component is an OMPL parameter (declareParam), so descriptors and `--set` reach it.
class BTITstar : public ompl::base::Planner {
 public:
  /// A planner for si; the objective must be the kinodynamic one (motionCost = c*).
  explicit BTITstar(const ompl::base::SpaceInformationPtr& si);
  ~BTITstar() override;

  /// Runs batches until ptc; reports every improvement to the problem definition.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Forgets samples, caches and the incumbent.
  void clear() override;
  /// Checks the problem (one start, a GoalState goal) and allocates samplers.
  void setup() override;
  /// Planner data: the vertices of the graph and the incumbent's edges.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Termination policy (btitstar::terminationPolicyNames()).
  void setTermination(const std::string& name);
  const std::string& getTermination() const { return termination_; }
  /// Component C1: "on" (key max(f, 2g)) or "off" (key f).
  void setHeuristicUpdate(const std::string& value);
  std::string getHeuristicUpdate() const { return heuristicUpdate_ ? "on" : "off"; }
  /// Component C3: "informed" or "uniform".
  void setSampling(const std::string& value);
  std::string getSampling() const { return informedSampling_ ? "informed" : "uniform"; }
  /// Neighbours: "r-disc" or "k-nearest".
  void setConnection(const std::string& value);
  std::string getConnection() const { return useKNearest_ ? "k-nearest" : "r-disc"; }
  /// Samples added per batch (>= 1).
  void setSamplesPerBatch(unsigned int samples);
  unsigned int getSamplesPerBatch() const { return samplesPerBatch_; }
  /// Rewire factor eta >= 1 of the connection radius or k.
  void setRewireFactor(double factor);
  double getRewireFactor() const { return rewireFactor_; }
  /// States checked along each edge's trajectory (>= 1; the paper: 200), in bisection order
  /// through planners::MotionChecks.
  void setCollisionStates(unsigned int states);
  unsigned int getCollisionStates() const { return collisionStates_; }
  /// Prune samples that cannot improve the incumbent when it improves.
  void setPruning(bool prune) { prune_ = prune; }
  bool getPruning() const { return prune_; }

  /// Stop solve() after this many batches (0: no limit), for deterministic tests and
  /// fixed-sample-set experiments.
  void setMaxBatches(unsigned int batches) { maxBatches_ = batches; }
  unsigned int getMaxBatches() const { return maxBatches_; }
  /// Neighbourhood radius (r-disc) and k (k-nearest) of the last batch's graph.
  double lastRadius() const { return lastRadius_; }
  unsigned int lastK() const { return lastK_; }
  /// Number of graph vertices (start, goal and samples).
  std::size_t vertexCount() const { return vertices_.size(); }
  /// State of graph vertex i (0: start, 1: goal).
  const ompl::base::State* vertexState(std::size_t i) const { return vertices_[i].state; }

  /// Incumbent cost (infinity before the first solution).
  double bestCost() const { return bestCost_; }

 private:
  class Graph;
  struct Vertex {
    ompl::base::State* state = nullptr;
    double costToGoal = 0.0;    // h_F = c*(x, goal)
    double costFromStart = 0.0; // h_B = c*(start, x)
  };

  void addBatch(const ompl::base::PlannerTerminationCondition& ptc);
  // One search over the current graph; complete: every pair of vertices is an edge.
  void search(const ompl::base::PlannerTerminationCondition& ptc, bool complete);
  void prune();
  double neighbourhoodRadius() const;
  unsigned int neighbourhoodK() const;
  double densityCount() const;
  void recordImprovement(double cost, const std::vector<btitstar::VertexId>& path);

  // Parameters (with the paper's defaults).
  std::string termination_ = "first-intersection-then-meet";
  bool heuristicUpdate_ = true;
  bool informedSampling_ = true;
  bool useKNearest_ = false;
  unsigned int samplesPerBatch_ = 100;
  double rewireFactor_ = 1.001;
  bool prune_ = true;
  unsigned int collisionStates_ = 200;
  unsigned int maxBatches_ = 0;
  bool rootsSearched_ = false;
  double lastRadius_ = 0.0;
  unsigned int lastK_ = 0;

  ompl::base::OptimizationObjectivePtr opt_;
  // The graph: vertices[0] is the start, vertices[1] the goal.
  std::vector<Vertex> vertices_;
  std::shared_ptr<ompl::NearestNeighbors<btitstar::VertexId>> nearest_;
  ompl::base::InformedSamplerPtr informedSampler_;
  ompl::base::StateSamplerPtr uniformSampler_;
  std::unique_ptr<Graph> graph_;
  std::unique_ptr<MotionChecks> checks_;  // made in setup() (needs si's motion validator)

  double bestCost_;
  double prunedAt_;
  std::vector<ompl::base::State*> bestPath_;

  // Progress counters.
  std::uint64_t iterations_ = 0;
  std::uint64_t batches_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t expansions_ = 0;
  std::uint64_t edgesEvaluated_ = 0;
  std::uint64_t collisionChecks_ = 0;
  std::uint64_t steeringEvaluations_ = 0;
  std::uint64_t terminationChecks_ = 0;
};

}  // namespace btit::planners
