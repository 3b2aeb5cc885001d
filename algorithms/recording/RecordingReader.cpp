#include "algorithms/recording/RecordingReader.h"

#include <cstring>
#include <utility>

#include "common/Error.h"

namespace btit::recording {

namespace {

// Reads the little-endian fields of one event; every read is checked against the end.
class Cursor {
 public:
  Cursor(const std::vector<std::uint8_t>& bytes, std::size_t at) : bytes_(bytes), at_(at) {}
  bool more() const { return at_ < bytes_.size(); }
  std::size_t at() const { return at_; }
  bool fits(std::size_t n) const { return bytes_.size() - at_ >= n; }
  std::uint8_t u8() { return bytes_[at_++]; }
  std::uint16_t u16() {
    const std::uint16_t v = static_cast<std::uint16_t>(bytes_[at_] | (bytes_[at_ + 1] << 8));
    at_ += 2;
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v;
    std::memcpy(&v, bytes_.data() + at_, 4);
    at_ += 4;
    return v;
  }
  double f64() {
    double v;
    std::memcpy(&v, bytes_.data() + at_, 8);
    at_ += 8;
    return v;
  }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t at_;
};

}  // namespace

Recording::Recording(std::vector<std::uint8_t> bytes, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)) {
  const auto fail = [this](const std::string& field, const std::string& why) {
    throw InputError(describeInput(source_, field, why));
  };
  if (bytes_.size() < 16 || std::memcmp(bytes_.data(), kMagic, sizeof(kMagic)) != 0) {
    fail("", "not a btit recording (no 'BTITREC' magic; is it the gunzipped stream?)");
  }
  Cursor c(bytes_, sizeof(kMagic));
  const std::uint32_t version = c.u32();
  if (version != kVersion) {
    fail("version", "recording format version " + std::to_string(version) +
                        " is not supported (this btit reads version " + std::to_string(kVersion) +
                        ")");
  }
  const std::uint32_t length = c.u32();
  if (!c.fits(length)) {
    fail("header", "cut short: " + std::to_string(length) + " bytes announced, " +
                       std::to_string(bytes_.size() - c.at()) + " left");
  }
  const char* text = reinterpret_cast<const char*>(bytes_.data() + c.at());
  try {
    header_ = nlohmann::json::parse(text, text + length);
  } catch (const nlohmann::json::exception& e) {
    fail("header", std::string("not JSON: ") + e.what());
  }
  eventsAt_ = c.at() + length;
  if (!header_.is_object()) fail("header", "must be a JSON object");
  if (header_.value("format", std::string()) != "btit-recording") {
    fail("header.format", "must be \"btit-recording\"");
  }
  for (const char* field : {"events", "vertices"}) {
    if (!header_.contains(field) || !header_[field].is_number_unsigned()) {
      fail(std::string("header.") + field, "must be a non-negative integer");
    }
  }
  if (!header_.contains("problem") || !header_["problem"].is_object()) {
    fail("header.problem", "must be an object");
  }
  if (!header_.contains("strings") || !header_["strings"].is_array()) {
    fail("header.strings", "must be an array of strings");
  }
  for (const auto& s : header_["strings"]) {
    if (!s.is_string()) fail("header.strings", "must be an array of strings");
    strings_.push_back(s.get<std::string>());
  }
}

void Recording::forEach(const std::function<void(const Event&)>& visit) const {
  Cursor c(bytes_, eventsAt_);
  Event e;
  std::uint64_t count = 0;
  const std::uint64_t announced = header_["events"].get<std::uint64_t>();
  const std::uint64_t vertices = header_["vertices"].get<std::uint64_t>();
  while (c.more()) {
    const std::size_t start = c.at();
    const std::uint8_t code = c.u8();
    const auto fail = [&](const std::string& why) {
      throw InputError(describeInput(
          source_, "event " + std::to_string(count) + " at byte " + std::to_string(start), why));
    };
    if (code == 0 || code > kLastEventType) {
      fail("unknown event code " + std::to_string(code));
    }
    e.type = static_cast<EventType>(code);
    e.ids.clear();
    e.values.clear();
    e.flag = false;
    e.side = SearchSide::Forward;
    const auto need = [&](std::size_t n) {
      if (!c.fits(n)) {
        fail(std::string(eventName(e.type)) + " cut short");
      }
    };
    const auto flags = [&] {
      need(1);
      const std::uint8_t f = c.u8();
      e.side = (f & 1) != 0 ? SearchSide::Backward : SearchSide::Forward;
      e.flag = (f & 2) != 0;
    };
    const auto vertex = [&](std::uint32_t v, bool noneAllowed) {
      if (v >= vertices && !(noneAllowed && v == kNoVertex)) {
        fail(std::string(eventName(e.type)) + ": vertex " + std::to_string(v) +
             " beyond the header's " + std::to_string(vertices) + " vertices");
      }
      return v;
    };
    const auto string = [&] {
      need(2);
      const std::uint16_t index = c.u16();
      if (index >= strings_.size()) {
        fail(std::string(eventName(e.type)) + ": string " + std::to_string(index) +
             " beyond the header's " + std::to_string(strings_.size()) + " strings");
      }
      return index;
    };
    switch (e.type) {
      case EventType::Vertex: {
        need(6);
        e.a = vertex(c.u32(), false);
        const std::uint16_t n = c.u16();
        need(8u * n);
        for (std::uint16_t k = 0; k < n; ++k) e.values.push_back(c.f64());
        break;
      }
      case EventType::Batch:
        need(32);
        e.a = c.u32();
        e.x = c.f64();
        e.y = c.f64();
        e.z = c.f64();
        e.b = c.u32();
        break;
      case EventType::Pruned:
        need(4);
        e.a = vertex(c.u32(), false);
        break;
      case EventType::SearchStart:
        need(8);
        e.x = c.f64();
        break;
      case EventType::TreeClear:
        flags();
        break;
      case EventType::Expand:
        flags();
        need(20);
        e.a = vertex(c.u32(), false);
        e.x = c.f64();
        e.y = c.f64();
        break;
      case EventType::Edge:
        flags();
        need(8);
        e.a = vertex(c.u32(), false);
        e.b = vertex(c.u32(), false);
        break;
      case EventType::Reach:
        flags();
        need(16);
        e.a = vertex(c.u32(), false);
        e.b = vertex(c.u32(), true);
        e.x = c.f64();
        break;
      case EventType::Detach:
        flags();
        need(4);
        e.a = vertex(c.u32(), false);
        break;
      case EventType::Meet:
        flags();
        need(16);
        e.a = vertex(c.u32(), true);
        e.b = vertex(c.u32(), false);
        e.x = c.f64();
        break;
      case EventType::Incumbent: {
        need(20);
        e.x = c.f64();
        e.y = c.f64();
        const std::uint32_t n = c.u32();
        need(4u * static_cast<std::size_t>(n));
        for (std::uint32_t k = 0; k < n; ++k) e.ids.push_back(vertex(c.u32(), false));
        break;
      }
      case EventType::CheckBefore:
      case EventType::CheckAfter: {
        flags();
        if (e.type == EventType::CheckBefore) {
          need(24);
          e.a = vertex(c.u32(), true);
          e.b = vertex(c.u32(), true);
          e.x = c.f64();
          e.y = c.f64();
        }
        need(8);
        e.z = c.f64();
        if (e.flag) e.text = string();
        need(1);
        const std::uint8_t n = c.u8();
        for (std::uint8_t k = 0; k < n; ++k) {
          e.ids.push_back(string());
          need(8);
          e.values.push_back(c.f64());
        }
        break;
      }
      case EventType::SearchEnd:
        e.text = string();
        break;
    }
    ++count;
    if (count > announced) {
      fail("more events than the header's " + std::to_string(announced));
    }
    if (visit) visit(e);
  }
  if (count != announced) {
    throw InputError(describeInput(source_, "events",
                                   "cut short: " + std::to_string(count) + " events of the " +
                                       std::to_string(announced) + " the header announces"));
  }
}

std::uint64_t Recording::validate() const {
  forEach({});
  return header_["events"].get<std::uint64_t>();
}

}  // namespace btit::recording
