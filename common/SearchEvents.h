// What a search core (BTIT*'s bidirectional search, EIT*'s effort search) tells a recorder while
// it runs: the events of a replay (`btit plan --record`, docs/RECORDING.md). Only an interface:
// a search holds a pointer to one and calls nothing when it is null.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/Vertices.h"

namespace btit {

/// The two trees of a replay: Forward grows from the start (BTIT*'s forward search, EIT*'s
/// forward tree), Backward from the goal (BTIT*'s backward search, EIT*'s reverse tree).
enum class SearchSide : std::uint8_t { Forward = 0, Backward = 1 };

/// One termination check of a BTIT* search (MEET_SPEC Sec. 2: before and after each expansion).
struct TerminationCheckEvent {
  /// False: the check before an expansion; true: the one after it.
  bool afterExpansion = false;
  /// The side chosen for the expansion (before) or just expanded (after).
  SearchSide side = SearchSide::Forward;
  /// Both queue tops (kNoVertex for an empty queue) and their keys, indexed by side.
  std::array<VertexId, 2> top{kNoVertex, kNoVertex};
  std::array<double, 2> topKey{kInfinity, kInfinity};
  /// The incumbent cost C the check compared with.
  double incumbent = kInfinity;
  /// The stop reason's name when the check ended the search, nullptr when it went on.
  const char* stop = nullptr;
  /// The values the policy compared with C, by name (count of each; names are literals).
  std::size_t count = 0;
  const char* const* names = nullptr;
  const double* values = nullptr;
};

/// The receiver of a search's events. Vertex ids are the search graph's (stable over a planner
/// run). Every method is called on the search's thread, in the order the search did things.
class SearchEvents {
 public:
  /// Virtual destructor: recorders are used through this interface.
  virtual ~SearchEvents() = default;
  /// A search starts over the current graph with incumbent cost C0 (BTIT*: a batch's search,
  /// followed by treeCleared for both sides; EIT*: a batch, whose reverse search starts anew).
  virtual void searchStarted(double incumbent) = 0;
  /// Every vertex of side's tree left it (BTIT*: each search starts from empty trees; EIT*: the
  /// reverse search restarts).
  virtual void treeCleared(SearchSide side) = 0;
  /// v was taken from side's queue with cost-to-come g and queue key (EIT*, whose queues hold
  /// edges: v is the source of the edge taken, key that edge's sort key).
  virtual void expanded(SearchSide side, VertexId v, double g, double key) = 0;
  /// The directed edge tail -> head was checked for collisions (a real check, not a cached
  /// answer) by side's search, and found valid or not.
  virtual void edgeChecked(SearchSide side, VertexId tail, VertexId head, bool valid) = 0;
  /// v joined side's tree (or moved in it) below parent (kNoVertex for a root) with cost g.
  virtual void reached(SearchSide side, VertexId v, VertexId parent, double g) = 0;
  /// v left side's tree (BTIT*'s lazy repair, EIT*'s pruning).
  virtual void detached(SearchSide side, VertexId v) = 0;
  /// Expanding x on side reached y, which the other tree holds: a path of cost through y;
  /// improving when cheaper than the incumbent (BTIT*, Alg. 2 l. 14; EIT*: the forward tree
  /// reached a goal, the reverse tree's root, more cheaply). An improving meeting comes right
  /// after the improved() it made (a replay shows that incumbent at the meeting's step), or,
  /// when a lazy check rejected it, after that check.
  virtual void met(SearchSide side, VertexId x, VertexId y, double cost, bool improving) = 0;
  /// A new incumbent: its cost and its vertices, start first.
  virtual void improved(double cost, const std::vector<VertexId>& path) = 0;
  /// A termination check and what it compared (BTIT*).
  virtual void terminationChecked(const TerminationCheckEvent& check) = 0;
  /// The search ended, and why (e.g. "TC1a", "first-intersection", "aborted").
  virtual void searchEnded(const char* reason) = 0;
};

/// A planner's events besides its search's: the vertices of its graph, batches and pruning
/// (BTIT*, EIT*; btit's runner turns any other OMPL planner's graph into these too).
class PlannerEvents : public SearchEvents {
 public:
  /// The planner's solve() starts: the times of later events count from here.
  virtual void runStarted() = 0;
  /// Vertex v (a new, stable id) holds state (the space's real coordinates).
  virtual void vertexAdded(VertexId v, const std::vector<double>& state) = 0;
  /// Vertex v left the graph (pruned; its id is not used again).
  virtual void vertexPruned(VertexId v) = 0;
  /// A batch begins (0: the roots alone, before any sample) with the incumbent cost C and the
  /// batch graph's neighbourhood: r-disc radius (infinity: complete graph; NaN: none) and k
  /// (0: none).
  virtual void batchStarted(std::uint64_t batch, double incumbent, double radius,
                            unsigned int k) = 0;
};

}  // namespace btit
