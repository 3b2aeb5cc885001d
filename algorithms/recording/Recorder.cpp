#include "algorithms/recording/Recorder.h"

#include <cstring>
#include <limits>
#include <stdexcept>

namespace btit::recording {

namespace {

std::uint8_t sideBit(SearchSide side) {
  return side == SearchSide::Backward ? 1 : 0;
}

}  // namespace

const char* eventName(EventType type) {
  switch (type) {
    case EventType::Vertex:
      return "vertex";
    case EventType::Batch:
      return "batch";
    case EventType::Pruned:
      return "pruned";
    case EventType::SearchStart:
      return "search-start";
    case EventType::TreeClear:
      return "tree-clear";
    case EventType::Expand:
      return "expand";
    case EventType::Edge:
      return "edge";
    case EventType::Reach:
      return "reach";
    case EventType::Detach:
      return "detach";
    case EventType::Meet:
      return "meet";
    case EventType::Incumbent:
      return "incumbent";
    case EventType::CheckBefore:
      return "check-before";
    case EventType::CheckAfter:
      return "check-after";
    case EventType::SearchEnd:
      return "search-end";
  }
  return "unknown";
}

Recorder::Recorder(std::size_t maxEventBytes) : maxBytes_(maxEventBytes) {}

bool Recorder::begin(EventType type) {
  if (truncated_) {
    return false;
  }
  if (bytes_.size() >= maxBytes_) {
    truncated_ = true;
    return false;
  }
  ++events_;
  put8(static_cast<std::uint8_t>(type));
  return true;
}

void Recorder::put16(std::uint16_t value) {
  put8(static_cast<std::uint8_t>(value & 0xFF));
  put8(static_cast<std::uint8_t>(value >> 8));
}

void Recorder::put32(std::uint32_t value) {
  const std::size_t at = bytes_.size();
  bytes_.resize(at + 4);
  std::memcpy(bytes_.data() + at, &value, 4);  // little-endian (RecordingFormat.h)
}

void Recorder::putF64(double value) {
  const std::size_t at = bytes_.size();
  bytes_.resize(at + 8);
  std::memcpy(bytes_.data() + at, &value, 8);
}

double Recorder::elapsed() const {
  return std::chrono::duration<double>(Clock::now() - started_).count();
}

std::uint16_t Recorder::stringIndex(const char* name) {
  const auto known = byPointer_.find(name);
  if (known != byPointer_.end()) {
    return known->second;
  }
  const std::string text = name;
  auto it = byName_.find(text);
  if (it == byName_.end()) {
    if (strings_.size() > std::numeric_limits<std::uint16_t>::max()) {
      throw std::length_error("recording: more than 65536 distinct names");
    }
    it = byName_.emplace(text, static_cast<std::uint16_t>(strings_.size())).first;
    strings_.push_back(text);
  }
  byPointer_.emplace(name, it->second);
  return it->second;
}

const std::vector<double>& Recorder::state(VertexId v) const {
  static const std::vector<double> none;
  return v < states_.size() ? states_[v] : none;
}

void Recorder::vertexAdded(VertexId v, const std::vector<double>& state) {
  if (states_.size() <= v) {
    states_.resize(static_cast<std::size_t>(v) + 1);
  }
  states_[v] = state;
  if (!begin(EventType::Vertex)) return;
  put32(v);
  put16(static_cast<std::uint16_t>(state.size()));
  for (double x : state) putF64(x);
}

void Recorder::vertexPruned(VertexId v) {
  if (!begin(EventType::Pruned)) return;
  put32(v);
}

void Recorder::batchStarted(std::uint64_t batch, double incumbent, double radius, unsigned int k) {
  if (!begin(EventType::Batch)) return;
  put32(static_cast<std::uint32_t>(batch));
  putF64(elapsed());
  putF64(incumbent);
  putF64(radius);
  put32(k);
}

void Recorder::searchStarted(double incumbent) {
  if (!begin(EventType::SearchStart)) return;
  putF64(incumbent);
}

void Recorder::treeCleared(SearchSide side) {
  if (!begin(EventType::TreeClear)) return;
  put8(sideBit(side));
}

void Recorder::expanded(SearchSide side, VertexId v, double g, double key) {
  if (!begin(EventType::Expand)) return;
  put8(sideBit(side));
  put32(v);
  putF64(g);
  putF64(key);
}

void Recorder::edgeChecked(SearchSide side, VertexId tail, VertexId head, bool valid) {
  if (!begin(EventType::Edge)) return;
  put8(static_cast<std::uint8_t>(sideBit(side) | (valid ? 2 : 0)));
  put32(tail);
  put32(head);
}

void Recorder::reached(SearchSide side, VertexId v, VertexId parent, double g) {
  if (!begin(EventType::Reach)) return;
  put8(sideBit(side));
  put32(v);
  put32(parent);
  putF64(g);
}

void Recorder::detached(SearchSide side, VertexId v) {
  if (!begin(EventType::Detach)) return;
  put8(sideBit(side));
  put32(v);
}

void Recorder::met(SearchSide side, VertexId x, VertexId y, double cost, bool improving) {
  if (!begin(EventType::Meet)) return;
  put8(static_cast<std::uint8_t>(sideBit(side) | (improving ? 2 : 0)));
  put32(x);
  put32(y);
  putF64(cost);
}

void Recorder::improved(double cost, const std::vector<VertexId>& path) {
  const double time = elapsed();
  incumbents_.push_back({cost, time, path});
  if (!begin(EventType::Incumbent)) return;
  putF64(cost);
  putF64(time);
  put32(static_cast<std::uint32_t>(path.size()));
  for (VertexId v : path) put32(v);
}

void Recorder::terminationChecked(const TerminationCheckEvent& check) {
  // The check after an expansion saw the choice of the check before it: its tops are not
  // repeated.
  if (!begin(check.afterExpansion ? EventType::CheckAfter : EventType::CheckBefore)) return;
  put8(static_cast<std::uint8_t>(sideBit(check.side) | (check.stop != nullptr ? 2 : 0)));
  if (!check.afterExpansion) {
    put32(check.top[0]);
    put32(check.top[1]);
    putF64(check.topKey[0]);
    putF64(check.topKey[1]);
  }
  putF64(check.incumbent);
  if (check.stop != nullptr) put16(stringIndex(check.stop));
  put8(static_cast<std::uint8_t>(check.count));
  for (std::size_t k = 0; k < check.count; ++k) {
    put16(stringIndex(check.names[k]));
    putF64(check.values[k]);
  }
}

void Recorder::searchEnded(const char* reason) {
  if (!begin(EventType::SearchEnd)) return;
  put16(stringIndex(reason));
}

std::vector<std::uint8_t> Recorder::serialize(nlohmann::json header) const {
  header["format"] = "btit-recording";
  header["version"] = kVersion;
  header["strings"] = strings_;
  header["events"] = events_;
  header["event_bytes"] = bytes_.size();
  header["vertices"] = states_.size();
  header["truncated"] = truncated_;
  const std::string text = header.dump();
  std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
  const auto append32 = [&out](std::uint32_t value) {
    for (int shift = 0; shift < 32; shift += 8) {
      out.push_back(static_cast<std::uint8_t>((value >> shift) & 0xFF));
    }
  };
  append32(kVersion);
  append32(static_cast<std::uint32_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), bytes_.begin(), bytes_.end());
  return out;
}

}  // namespace btit::recording
