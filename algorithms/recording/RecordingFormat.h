// The recording format of `btit plan --record` (docs/RECORDING.md "The file"): the magic, the
// version and the event codes shared by the writer (Recorder) and the reader.
#pragma once

#include <bit>
#include <cstdint>

namespace btit::recording {

static_assert(std::endian::native == std::endian::little,
              "recordings are written in the machine's byte order, which must be little-endian");

/// The first 8 bytes of a recording's (uncompressed) stream.
inline constexpr char kMagic[8] = {'B', 'T', 'I', 'T', 'R', 'E', 'C', '\n'};
/// The format version this build writes and reads. A reader refuses any other.
inline constexpr std::uint32_t kVersion = 1;

/// One event's code (its first byte); the payload of each is in docs/RECORDING.md.
enum class EventType : std::uint8_t {
  Vertex = 1,        ///< u32 id, u16 n, n f64: a vertex and its state
  Batch = 2,         ///< u32 batch, f64 time, f64 C, f64 radius, u32 k
  Pruned = 3,        ///< u32 id
  SearchStart = 4,   ///< f64 C0
  TreeClear = 5,     ///< u8 side
  Expand = 6,        ///< u8 side, u32 v, f64 g, f64 key
  Edge = 7,          ///< u8 side | valid << 1, u32 tail, u32 head
  Reach = 8,         ///< u8 side, u32 v, u32 parent, f64 g
  Detach = 9,        ///< u8 side, u32 v
  Meet = 10,         ///< u8 side | improving << 1, u32 x, u32 y, f64 cost
  Incumbent = 11,    ///< f64 cost, f64 time, u32 n, n u32 ids
  CheckBefore = 12,  ///< u8 side | stopped << 1, u32 topF, u32 topB, f64 keyF, f64 keyB, f64 C,
                     ///< [u16 stop], u8 n, n (u16 name, f64 value)
  CheckAfter = 13,   ///< u8 side | stopped << 1, f64 C, [u16 stop], u8 n, n (u16 name, f64 value)
  SearchEnd = 14,    ///< u16 reason
};

/// The largest event code.
inline constexpr std::uint8_t kLastEventType = static_cast<std::uint8_t>(EventType::SearchEnd);

/// The name of an event type as docs/RECORDING.md and the page use it, e.g. "expand".
const char* eventName(EventType type);

}  // namespace btit::recording
