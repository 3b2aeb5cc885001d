// BTIT*: Bidirectional Tight Informed Trees (Wang, Mu, Shokouhi, Thein), as an OMPL planner.
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/samplers/InformedStateSampler.h>

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "algorithms/btitstar/BidirectionalSearch.h"
#include "algorithms/btitstar/SearchGraph.h"
#include "algorithms/btitstar/SearchModes.h"
#include "algorithms/planners/RandomGeometricGraph.h"
#include "common/SearchEvents.h"

namespace btit::planners {

class MotionChecks;

/// BTIT* (paper, Alg. 1 and 2): batches of informed samples define an implicit random geometric
/// graph (planners::RandomGeometricGraph, shared with EIT*); on each batch a bidirectional
/// heuristic search (btitstar::BidirectionalSearch, one loop parameterised by direction) runs
/// over it with the on-the-fly heuristic update (C1), a pluggable termination policy (C2) and
/// informed sampling (C3).
///
/// Departures from the authors' code (docs/BTIT_REFERENCE.md): edges are directed (forward
/// c*(x, n), backward c*(n, x)), each costed once per arc list and checked once; a found
/// solution is never discarded (each batch's search starts from the incumbent and only looks
/// for cheaper paths); the returned path has no repeated state; k-nearest neighbour sets are
/// symmetrised, so both searches see one graph. tree_reuse = persist (the paper's, the
/// default) keeps one search whose trees carry over from batch to batch; restart searches each
/// batch's graph from the roots (with every edge result cached, the same optimum). Edges are
/// checked eagerly (the paper's) or lazily (only on a candidate solution); the planner reports
/// only paths whose every edge was checked valid.
///
/// Every component is an OMPL parameter (declareParam), so descriptors and `--set` reach it.
class BTITstar : public ompl::base::Planner {
 public:
  /// A planner for si; the objective must be the kinodynamic one (motionCost = c*).
  explicit BTITstar(const ompl::base::SpaceInformationPtr& si);
  ~BTITstar() override;

  /// Runs batches until ptc; reports every improvement to the problem definition.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// OMPL's other overloads (solve(seconds), solve(condition, period)) on this type too.
  using ompl::base::Planner::solve;
  /// Forgets samples, caches and the incumbent.
  void clear() override;
  /// Checks the problem (one start, a GoalState goal) and allocates samplers.
  void setup() override;
  /// Planner data: the vertices of the graph and the incumbent's edges.
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Termination policy, a registered name (btitstar::terminationPolicies()).
  void setTermination(const std::string& name);
  const std::string& getTermination() const { return termination_; }
  /// Component C1: "on" (key max(f, 2g)) or "off" (key f).
  void setHeuristicUpdate(const std::string& value);
  std::string getHeuristicUpdate() const { return heuristicUpdate_ ? "on" : "off"; }
  /// Component C3, a sampling strategy of planners::samplingStrategies() ("informed",
  /// "uniform"); takes effect at the next setup().
  void setSampling(const std::string& value);
  std::string getSampling() const;
  /// Neighbours, a connection strategy of planners::connectionStrategies() ("r-disc",
  /// "k-nearest").
  void setConnection(const std::string& value);
  std::string getConnection() const;
  /// The r-disc radius constant: "prm-star" (PRM*'s, the 2 outside the root, as OMPL's BIT*)
  /// or "reference" (the authors' code: the 2 inside the root, a smaller radius).
  void setRadius(const std::string& value);
  std::string getRadius() const { return referenceRadius_ ? "reference" : "prm-star"; }
  /// Tree reuse across batches: "persist" (the paper's) or "restart".
  void setTreeReuse(const std::string& value);
  std::string getTreeReuse() const;
  /// Edge evaluation: "eager" (the paper's: an edge is checked when it would improve g) or
  /// "lazy" (the edges of a candidate solution are checked when it would be accepted).
  void setEdgeEvaluation(const std::string& value);
  std::string getEdgeEvaluation() const;
  /// Initial heuristic inflation factor e >= 1 of the search keys (1: none). A batch's search
  /// with a sound policy then returns at most e times the batch's optimum.
  void setInflation(double factor);
  double getInflation() const { return inflation_; }
  /// ABIT*'s inflation factor parameter p >= 0: when p > 0 the search on q samples uses the
  /// factor min(inflation, 1 + p / q), relaxed batch by batch towards 1; 0 keeps inflation.
  void setInflationFactorParameter(double parameter);
  double getInflationFactorParameter() const { return inflationParameter_; }
  /// The inflation factor the next batch's search uses.
  double batchInflation() const;
  /// Samples added per batch (>= 1).
  void setSamplesPerBatch(unsigned int samples);
  unsigned int getSamplesPerBatch() const { return samplesPerBatch_; }
  /// Rewire factor eta >= 1 of the connection radius or k.
  void setRewireFactor(double factor);
  double getRewireFactor() const { return rewireFactor_; }
  /// States checked along each edge's trajectory (>= 1; the paper: 200), in bisection order
  /// through planners::MotionChecks, on btit's kinodynamic adapter. On any other space the
  /// space's validity-checking resolution decides (validSegmentCount per edge, as OMPL's
  /// DiscreteMotionValidator) and this value is not used.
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
  double lastRadius() const { return rgg_ ? rgg_->radius() : 0.0; }
  unsigned int lastK() const { return rgg_ ? rgg_->k() : 0; }
  /// Number of vertex ids handed out (start 0, goal 1, samples; pruned ones included).
  std::size_t vertexCount() const;
  /// Number of live (unpruned) vertices.
  std::size_t liveVertexCount() const;
  /// State of graph vertex i (0: start, 1: goal); nullptr when pruned.
  const ompl::base::State* vertexState(std::size_t i) const;
  /// The current graph's neighbours of vertex i (symmetric), for oracles in tests.
  std::vector<btitstar::VertexId> neighboursOf(std::size_t i) const;

  /// Incumbent cost (infinity before the first solution).
  double bestCost() const { return bestCost_; }
  /// Sends the run's events to events (`btit plan --record`, docs/RECORDING.md): the graph's
  /// vertices, batches and pruning, and every event of the searches. Null (the default): none,
  /// at no cost. events must outlive the calls of solve() that use it.
  void setEvents(PlannerEvents* events);

 private:
  class Graph;

  bool addBatch(const ompl::base::PlannerTerminationCondition& ptc);
  void addHeuristics();
  // One search over the current graph (from the incumbent).
  void search(const ompl::base::PlannerTerminationCondition& ptc);
  void prune();
  void recordImprovement(double cost, const std::vector<btitstar::VertexId>& path,
                         std::uint64_t expansions);

  // Parameters (with the paper's defaults).
  std::string termination_ = "first-intersection-then-meet";
  bool heuristicUpdate_ = true;
  bool informedSampling_ = true;
  bool useKNearest_ = false;
  bool referenceRadius_ = false;
  btitstar::TreeReuse treeReuse_ = btitstar::TreeReuse::Persist;
  btitstar::EdgeEvaluation edgeEvaluation_ = btitstar::EdgeEvaluation::Eager;
  double inflation_ = 1.0;
  double inflationParameter_ = 0.0;
  unsigned int samplesPerBatch_ = 200;  // the paper's DI batch (experiments/defaults.json)
  double rewireFactor_ = 1.001;
  bool prune_ = true;
  unsigned int collisionStates_ = 200;
  unsigned int maxBatches_ = 0;
  bool rootsSearched_ = false;

  ompl::base::OptimizationObjectivePtr opt_;
  // The graph (vertex 0 the start, 1 the goal) and BTIT*'s heuristics per vertex id.
  std::unique_ptr<RandomGeometricGraph> rgg_;
  std::vector<double> costToGoal_;     // h_F = c*(x, goal)
  std::vector<double> costFromStart_;  // h_B = c*(start, x)
  std::unique_ptr<Graph> graph_;
  std::unique_ptr<MotionChecks> checks_;  // made in setup() (needs si's motion validator)
  std::unique_ptr<btitstar::BidirectionalSearch> search_;  // kept across batches (persist)
  const ompl::base::PlannerTerminationCondition* currentPtc_ = nullptr;
  // Whether the condition of the search in progress has fired (false outside a search).
  bool interrupted() const { return currentPtc_ != nullptr && (*currentPtc_)(); }

  PlannerEvents* events_ = nullptr;
  // Tells events_ about the vertices from first on (their states).
  void recordVertices(std::size_t first);

  double bestCost_;
  double prunedAt_;
  std::vector<ompl::base::State*> bestPath_;

  // Progress counters.
  std::uint64_t batches_ = 0;
  std::uint64_t expansions_ = 0;
  std::uint64_t edgesEvaluated_ = 0;
  std::uint64_t terminationChecks_ = 0;
  std::uint64_t lazyRepairs_ = 0;
  // Counters when the first solution was registered (batch 0: the direct root search).
  struct FirstSolutionCounters {
    std::uint64_t batches = 0;
    std::uint64_t samples = 0;
    std::uint64_t collisionChecks = 0;
    std::uint64_t steeringEvaluations = 0;
    std::uint64_t expansions = 0;  // vertex expansions of every search so far, both directions
  } atFirstSolution_;
  double terminationSeconds_ = 0.0;
};

}  // namespace btit::planners
