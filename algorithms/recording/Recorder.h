// The recorder of `btit plan --record`: receives a planner's events (common/SearchEvents.h) and
// keeps them, compactly encoded, for the recording file (docs/RECORDING.md).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

#include "algorithms/recording/RecordingFormat.h"
#include "common/SearchEvents.h"

namespace btit::recording {

/// One incumbent as recorded: its cost, the time since runStarted() and its vertices.
struct RecordedIncumbent {
  double cost = 0.0;           ///< The path's cost.
  double time = 0.0;           ///< Seconds since Recorder::runStarted().
  std::vector<VertexId> path;  ///< Vertex ids, start first.
};

/// Keeps every event it receives, in order, as the bytes of the recording's event stream, plus
/// what the writer needs besides (vertex states, incumbents). Times (batches, incumbents) are
/// seconds since runStarted(). Events beyond a byte budget are dropped and the recording says so
/// (truncated()), so a long run cannot exhaust memory.
class Recorder : public PlannerEvents {
 public:
  /// A recorder that keeps at most maxEventBytes bytes of events.
  explicit Recorder(std::size_t maxEventBytes = std::size_t{1} << 30);

  /// Times are measured from now on.
  void runStarted() override { started_ = Clock::now(); }

  void vertexAdded(VertexId v, const std::vector<double>& state) override;
  void vertexPruned(VertexId v) override;
  void batchStarted(std::uint64_t batch, double incumbent, double radius, unsigned int k) override;
  void searchStarted(double incumbent) override;
  void treeCleared(SearchSide side) override;
  void expanded(SearchSide side, VertexId v, double g, double key) override;
  void edgeChecked(SearchSide side, VertexId tail, VertexId head, bool valid) override;
  void reached(SearchSide side, VertexId v, VertexId parent, double g) override;
  void detached(SearchSide side, VertexId v) override;
  void met(SearchSide side, VertexId x, VertexId y, double cost, bool improving) override;
  void improved(double cost, const std::vector<VertexId>& path) override;
  void terminationChecked(const TerminationCheckEvent& check) override;
  void searchEnded(const char* reason) override;

  /// Number of events kept.
  std::uint64_t eventCount() const { return events_; }
  /// Bytes of events kept.
  std::size_t eventBytes() const { return bytes_.size(); }
  /// True when events were dropped because the budget was reached.
  bool truncated() const { return truncated_; }
  /// The state of vertex v (empty when v was never added).
  const std::vector<double>& state(VertexId v) const;
  /// Number of vertex ids seen (the largest id + 1).
  std::size_t vertexCount() const { return states_.size(); }
  /// Every incumbent, in order.
  const std::vector<RecordedIncumbent>& incumbents() const { return incumbents_; }

  /// The whole recording, uncompressed: magic, version, the header (header with "format",
  /// "version", "strings", "events", "vertices", "truncated" added) and the events.
  std::vector<std::uint8_t> serialize(nlohmann::json header) const;

 private:
  using Clock = std::chrono::steady_clock;
  // Starts an event of type (false when the budget is used up: nothing more is written).
  bool begin(EventType type);
  void put8(std::uint8_t value) { bytes_.push_back(value); }
  void put16(std::uint16_t value);
  void put32(std::uint32_t value);
  void putF64(double value);
  // The index of a name in the string table (names are literals, looked up by pointer first).
  std::uint16_t stringIndex(const char* name);
  double elapsed() const;

  std::size_t maxBytes_;
  std::vector<std::uint8_t> bytes_;
  std::uint64_t events_ = 0;
  bool truncated_ = false;
  Clock::time_point started_ = Clock::now();
  std::vector<std::vector<double>> states_;
  std::vector<RecordedIncumbent> incumbents_;
  std::vector<std::string> strings_;
  std::unordered_map<const char*, std::uint16_t> byPointer_;
  std::unordered_map<std::string, std::uint16_t> byName_;
};

}  // namespace btit::recording
