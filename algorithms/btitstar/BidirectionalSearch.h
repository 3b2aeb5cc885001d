// The bidirectional heuristic search of BTIT* (paper, Alg. 1 l. 7-13 and Alg. 2) over one
// SearchGraph, with a pluggable termination policy (component C2) and the on-the-fly
// heuristic update (component C1).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

#include "algorithms/btitstar/SearchGraph.h"
#include "algorithms/btitstar/SearchModes.h"
#include "algorithms/btitstar/SearchState.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "common/SearchEvents.h"

namespace btit::btitstar {

/// Settings of one search; plain struct with defaults (the paper's where it has one).
struct SearchOptions {
  /// Termination policy by name (see terminationPolicyNames()); the paper's by default.
  std::string termination = "first-intersection-then-meet";
  /// Component C1: key max(f, 2g) when on, f when off; ties by smaller g either way.
  bool heuristicUpdate = true;
  /// Initial incumbent cost C0: the search only looks for paths cheaper than it (the planner
  /// passes its incumbent so a later batch only looks for improvements).
  double initialIncumbent = kInfinity;
  /// Skip successors whose key reaches C (MEET_SPEC Sec. 1 "Pruning"), unless the policy
  /// forbids it (mm).
  bool prune = true;
  /// Checked before every expansion and before every edge check (isValid; not before an edge
  /// whose validity the graph already knows, SearchGraph::knownValidity); returning true ends
  /// the search (the planner's termination condition). An expansion interrupted between two
  /// edge checks leaves only checked edges in the trees, so a later run() continues soundly.
  /// Empty: never abort.
  std::function<bool()> abort;
  /// Called at every improving meeting with its cost, its path (start .. goal) and the
  /// expansions of this run so far (SearchResult::totalExpansions); each is a valid path,
  /// since edges are validated before g is set.
  std::function<void(double, const std::vector<VertexId>&, std::size_t)> onImprovement;
  /// Record every expansion in SearchResult::expanded (for tests and analysis).
  bool recordExpansions = false;
  /// What one search object keeps between run()s: nothing (restart) or its trees (persist:
  /// the previous run's tree edges that are still arcs are re-walked without isValid).
  TreeReuse treeReuse = TreeReuse::Restart;
  /// When edges are checked: before g is set (eager, the paper's) or only on a candidate
  /// solution about to become the incumbent (lazy).
  EdgeEvaluation edgeEvaluation = EdgeEvaluation::Eager;
  /// Heuristic inflation e >= 1 in the queue keys (ABIT*-style): with the update on the key is
  /// g + max(e h, g), off g + e h; a sound policy then returns at most e times the optimum.
  /// InputError when below 1 or not finite.
  double inflation = 1.0;
  /// Lazy: repair the trees after a rejected candidate (default, measured cheaper) or re-run.
  LazyRecovery lazyRecovery = LazyRecovery::Repair;
  /// Receives every event of the search for a recording (expansions, edge checks, tree edges,
  /// meetings, incumbents, termination checks with what the policy compared); must outlive the
  /// search. Null (the default): nothing is recorded, and the expansion loop is the one
  /// compiled without any recording code.
  SearchEvents* events = nullptr;
};

/// One expansion: the side, the vertex and its g when it was expanded.
struct ExpansionRecord {
  Direction side = Direction::Forward;  ///< The search that expanded the vertex.
  VertexId vertex = kNoVertex;          ///< The expanded vertex.
  double costToCome = 0.0;              ///< g_side(vertex) at expansion.
};

/// Outcome and counters of one search.
struct SearchResult {
  /// Cost of the best path found, cheaper than the initial incumbent; infinity when the
  /// search found none (no path, or none cheaper than C0).
  double cost = kInfinity;
  /// That path as vertex ids from start to goal without repeated vertices; empty if none.
  std::vector<VertexId> path;
  /// Expansions per direction, indexed by index(d).
  std::array<std::size_t, 2> expansions{0, 0};
  /// Edge evaluations: number of SearchGraph::isValid calls.
  std::size_t edgesEvaluated = 0;
  /// Number of times the policy was asked whether to stop (before and after expansions).
  std::size_t terminationChecks = 0;
  /// Number of improving meetings (improvement callbacks).
  std::size_t improvements = 0;
  /// Why the search ended (StopReason::Aborted when the abort predicate ended it).
  StopReason stopReason = StopReason::QueuesEmpty;
  /// Wall time (steady clock) spent inside the termination policy's hooks, in seconds: every
  /// 8th call of each hook is timed and scaled by that hook's calls (clock reads are costly).
  double terminationSeconds = 0.0;
  /// Lazy evaluation: candidate solutions rejected because one of their edges was invalid (each
  /// one repaired or re-run, see SearchOptions::lazyRecovery).
  std::size_t lazyRepairs = 0;
  /// Searches run within this run(): 1, plus one per rejected candidate with LazyRecovery::Rerun.
  std::size_t lazySearches = 0;
  /// Lazy re-run: expansions of the searches that ended in a rejected candidate (included in
  /// expansions).
  std::size_t reRunExpansions = 0;
  /// Lazy repair: vertices whose g was reset because their tree path used an invalid edge.
  std::size_t repairedVertices = 0;
  /// Persist: arcs re-walked without isValid because they were edges of a previous run's tree.
  std::size_t reWalkedEdges = 0;
  /// Every expansion in order, when SearchOptions::recordExpansions is set.
  std::vector<ExpansionRecord> expanded;
  /// Total expansions over both directions.
  std::size_t totalExpansions() const { return expansions[0] + expansions[1]; }
};

/// The one search loop of BTIT*, written once and parameterised by Direction.
///
/// Loop (MEET_SPEC Sec. 2, Alg. 1 l. 7-13): take the tops of both queues (lazy deletion skips
/// closed and stale entries); stop when both are empty, or one is while C = inf; pick the side
/// with the smaller top key, on a tie the top with the smaller g, then Forward (MEET_SPEC
/// Sec. 1); ask the policy; expand.
/// Expansion (Alg. 2): close x; for each arc (x, y, c) with y open on D and g_D(x) + c < g_D(y):
/// prune if C < inf and key(y) >= C unless y is an improving meeting; validate the edge
/// (Alg. 2 l. 9; eager only, and not for a re-walked tree edge with persist); set g and parent
/// (l. 11-13); if g_Dbar(y) < inf test the meeting g_F(y) + g_B(y) < C (l. 14-17; lazy checks
/// the candidate's edges first); queue y. No reopening: heuristics are consistent.
class BidirectionalSearch {
 public:
  /// A search over graph with the given options; builds the named policy (InputError for an
  /// unknown name). The graph must outlive the search object.
  BidirectionalSearch(SearchGraph& graph, const SearchOptions& options);
  /// A search with a policy object supplied by the caller (options.termination is ignored).
  BidirectionalSearch(SearchGraph& graph, SearchOptions options,
                      std::unique_ptr<TerminationPolicy> policy);
  /// Runs the search of one batch and returns its result. May be called again after the graph
  /// grew (vertexCount() larger, ids stable, arcs added or gone): with TreeReuse::Restart each
  /// run starts from empty trees; with TreeReuse::Persist it re-queues the roots and re-walks
  /// the previous run's tree edges that are still arcs without calling isValid.
  SearchResult run();
  /// Sets the initial incumbent C0 of the next run() (per batch: the planner's best cost).
  void setInitialIncumbent(double c0) { options_.initialIncumbent = c0; }
  /// Sets the receiver of the next run()s' events (null: none; see SearchOptions::events).
  void setEvents(SearchEvents* events) { options_.events = events; }
  /// Sets the inflation factor of the next run() (per batch); InputError if < 1 or not finite.
  void setInflation(double e);
  /// The policy in use.
  const TerminationPolicy& policy() const { return *policy_; }
  /// The options in use.
  const SearchOptions& options() const { return options_; }

 private:
  struct QueueEntry {
    double key;
    double g;
    double h;
    std::uint64_t order;  // insertion order: leftover ties are FIFO (MEET_SPEC Sec. 6)
    VertexId vertex;
  };
  struct LaterEntry {
    bool operator()(const QueueEntry& a, const QueueEntry& b) const;
  };
  using Queue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, LaterEntry>;
  // How one expansion ended: go on, first intersection, or (lazy) a rejected candidate.
  enum class ExpansionEnd { Continue, FirstIntersection, CandidateRejected, Aborted };
  using Clock = std::chrono::steady_clock;
  // The policy hooks, each timed on its own sample of calls.
  enum Hook { kBegin, kQueued, kBefore, kStart, kSuccessor, kMeeting, kAfter, kHooks };
  // A clock read costs ~30 ns of CPU here (60-80 ns wall on a loaded machine; README), often
  // more than a policy hook,
  // so every call is counted but only one in kHookSamplePeriod of each hook is timed;
  // terminationSeconds scales each hook's timed share by its calls, after taking one clock
  // read's cost (readCost) off each timed call, which the interval also holds.
  static constexpr std::uint32_t kHookSamplePeriod = 8;
  struct HookClock {
    std::array<std::uint64_t, kHooks> calls{};
    std::array<std::uint64_t, kHooks> timed{};
    std::array<Clock::duration, kHooks> time{};
    double estimateSeconds() const;
    static Clock::duration readCost();
  };
  // Times the scope when this call of the hook falls in the sample.
  class HookTimer {
   public:
    HookTimer(HookClock& clock, Hook hook)
        : clock_(clock), hook_(hook), on_(clock.calls[hook]++ % kHookSamplePeriod == 0) {
      if (on_) {
        start_ = Clock::now();
      }
    }
    ~HookTimer() {
      if (on_) {
        clock_.time[hook_] += Clock::now() - start_;
        ++clock_.timed[hook_];
      }
    }
    HookTimer(const HookTimer&) = delete;
    HookTimer& operator=(const HookTimer&) = delete;

   private:
    HookClock& clock_;
    Hook hook_;
    bool on_;
    Clock::time_point start_{};
  };

  // One search from empty trees with incumbent C; false when (lazy) a candidate was rejected
  // and the search must be re-run with what it learned.
  bool search(double incumbent, SearchResult& result);
  // The start of search(): a fresh state with incumbent C, the policy begun, both roots queued.
  void beginSearch(double incumbent, SearchResult& result);
  // Fills choice with both queues' tops and the side to expand; the reason to stop instead
  // when both queues are empty, or one is while C = inf (Alg. 1 l. 4).
  std::optional<StopReason> chooseSide(SideChoice& choice);
  void queue(Direction d, VertexId v);
  const QueueEntry* top(Direction d);
  // kRecord: tell options_.events (chosen once per expansion, so the arc loop of a search that
  // is not recorded holds no recording code at all).
  template <bool kRecord>
  ExpansionEnd expand(Direction d, SearchResult& result);
  // Tells options_.events about the check of phase just made with choice and its outcome.
  void recordCheck(CheckPhase phase, const SideChoice& choice,
                   const std::optional<StopReason>& reason);
  // Expanding x on d reached y, which the other tree holds, at total cost <= C (Alg. 2 l.
  // 14-19): accepts an improving meeting (lazy: after validating its path) and asks the policy.
  // How the expansion ends, or nullopt to go on with x's next arc.
  std::optional<ExpansionEnd> meet(Direction d, VertexId x, VertexId y, double cost, bool improving,
                                   SearchResult& result);
  // The path start .. goal through meeting vertex y along both parent chains, joined at the
  // shared vertex nearest the goal; join receives the vertex where the halves are joined.
  std::vector<VertexId> meetingPath(VertexId y, VertexId& join);
  // Lazy: checks the not-yet-known edges of path in order; false at the first invalid one,
  // which is left in invalidTail_ -> invalidHead_.
  bool validatePath(const std::vector<VertexId>& path, SearchResult& result);
  // Lazy repair after the edge invalidTail_ -> invalidHead_ was found invalid: resets the
  // subtrees below it, re-derives their g, and re-tests their meetings (which may find more
  // invalid edges). Returns FirstIntersection if an accepted meeting ends the search.
  ExpansionEnd repair(SearchResult& result);
  // Resets the subtree of side d's tree hanging below the invalid edge (if it is a tree edge
  // there) and appends its vertices to changed.
  void resetSubtree(Direction d, std::vector<VertexId>& changed);
  // Gives v the best g over its closed predecessors on d (as their expansions would have),
  // with the same pruning rule as an expansion; queues it.
  void rederive(Direction d, VertexId v);
  void acceptMeeting(std::vector<VertexId> path, VertexId join, SearchResult& result);
  // Eager + persist: the directed edge tail -> head was in a tree of the previous run.
  bool inPreviousTree(VertexId tail, VertexId head) const;
  // Lazy: what the search or the graph knows about the edge tail -> head.
  std::optional<bool> knownValidity(VertexId tail, VertexId head);
  static std::uint64_t edgeKey(VertexId tail, VertexId head) {
    return (static_cast<std::uint64_t>(tail) << 32) | head;
  }

  SearchGraph& graph_;
  SearchOptions options_;
  std::unique_ptr<TerminationPolicy> policy_;
  std::unique_ptr<SearchState> state_;
  std::array<Queue, 2> queues_;
  std::uint64_t nextOrder_ = 0;
  bool prune_ = true;
  bool recordPruned_ = false;
  bool lazy_ = false;
  std::vector<Arc> arcs_;
  static constexpr std::size_t kNotOnPath = static_cast<std::size_t>(-1);
  std::vector<std::size_t> positionInPath_;  // index in the forward half, while joining a path
  HookClock hookClock_;                      // time inside policy hooks in this run()
  // Persist: the parents of the previous run's trees (eager: each edge passed isValid).
  std::array<std::vector<VertexId>, 2> previousParent_;
  // Lazy: every validity result this search object learned (kept across runs with persist).
  std::unordered_map<std::uint64_t, bool> learned_;
  VertexId invalidTail_ = kNoVertex, invalidHead_ = kNoVertex;
  // The abort predicate fired in this search (it is asked again only until it does).
  bool aborted_ = false;
  // Asks the abort predicate (before every expansion and before every edge check, so one
  // expansion of a vertex with many neighbours, or one lazy candidate, cannot overrun the
  // planner's budget by many checks); latches aborted_.
  bool abortRequested();
  std::vector<Arc> repairArcs_;    // predecessor arcs while re-deriving (arcs_ is in use)
  std::vector<char> subtreeMark_;  // 0 unknown, 1 below the invalid edge, 2 not
  std::vector<VertexId> chain_;    // a parent chain being classified
};

}  // namespace btit::btitstar
