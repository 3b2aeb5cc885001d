// Reading a recording (docs/RECORDING.md): the header and the events, each way a file can be
// bad an InputError naming the file, the place and the value.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "algorithms/recording/RecordingFormat.h"
#include "common/SearchEvents.h"

namespace btit::recording {

/// One decoded event. Which fields an event uses (the others keep their defaults):
/// vertex: a = id, values = state; batch: a = batch, x = time, y = C, z = radius, b = k;
/// pruned: a = id; search-start: x = C0; tree-clear: side; expand: side, a = v, x = g,
/// y = key; edge: side, flag = valid, a = tail, b = head; reach: side, a = v, b = parent,
/// x = g; detach: side, a = v; meet: side, flag = improving, a = x, b = y, x = cost;
/// incumbent: x = cost, y = time, ids = path; check-before: side, flag = stopped, a = top F,
/// b = top B, x = key F, y = key B, z = C, text = stop (when stopped), ids = the values' name
/// indices, values; check-after: the same without a, b, x, y; search-end: text = reason.
/// text and ids of names index the header's "strings".
struct Event {
  EventType type = EventType::Vertex;  ///< The event's code.
  SearchSide side = SearchSide::Forward;
  bool flag = false;
  std::uint32_t a = 0, b = 0;
  double x = 0.0, y = 0.0, z = 0.0;
  std::uint16_t text = 0;
  std::vector<std::uint32_t> ids;
  std::vector<double> values;
};

/// A recording read from the bytes of its stream (uncompressed).
class Recording {
 public:
  /// Parses magic, version and header; source names the file in errors. Throws InputError for
  /// a stream that is not a recording, of another version, cut short, or whose header is not a
  /// JSON object with the fields of docs/RECORDING.md.
  Recording(std::vector<std::uint8_t> bytes, std::string source);
  /// The header (problem, planner, strings, counts ...).
  const nlohmann::json& header() const { return header_; }
  /// The header's string table.
  const std::vector<std::string>& strings() const { return strings_; }
  /// Calls visit for each event in order (the Event is reused between calls). Throws
  /// InputError naming the byte offset and the event for an unknown code, an event cut short,
  /// a string index outside the table, or a count that disagrees with the header.
  void forEach(const std::function<void(const Event&)>& visit) const;
  /// Walks every event (forEach without a visitor) and returns how many there are.
  std::uint64_t validate() const;
  /// The bytes of the events (what follows the header).
  std::size_t eventBytes() const { return bytes_.size() - eventsAt_; }

 private:
  std::vector<std::uint8_t> bytes_;
  std::string source_;
  nlohmann::json header_;
  std::vector<std::string> strings_;
  std::size_t eventsAt_ = 0;
};

}  // namespace btit::recording
