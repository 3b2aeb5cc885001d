// The termination-check workload of bench_search: open lists of a chosen size resampled from a
// recorded BTIT* search (bench_record), and a trace of expansion steps replayed on any policy.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/btitstar/SearchState.h"
#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::bench {

/// What bench_record saved of one search (experiments/bench/data/*.open.json).
struct RecordedSearch {
  /// The problem it ran on.
  std::string problem;
  /// The incumbent cost when the search stopped.
  double incumbent = 0.0;
  /// (g, h) of every open vertex when the search stopped, per direction (index(d)).
  std::array<std::vector<std::pair<double, double>>, 2> open;
  /// (g_y - g_x, h_y - h_x) of every queued successor y of an expanded x, per direction.
  std::array<std::vector<std::pair<double, double>>, 2> arcs;
  /// Queued successors of each expansion.
  std::vector<int> queuedPerExpansion;
};

/// Reads a bench_record file; InputError naming the file and the field on bad input.
RecordedSearch loadRecordedSearch(const std::string& path);

/// The policies the termination benchmarks compare: every registry name, and `mm-naive`, MM's
/// rule evaluated by scanning the open lists (as MM is often implemented) instead of heaps.
std::unique_ptr<btitstar::TerminationPolicy> makeBenchPolicy(const std::string& name);

/// A hold model of a running search at a fixed open-list size, built from recorded data.
///
/// openSize open vertices (split between the directions as in the recording) get (g, h) pairs
/// resampled from the recorded open lists; vertex ids are a random permutation, so the state
/// arrays are read at random places as in a real graph. Each of the trace's steps is one
/// iteration of the search loop: the side choice and both queue tops (from the search's own
/// queue order, computed when the trace is built), closing the top x, and its queued
/// successors: one new vertex (keeps the open list at openSize) with (g, h) = (g_x, h_x) plus
/// a recorded arc delta, and, as often as the recorded successor counts say, an open vertex
/// whose g a recorded arc improves. The first step has a meeting (MEET's snapshot exists
/// afterwards); the incumbent C lies above every key, so the search keeps going and every
/// condition is evaluated in full.
///
/// step() makes exactly the policy calls the search makes in one iteration, and the search's
/// own work that every policy shares: the live-top test of both queues' tops (their closed flag
/// and g, read when the search finds the tops), and at each successor the writes to g, parents
/// and closed sets and the reads of the successor's key and its g on the other side (the
/// pruning and meeting tests). The heap operations of the search's queues are not in it (every
/// policy needs the tops, which the search computes anyway; `Expansion/queue/...` measures
/// them). Each step's vertex ids pass through a value computed from the previous step's reads,
/// as a search's next tops depend on what its last expansion read: steps are latency-bound as
/// a search's iterations are, not overlapped by the processor running ahead in the trace.
class TerminationWorkload {
 public:
  /// Builds the open lists and the trace; seed fixes every random draw.
  TerminationWorkload(const RecordedSearch& data, std::size_t openSize, std::uint64_t seed);
  ~TerminationWorkload();
  TerminationWorkload(const TerminationWorkload&) = delete;
  TerminationWorkload& operator=(const TerminationWorkload&) = delete;

  /// Restores the state of the first step and starts policy on it (begin, then onQueued for
  /// every open vertex, as the search would have queued them).
  void reset(btitstar::TerminationPolicy& policy);
  /// Number of steps in the trace; after the last, reset() before stepping again.
  std::size_t steps() const { return steps_.size(); }
  /// Runs step t on policy; returns how many of its two checks said stop (ignored: the
  /// workload is a search that goes on).
  int step(btitstar::TerminationPolicy& policy, std::size_t t);
  /// Open vertices per direction at every step.
  std::array<std::size_t, 2> openSizes() const { return openCount_; }
  /// Queued successors per step, averaged over the trace.
  double successorsPerStep() const;
  /// The state the policies read.
  const btitstar::SearchState& state() const { return *state_; }

 private:
  struct Successor {
    btitstar::VertexId vertex;
    double g;
    bool meeting;
    double meetingCost;
  };
  struct Step {
    btitstar::SideChoice choice;
    btitstar::VertexId x;
    std::uint32_t begin;  // successors_[begin, end)
    std::uint32_t end;
  };
  class Table;
  class Builder;  // the constructor's steps

  std::unique_ptr<Table> graph_;
  std::unique_ptr<btitstar::SearchState> state_;
  std::array<std::vector<double>, 2> initialG_;
  std::array<std::vector<btitstar::VertexId>, 2> initialParent_;
  std::array<std::vector<char>, 2> initialClosed_;
  std::array<std::vector<btitstar::VertexId>, 2> initialOpen_;
  std::array<std::size_t, 2> openCount_{0, 0};
  double incumbent_ = 0.0;
  std::vector<Step> steps_;
  std::vector<Successor> successors_;
  double searchReads_ = 0.0;      // sum of what step() read as the search does (kept observable)
  btitstar::VertexId chain_ = 0;  // 0, from the last step's reads (step() says why)
};

}  // namespace btit::bench
