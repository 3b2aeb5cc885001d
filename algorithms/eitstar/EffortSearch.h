// EIT*'s two searches (EIT_SPEC Sec. 3) on an abstract EffortGraph, independent of OMPL: the
// reverse search (goals -> starts, sparse checks, restarts) and the forward search (starts ->
// goals, full checks, focal selection by effort), with their edge records.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "algorithms/eitstar/EffortGraph.h"
#include "algorithms/eitstar/Queues.h"
#include "common/SearchEvents.h"

namespace btit::eitstar {

/// Settings of a search (EIT_SPEC Sec. 4).
struct SearchOptions {
  /// Sparse level a batch starts with: the reverse search checks this many ranks per edge.
  int initialSparseLevel = 1;
  /// Suboptimality factor before the first solution (infinity: effort-greedy); it becomes 1 at
  /// the first solution when infinite.
  double initialEpsilon = kInfinity;
};

/// What one directed edge is known to be.
enum class EdgeStatus : std::uint8_t { Unknown, Whitelisted, Blacklisted };

/// The record of a directed edge a => b (EIT_SPEC Sec. 2, kept per ordered pair, Sec. 3.4 item 3).
struct EdgeRecord {
  EdgeStatus status = EdgeStatus::Unknown;  ///< validity known so far
  int checksDone = 0;                       ///< ranks [0, checksDone) checked (the maximum ever)
};

/// One reverse-search restart: the forward search found u => v invalid while v was u's reverse
/// parent; the sparse level became levelAfter.
struct Restart {
  VertexId u = kNoVertex;  ///< source of the invalid forward edge
  VertexId v = kNoVertex;  ///< its target, u's reverse parent
  int levelAfter = 0;      ///< the sparse level after the restart
};

/// Counters of a search.
struct SearchCounters {
  std::uint64_t reverseSteps = 0;      ///< reverse-queue pops
  std::uint64_t forwardSteps = 0;      ///< forward-queue pops
  std::uint64_t stateChecks = 0;       ///< ranks checked (graph.check work)
  std::uint64_t edgesWhitelisted = 0;  ///< edges found valid at every rank
  std::uint64_t edgesBlacklisted = 0;  ///< edges found invalid
};

/// EIT*'s searches over graph. The owner drives it: startBatch() after the graph changes (and
/// once at the start), then iterate() until it returns NeedsBatch; the owner then grows the
/// graph (optionally after prune()) and calls startBatch() again. The forward tree, the edge
/// records and the incumbent persist across batches; the reverse tree is rebuilt each batch.
class EffortSearch {
 public:
  /// What iterate() did.
  enum class Step { Reverse, Forward, NeedsBatch };
  /// Called with the cost and the vertex path (start first) of each improvement.
  using SolutionCallback = std::function<void(double cost, const std::vector<VertexId>& path)>;

  /// A search over graph (which must outlive it).
  EffortSearch(EffortGraph& graph, SearchOptions options = {});

  /// Sets the improvement callback.
  void setSolutionCallback(SolutionCallback callback) { onSolution_ = std::move(callback); }
  /// Sends the searches' events to events (docs/RECORDING.md; null, the default: none). Forward
  /// is the forward tree, Backward the reverse tree; an "expansion" is an edge taken from a
  /// queue (its source, that source's g or h^_r, the edge's lower bound or k1); an edge check
  /// is reported when it found the edge invalid or completed it valid (a sparse check that
  /// passed is not); reaching a goal more cheaply is a meeting.
  void setEvents(SearchEvents* events) { events_ = events; }
  /// Adopts new vertices, resets the sparse level, restarts the reverse search and reseeds the
  /// forward queue from the starts (EIT_SPEC Sec. 3.2 improveApproximation).
  void startBatch();
  /// One step: reverse if continueReverse(), else forward if continueForward(), else nothing
  /// (NeedsBatch).
  Step iterate();
  /// EIT_SPEC Sec. 3.1 continueReverse.
  bool continueReverse();
  /// EIT_SPEC Sec. 3.1 continueForward: a queued edge's lower bound beats the incumbent.
  bool continueForward() const;

  /// Vertices (not starts, goals, or on the incumbent path) with h_s + h_g > c_best; they are
  /// detached from the forward tree (their descendants lose their g) and never expanded again.
  std::vector<VertexId> prune();

  /// Incumbent cost c_best (infinity before the first solution).
  double bestCost() const { return bestCost_; }
  /// The incumbent's vertex path, start first (empty before the first solution).
  const std::vector<VertexId>& bestPath() const { return bestPath_; }
  /// The current suboptimality factor.
  double epsilon() const { return epsilon_; }
  /// The current sparse level (ranks per reverse-edge check).
  int sparseLevel() const { return sparseLevel_; }
  /// Every restart so far, in order.
  const std::vector<Restart>& restarts() const { return restarts_; }
  /// Counters.
  const SearchCounters& counters() const { return counters_; }
  /// Vertices adopted so far (ids below this have search state).
  std::size_t vertexCount() const { return vertices_.size(); }
  /// Batches started.
  std::uint64_t batches() const { return batches_; }

  /// Cost-to-come g(v) in the forward tree (infinity outside it).
  double costToCome(VertexId v) const { return vertices_[v].g; }
  /// Forward parent of v (kNoVertex for roots and vertices outside the tree).
  VertexId forwardParent(VertexId v) const { return vertices_[v].forwardParent; }
  /// Whether v has a vertex in the current reverse tree.
  bool inReverseTree(VertexId v) const { return vertices_[v].reverseTag == reverseTag_; }
  /// Whether v's reverse vertex is closed in the current reverse search.
  bool reverseClosed(VertexId v) const { return vertices_[v].closedTag == reverseTag_; }
  /// Reverse parent of v (kNoVertex outside the reverse tree and at goals).
  VertexId reverseParent(VertexId v) const {
    return inReverseTree(v) ? vertices_[v].reverseParent : kNoVertex;
  }
  /// Admissible cost-to-go h^_r(v) of the reverse tree (infinity outside it).
  double reverseCostToGo(VertexId v) const {
    return inReverseTree(v) ? vertices_[v].hr : kInfinity;
  }
  /// Effort-to-go f_r(v) of the reverse tree (infinity outside it).
  double reverseEffortToGo(VertexId v) const {
    return inReverseTree(v) ? vertices_[v].fr : kInfinity;
  }
  /// A priori h_s(v) and h_g(v).
  double costFromStarts(VertexId v) const { return vertices_[v].hs; }
  double costToGoals(VertexId v) const { return vertices_[v].hg; }
  /// The record of a => b (Unknown, 0 checks when never checked).
  EdgeRecord record(VertexId a, VertexId b) const;
  /// Bookkeeping invariants (EIT_SPEC Sec. 6 item 10): queue indices agree with their maps and
  /// every non-start forward vertex has g = g(parent) + edge cost. Describes the first failure.
  bool consistent(std::string* failure = nullptr) const;
  /// The neighbours a search expands v to: the graph's neighbours plus v's forward parent and
  /// children (which may come from earlier batches); symmetric. Valid until the next call.
  const std::vector<VertexId>& adjacency(VertexId v);

 private:
  struct Vertex {
    bool known = false;  // a priori values computed
    bool alive = true;
    bool start = false;
    bool goal = false;
    double hs = kInfinity, hg = kInfinity, fs = kInfinity;
    double g = kInfinity;
    VertexId forwardParent = kNoVertex;
    double parentCost = 0.0;
    std::vector<VertexId> children;
    double hr = kInfinity, er = kInfinity, fr = kInfinity;
    VertexId reverseParent = kNoVertex;
    std::uint64_t reverseTag = 0, closedTag = 0;
  };

  void adopt();
  void reverseStep();
  void forwardStep();
  void restartReverse();
  void rebuildForwardKeys();
  std::size_t expandReverse(VertexId s, VertexId exclude, bool filter);
  void expandForward(VertexId v, VertexId exclude);
  ForwardKeys forwardKeys(VertexId u, VertexId v);
  void refreshForwardInto(VertexId v);
  double remaining(VertexId a, VertexId b);
  bool checkedValid(VertexId a, VertexId b, int level, SearchSide side);
  void updateSolution(VertexId goal);
  void detach(VertexId v);
  void forwardInsert(VertexId u, VertexId v, const ForwardKeys& keys);
  void forwardErase(VertexId u, VertexId v);
  void close(VertexId v);
  bool blacklisted(VertexId a, VertexId b) const;

  EffortGraph& graph_;
  SearchOptions options_;
  SolutionCallback onSolution_;
  SearchEvents* events_ = nullptr;
  std::vector<Vertex> vertices_;
  std::unordered_map<std::uint64_t, EdgeRecord> records_;
  ForwardQueue forward_;
  ReverseQueue reverse_;
  std::uint64_t reverseTag_ = 0;
  std::uint64_t batches_ = 0;
  int sparseLevel_;
  double epsilon_;
  double bestCost_ = kInfinity;
  std::vector<VertexId> bestPath_;
  std::vector<Restart> restarts_;
  SearchCounters counters_;
  std::vector<VertexId> adjacency_;  // adjacency()'s buffer
  std::size_t openTargets_ = 0;      // queued forward edges whose target is not reverse-closed
};

}  // namespace btit::eitstar
