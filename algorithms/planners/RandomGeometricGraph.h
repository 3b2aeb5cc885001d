// The random geometric graph (RGG) of btit's batch planners (BTIT*, EIT*): the samples, the
// batches that add them, the neighbourhood of each batch, pruning, and the per-ordered-pair
// records (costs, checks) that the searches read through their own graph interfaces.
#pragma once

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/datastructures/NearestNeighbors.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "algorithms/planners/VertexMap.h"

namespace btit::algorithms::kinodynamic {
class KinodynamicStateSpace;
}

namespace btit::planners {

class MotionChecks;

/// The batch-wise random geometric graph both of btit's informed-trees planners search.
///
/// Vertices are the roots (starts and goals, added by the planner) and the samples of the
/// batches. Each vertex has a stable id: ids are handed out in order and never reused; a pruned
/// vertex becomes a tombstone (its state is freed, state(id) is nullptr, it appears in no
/// neighbour set), so a search that keeps per-vertex data across batches stays consistent.
///
/// A batch is drawn (sampleBatch: informed or uniform, every draw bounded) and committed
/// (commitBatch); committing fixes the batch's graph: the r-disc radius from the informed
/// measure, or k from the number of states, and a new neighbourhood generation. Neighbour sets
/// are symmetric in both modes: r-disc by itself, k-nearest by symmetrisation (y is a neighbour
/// of x when either is among the other's k nearest), so a forward and a backward search over
/// the same batch see one graph, whose transpose is itself. Before the first batch the graph is
/// complete (useCompleteGraph): every pair of live vertices, so the direct root edges are tried.
///
/// Per ordered pair (a, b), for the directed motion a -> b: the admissible cost estimate
/// h^(a, b), the true cost c(a, b), and the check record (how many ranks of the edge's
/// MotionChecks order are known valid, whether one was found invalid). An edge's number of
/// ranks N is MotionChecks::statesPerEdge(a, b): fixed on btit's kinodynamic adapter, the
/// space's validity-checking resolution per edge in any other OMPL program; a record is
/// complete when its valid ranks reach that edge's N. Costs asked through heuristicCost and
/// trueCost are computed once (edgeCost computes without a record, for a caller that keeps its
/// costs); ranks are checked once. Records of pruned vertices are dropped.
class RandomGeometricGraph {
 public:
  /// Vertex identifier (the same type as the search cores' VertexId).
  using VertexId = std::uint32_t;
  /// "No vertex".
  static constexpr VertexId kNoVertex = std::numeric_limits<VertexId>::max();

  /// What is known about one directed edge a -> b.
  struct EdgeRecord {
    double heuristic = std::numeric_limits<double>::quiet_NaN();  ///< h^(a, b); NaN: not yet
    double cost = std::numeric_limits<double>::quiet_NaN();       ///< c(a, b); NaN: not yet
    int validRanks = 0;    ///< ranks [0, validRanks) of a -> b were checked and are valid
    bool invalid = false;  ///< a checked rank was invalid
  };

  /// A graph over si's space with objective's costs; edges checked by checks (may be null until
  /// setChecks). informedSampling: draw from the objective's informed sampler (else si's
  /// uniform sampler). Throws std::runtime_error, saying why, when that sampler cannot be made
  /// (informedSamplerOf; a space without a sampler).
  RandomGeometricGraph(ompl::base::SpaceInformationPtr si,
                       ompl::base::OptimizationObjectivePtr objective,
                       const ompl::base::ProblemDefinitionPtr& problem, bool informedSampling);
  ~RandomGeometricGraph();
  RandomGeometricGraph(const RandomGeometricGraph&) = delete;
  RandomGeometricGraph& operator=(const RandomGeometricGraph&) = delete;

  /// Rewire factor eta >= 1 of the radius or k (takes effect at the next commit).
  void setRewireFactor(double factor) { rewireFactor_ = factor; }
  /// The BTIT* authors' smaller r-disc radius (referenceRdiscRadius) instead of PRM*'s (takes
  /// effect at the next commit).
  void setReferenceRadius(bool reference) { referenceRadius_ = reference; }
  /// k-nearest (symmetrised) instead of r-disc neighbours (takes effect at the next commit).
  void setUseKNearest(bool kNearest) { useKNearest_ = kNearest; }
  /// Whether neighbours are k-nearest.
  bool usesKNearest() const { return useKNearest_; }
  /// Whether batches are drawn from the informed sampler.
  bool informedSampling() const { return informedSampling_; }
  /// The edge checks (N states per edge by rank); records are kept per check object, so
  /// replacing it forgets every check record.
  void setChecks(MotionChecks* checks);

  /// Adds a root (start or goal; the graph takes ownership of state); roots are never pruned
  /// and count as states of the density.
  VertexId addRoot(ompl::base::State* state);
  /// Number of ids handed out (tombstones included).
  std::size_t vertexCount() const { return states_.size(); }
  /// Number of live vertices (roots and unpruned samples).
  std::size_t liveCount() const { return live_; }
  /// State of vertex v; nullptr for a tombstone.
  const ompl::base::State* state(VertexId v) const { return states_[v]; }
  /// Whether v is a root.
  bool isRoot(VertexId v) const { return roots_[v]; }

  /// Draws samples into the pending batch until it holds m, at most 10 m draws per batch
  /// (each informed draw is bounded by the sampler, so a nearly empty informed set gives a
  /// smaller batch, never a hang). A draw is kept when it is valid (si->isValid) and admit(state)
  /// accepts it (empty admit: every valid draw). ptc is checked before every draw; returns false
  /// when it fired (the pending samples stay for the next call), true when the batch is ready.
  bool sampleBatch(unsigned int m, double bestCost,
                   const ompl::base::PlannerTerminationCondition& ptc,
                   const std::function<bool(const ompl::base::State*)>& admit = {});
  /// Number of samples waiting in the pending batch.
  std::size_t pendingCount() const { return pending_.size(); }
  /// Adds the pending samples as vertices (returns their ids), and fixes the batch's graph:
  /// radius and k from bestCost's informed measure and the density count, a new neighbourhood.
  std::vector<VertexId> commitBatch(double bestCost);
  /// The complete graph over the live vertices (before any batch: the roots).
  void useCompleteGraph();

  /// Tombstones every non-root vertex for which pruned(v) holds; returns their ids.
  std::vector<VertexId> prune(const std::function<bool(VertexId)>& pruned);
  /// Tombstones the given (non-root, live) vertices.
  void remove(const std::vector<VertexId>& vertices);

  /// The neighbours of live vertex v in the current graph: symmetric, never v, no tombstones.
  /// Cached per vertex until the next commit.
  const std::vector<VertexId>& neighbours(VertexId v);
  /// Neighbourhood radius of the current graph (infinity: complete graph).
  double radius() const { return radius_; }
  /// k of the current graph (k-nearest; the vertex count for the complete graph).
  unsigned int k() const { return k_; }
  /// The n of the radius: informed sampling, the live vertices (all inside the informed set
  /// whose measure is used); uniform sampling, every committed sample plus the roots, pruned
  /// ones included, because the measure is the whole space's: the kept samples are the draws of
  /// one uniform process that fall in the informed set, so counting only them would understate
  /// the density and inflate the radius after each pruning.
  double densityCount() const;
  /// Changes whenever a neighbour set may have changed (commit, complete graph, removal): a
  /// caller may cache what it derives from neighbours() under this version.
  std::uint64_t version() const { return version_; }
  /// Committed batches.
  std::uint64_t batches() const { return batches_; }
  /// Samples committed so far (pruned ones included).
  std::uint64_t samples() const { return samples_; }

  /// The record of a -> b (created empty when new).
  EdgeRecord& record(VertexId a, VertexId b);
  /// Number of directed pairs with a record (records of pruned vertices are dropped); counts
  /// every vertex's table (for tests and measurements).
  std::size_t recordCount() const;
  /// The record of a -> b, or nullptr when nothing is known.
  const EdgeRecord* findRecord(VertexId a, VertexId b) const;
  /// Admissible estimate h^(a, b), computed once (objective->motionCostHeuristic).
  double heuristicCost(VertexId a, VertexId b);
  /// True cost c(a, b), computed once (objective->motionCost; when the objective's heuristic is
  /// its cost, the same value as heuristicCost).
  double trueCost(VertexId a, VertexId b);
  /// c(a, b) for a caller that keeps the cost itself (BTIT*'s arc lists): computed (the same
  /// value as trueCost), neither read from nor kept in a record. Why: a record costs an
  /// insertion into a's table and b's partner list (page faults as they grow), and once the
  /// arc lists kept their costs across batches, only 0.15% (lab_dir) and 1.4% (lab_lq) of the
  /// records made for a cost were ever read again, while making them took 9% and 17% of
  /// BTIT*'s time; looking a record up first cost 5% for those few hits. The steering model's
  /// cache answers most repeated asks. Counted as a steering evaluation.
  double edgeCost(VertexId a, VertexId b);
  /// N(a, b), the number of ranks of a -> b (MotionChecks::statesPerEdge(from, to)); needs
  /// the checks set.
  int statesPerEdge(VertexId a, VertexId b) const;
  /// Checks ranks [begin, end) of a -> b through the checks; extends the record when the range
  /// starts where the known-valid prefix ends. Returns the first invalid rank, or end.
  int checkRanks(VertexId a, VertexId b, int begin, int end);
  /// Validity of a -> b over all N(a, b) ranks, checking only ranks not yet known (each rank once).
  bool checkFully(VertexId a, VertexId b);
  /// What is known about a -> b's validity without checking: true when every rank is known
  /// valid, false when one was invalid, nothing otherwise.
  std::optional<bool> knownValidity(VertexId a, VertexId b) const;

  /// Steering evaluations made for costs and heuristics.
  std::uint64_t steeringEvaluations() const { return steeringEvaluations_; }
  /// Edges checked to the end (checkFully calls that had to check something).
  std::uint64_t edgeChecks() const { return edgeChecks_; }
  /// Nearest-neighbour queries made.
  std::uint64_t nearestCalls() const { return nearestCalls_; }
  /// k-nearest connections: v's own list of nearest vertices as the last commit left it, nearest
  /// first (v itself included); its first k() + 1 make v's k-nearest set. For tests.
  std::vector<VertexId> nearestList(VertexId v) const;
  /// Draws made by sampleBatch (valid or not).
  std::uint64_t draws() const { return draws_; }

  /// Frees every state and forgets everything (parameters stay).
  void clear();

 private:
  struct Near {
    std::uint64_t generation = 0;  // graph the set belongs to (0: none)
    double radius = -1.0;          // its r-disc radius (infinity: complete; < 0: k-nearest)
    std::size_t limit = 0;         // ids below this existed when it was computed
    std::vector<VertexId> ids;
    // dist[k]: the distance to ids[k], or empty (not known: k-nearest, complete and GNAT sets
    // until a later batch re-tests them). An r-disc set re-tested after a batch reads the
    // distances of its old members from here instead of computing them again (perf: 8% of a
    // 2 s BTIT* run on lab_dir went into those distances).
    std::vector<double> dist;
  };

  // One vertex's nearest vertices (itself first), nearest first, kept across batches for
  // k-nearest connections: the members are the members.size() nearest live vertices among the
  // ids below knnLimit_ (all of them when fewer, complete). A pruned member leaves the list, which
  // keeps the property for one fewer; vertices added since can only enter where they are nearer
  // than the last member.
  struct Nearest {
    struct Member {
      double distance;
      VertexId id;
    };
    std::vector<Member> members;
    bool complete = false;  // every live vertex below knnLimit_ is a member
  };

  VertexId addVertex(ompl::base::State* state, bool root);
  /// The space's distance between two vertices (on the kinodynamic space from values_).
  double distance(VertexId a, VertexId b) const;
  void symmetriseKNearest();
  void rebuildNearest();
  void forget(const std::vector<VertexId>& removed);

  ompl::base::SpaceInformationPtr si_;
  ompl::base::OptimizationObjectivePtr objective_;
  bool informedSampling_;
  bool heuristicIsCost_ = false;
  double rewireFactor_ = 1.001;
  bool useKNearest_ = false;
  MotionChecks* checks_ = nullptr;
  ompl::base::InformedSamplerPtr informedSampler_;
  ompl::base::StateSamplerPtr uniformSampler_;
  std::shared_ptr<ompl::NearestNeighbors<VertexId>> nearest_;

  std::vector<ompl::base::State*> states_;
  // On btit's kinodynamic space: every vertex's values, n per vertex, in id order (kept for
  // tombstones too). The neighbour queries measure distances here: through states_ each
  // distance followed two pointers to two heap blocks, and those distances took 15% of a
  // 150-batch lab_dir plan (perf). The same bits (KinodynamicStateSpace::distance).
  const algorithms::kinodynamic::KinodynamicStateSpace* space_ = nullptr;
  std::vector<double> values_;
  std::size_t valuesPerState_ = 0;
  std::vector<bool> roots_;
  std::size_t live_ = 0;
  std::size_t rootCount_ = 0;
  std::vector<ompl::base::State*> pending_;
  std::vector<Near> near_;
  std::uint64_t generation_ = 1;
  std::uint64_t version_ = 1;
  bool complete_ = true;
  double radius_ = std::numeric_limits<double>::infinity();
  bool referenceRadius_ = false;
  unsigned int k_ = 0;
  // k-nearest lists of every vertex (Nearest), brought up to date at each commit; ids at or above
  // knnLimit_ were added since.
  std::vector<Nearest> knn_;
  std::size_t knnLimit_ = 0;
  // records_[a][b]: the record of a -> b. One small table per tail rather than one table of
  // every pair: a table rehashes all its entries when it grows, and one of every pair held
  // hundreds of thousands after a second on lab_dir, so one insertion stalled the planner for
  // 25-55 ms without a termination check; a table per vertex rehashes at most its degree.
  // Flat tables (VertexMap), as every arc a search looks at reads one.
  std::vector<VertexMap<EdgeRecord>> records_;
  // partners_[b]: the tails a of the records a -> b (each once): pruning drops the records of
  // its vertices in time proportional to their degree, not to the number of records (a sweep over
  // every record took tens of ms at a few thousand vertices, longer than the planner's budget
  // allows between termination checks).
  std::vector<std::vector<VertexId>> partners_;

  std::uint64_t batches_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t draws_ = 0;
  std::uint64_t steeringEvaluations_ = 0;
  std::uint64_t edgeChecks_ = 0;
  std::uint64_t nearestCalls_ = 0;
};

}  // namespace btit::planners
