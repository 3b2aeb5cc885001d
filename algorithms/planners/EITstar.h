// EIT*: Effort Informed Trees (Strub and Gammell, IJRR 2022), as btit's own OMPL planner, with
// directed edges (docs/EIT_SPEC.md).
#pragma once

#include <ompl/base/Planner.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/eitstar/EffortSearch.h"
#include "algorithms/planners/MotionChecks.h"
#include "algorithms/planners/RandomGeometricGraph.h"
#include "common/SearchEvents.h"

namespace btit::planners {

/// EIT* (EIT_SPEC Sec. 1-4): batches of informed samples form an edge-implicit random geometric
/// graph; a reverse search (goals -> starts, sparse checks, restarts) computes admissible
/// cost-to-go, best-estimate cost-to-go and effort-to-go, which a forward search (starts ->
/// goals, full checks, true costs) uses to find a first solution by least effort (epsilon =
/// infinity) and then to converge cost-ordered (epsilon = 1). The searches are
/// eitstar::EffortSearch; the samples, batches, neighbours and per-directed-edge records are the
/// shared planners::RandomGeometricGraph; this class owns starts, goals and the search and binds
/// them to OMPL.
///
/// Departures from upstream (EIT_SPEC Sec. 3.4 and 5): every record (cost, validity, checks
/// done) is per ordered pair; the reverse search runs on the exact transpose of the forward
/// graph (symmetric k-nearest adjacency); edges are checked along their steering trajectory by
/// MotionChecks, nested by rank, so sparse levels never extrapolate past the edge and full
/// validation checks each of the N states of TrajectoryMotionValidator exactly once; restarts
/// happen only when v is u's reverse parent; a rewire re-expands every changed vertex; the
/// neighbour constant e + e/d is a float; sampling is bounded and stops with the termination
/// condition. The returned path holds the graph vertices (each consecutive pair is a valid
/// steering edge): btit's consumers re-steer each segment, so it is not filled in with
/// trajectory states. Samples are never renumbered: a pruned vertex keeps its id and is freed.
class EITstar : public ompl::base::Planner {
 public:
  /// A planner for si.
  explicit EITstar(const ompl::base::SpaceInformationPtr& si);
  ~EITstar() override;

  /// Runs EIT* until ptc, the objective is satisfied, or (max_batches) the batch budget is used;
  /// resumes where the last call stopped.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// OMPL's other overloads (solve(seconds), solve(condition, period)) on this type too.
  using ompl::base::Planner::solve;
  /// Forgets samples, trees, caches, the incumbent; epsilon back to infinity, sparse level to
  /// its initial value.
  void clear() override;
  /// Same as clear() (single-query planner).
  void clearQuery() override { clear(); }
  /// Checks the problem (a goal that can be sampled) and allocates the sampler.
  void setup() override;
  /// Planner data: every vertex, and the forward tree's (validated, directed) edges.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Samples per batch m (1..10000).
  void setBatchSize(unsigned int size);
  unsigned int getBatchSize() const { return batchSize_; }
  /// Rewire factor eta of the radius or k (1.0..3.0).
  void setRewireFactor(double factor);
  double getRewireFactor() const { return rewireFactor_; }
  /// k-nearest (symmetrised) neighbours instead of r-disc.
  void setUseKNearest(bool useKNearest) {
    useKNearest_ = useKNearest;
    if (rgg_) rgg_->setUseKNearest(useKNearest);
  }
  bool getUseKNearest() const { return useKNearest_; }
  /// Prune states that cannot beat the incumbent before each batch.
  void setUseGraphPruning(bool prune) { prune_ = prune; }
  bool getUseGraphPruning() const { return prune_; }
  /// Report an approximate solution (the tree vertex of least h_g) when no exact one exists
  /// (find_approximate_solutions; off by default).
  void setTrackApproximateSolutions(bool track) { trackApproximate_ = track; }
  bool getTrackApproximateSolutions() const { return trackApproximate_; }
  /// Goals taken from the goal's sampler (1..1000).
  void setMaxNumberOfGoals(unsigned int goals);
  unsigned int getMaxNumberOfGoals() const { return maxGoals_; }
  /// Stop solve() after this many batches (0: no limit), for deterministic tests.
  void setMaxBatches(unsigned int batches) { maxBatches_ = batches; }
  unsigned int getMaxBatches() const { return maxBatches_; }
  /// Initial sparse level (>= 1): ranks a reverse edge check covers at first. Takes effect at
  /// the next setup() after clear(), like setSuboptimalityFactor.
  void setInitialSparseLevel(int level);
  /// Suboptimality factor before the first solution (>= 1; infinity: effort-greedy, the default).
  void setSuboptimalityFactor(double epsilon);

  /// Number of vertex ids handed out (pruned ones included).
  std::size_t vertexCount() const;
  /// State of vertex i, nullptr when pruned.
  const ompl::base::State* vertexState(std::size_t i) const;
  /// Whether vertex i is a start or a goal.
  bool isStart(std::size_t i) const { return vertices_[i].start; }
  bool isGoal(std::size_t i) const { return vertices_[i].goal; }
  /// The current graph's neighbours of vertex i (symmetric), for oracles in tests.
  std::vector<eitstar::VertexId> neighboursOf(std::size_t i) const;
  /// Incumbent cost (infinity before the first solution).
  double bestCost() const { return search_ ? search_->bestCost() : eitstar::kInfinity; }
  /// Radius (r-disc) and k (k-nearest) of the current batch's graph.
  double lastRadius() const;
  unsigned int lastK() const;
  /// The searches (for tests): epsilon, sparse level, restarts, records.
  const eitstar::EffortSearch& search() const { return *search_; }
  /// Batches committed.
  std::uint64_t batches() const { return batches_; }
  /// States per edge N of the edge checks (0: the space's resolution decides N per edge).
  int statesPerEdge() const { return checks_ ? checks_->statesPerEdge() : 0; }
  /// Sends the run's events to events (`btit plan --record`, docs/RECORDING.md): the graph's
  /// vertices, batches and pruning, and the searches' events (EffortSearch::setEvents). Null
  /// (the default): none. events must outlive the calls of solve() that use it.
  void setEvents(PlannerEvents* events);

 private:
  class Graph;
  struct Vertex {
    bool start = false;
    bool goal = false;
  };

  void createSearch();
  bool continueSolving(const ompl::base::PlannerTerminationCondition& ptc) const;
  bool addStartsAndGoals(const ompl::base::PlannerTerminationCondition& ptc);
  eitstar::VertexId addRoot(ompl::base::State* state, bool start, bool goal);
  bool improveApproximation(const ompl::base::PlannerTerminationCondition& ptc);
  void pruneGraph();
  void commitBatch();
  void recordImprovement(double cost, const std::vector<eitstar::VertexId>& path);
  ompl::base::PlannerStatus finish();

  // Parameters (EIT_SPEC Sec. 4 defaults).
  unsigned int batchSize_ = 100;
  double rewireFactor_ = 1.001;
  bool useKNearest_ = true;
  bool prune_ = true;
  bool trackApproximate_ = false;  // approximate solutions only when asked
  unsigned int maxGoals_ = 1;
  unsigned int maxBatches_ = 0;
  int initialSparse_ = 1;
  double initialEpsilon_ = eitstar::kInfinity;

  ompl::base::OptimizationObjectivePtr opt_;
  // The graph (samples, batches, neighbours, costs and checks per ordered pair), and EIT*'s
  // own marks per vertex id: which vertices are starts and goals.
  std::unique_ptr<RandomGeometricGraph> rgg_;
  std::vector<Vertex> vertices_;
  std::vector<eitstar::VertexId> starts_, goals_;
  std::unique_ptr<MotionChecks> checks_;
  std::unique_ptr<Graph> graph_;
  std::unique_ptr<eitstar::EffortSearch> search_;
  bool started_ = false;
  double prunedAt_ = eitstar::kInfinity;
  double minStartGoal_ = eitstar::kInfinity;
  std::vector<ompl::base::State*> bestPath_;
  PlannerEvents* events_ = nullptr;
  // Tells events_ about vertex v (its state).
  void recordVertex(eitstar::VertexId v);

  // Progress counters.
  mutable double bestCostShown_ = eitstar::kInfinity;
  mutable std::string bestCostText_;
  std::uint64_t iterations_ = 0;
  std::uint64_t batches_ = 0;
};

}  // namespace btit::planners
