// VertexMap: a small hash map from vertex ids to values, stored flat (open addressing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace btit::planners {

/// A map from 32-bit vertex ids to Value in one array: linear probing with a multiplicative
/// hash, capacity a power of two, at most 70% full, deletion by backward shift (no tombstones).
///
/// Why not std::unordered_map: the random geometric graph looks up the record of an edge for
/// every arc a search looks at. In std::unordered_map that is a division for the bucket and a
/// pointer chase to a node on the heap; perf put 19% of a 2 s BTIT* run on lab_dir in those
/// lookups. Here a lookup is a multiplication and, mostly, one cache line.
///
/// Pointers returned by tryEmplace and find stay valid until the next insertion or erase.
/// The id max() is reserved (it marks empty slots): the graph never uses it (it is kNoVertex).
template <class Value>
class VertexMap {
 public:
  /// Vertex identifier.
  using Key = std::uint32_t;
  /// The reserved id that marks an empty slot.
  static constexpr Key kEmpty = std::numeric_limits<Key>::max();

  /// Number of entries.
  std::size_t size() const { return size_; }
  /// True when there is no entry.
  bool empty() const { return size_ == 0; }

  /// The value of key, inserted default-constructed when absent; second: whether it was
  /// inserted.
  std::pair<Value*, bool> tryEmplace(Key key) {
    if (Value* found = find(key)) return {found, false};
    if (10 * (size_ + 1) > 7 * slots_.size()) grow();
    std::size_t i = home(key);
    while (slots_[i].key != kEmpty) i = (i + 1) & mask();
    slots_[i].key = key;
    slots_[i].value = Value();
    ++size_;
    return {&slots_[i].value, true};
  }

  /// The value of key, or nullptr.
  Value* find(Key key) {
    return const_cast<Value*>(static_cast<const VertexMap&>(*this).find(key));
  }
  /// The value of key, or nullptr.
  const Value* find(Key key) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(key);; i = (i + 1) & mask()) {
      if (slots_[i].key == key) return &slots_[i].value;
      if (slots_[i].key == kEmpty) return nullptr;
    }
  }

  /// Removes key; returns whether it was there.
  bool erase(Key key) {
    if (slots_.empty()) return false;
    std::size_t hole = home(key);
    while (slots_[hole].key != key) {
      if (slots_[hole].key == kEmpty) return false;
      hole = (hole + 1) & mask();
    }
    // Backward shift: move later entries of the probe run into the hole when the hole lies
    // on their path from their home slot, so every entry stays reachable without tombstones.
    for (std::size_t next = (hole + 1) & mask(); slots_[next].key != kEmpty;
         next = (next + 1) & mask()) {
      const std::size_t want = home(slots_[next].key);
      const bool reachable = ((next - want) & mask()) >= ((next - hole) & mask());
      if (reachable) {
        slots_[hole] = std::move(slots_[next]);
        hole = next;
      }
    }
    slots_[hole].key = kEmpty;
    slots_[hole].value = Value();
    --size_;
    return true;
  }

  /// Calls f(key, value&) for every entry, in no particular order.
  template <class F>
  void forEach(F&& f) {
    for (Slot& slot : slots_) {
      if (slot.key != kEmpty) f(slot.key, slot.value);
    }
  }

  /// Removes every entry and frees the memory.
  void release() {
    std::vector<Slot>().swap(slots_);
    size_ = 0;
  }

 private:
  struct Slot {
    Key key = kEmpty;
    Value value{};
  };

  std::size_t mask() const { return slots_.size() - 1; }
  std::size_t home(Key key) const {
    // Fibonacci hashing: the top bits of key * 2^32 / phi; ids of one neighbourhood are
    // often close together, and this spreads them.
    const std::uint32_t mixed = key * 2654435769U;
    return static_cast<std::size_t>(mixed >> (32 - bits_));
  }
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    bits_ = old.empty() ? 3 : bits_ + 1;
    slots_.assign(std::size_t{1} << bits_, Slot());
    for (Slot& slot : old) {
      if (slot.key == kEmpty) continue;
      std::size_t i = home(slot.key);
      while (slots_[i].key != kEmpty) i = (i + 1) & mask();
      slots_[i] = std::move(slot);
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  unsigned bits_ = 0;
};

}  // namespace btit::planners
