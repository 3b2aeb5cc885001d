#include "algorithms/kinodynamic/SteeringModel.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <utility>

#include "common/Error.h"

namespace btit::algorithms::kinodynamic {

namespace {

// Mixes the bit patterns of the 2 n coordinates (splitmix64 finaliser per word).
std::uint64_t hashEdge(const double* x0, const double* x1, int n) {
  std::uint64_t hash = 0x9e3779b97f4a7c15ULL;
  const auto mix = [&hash](double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    hash ^= bits + 0x9e3779b97f4a7c15ULL + (hash << 6) + (hash >> 2);
    hash ^= hash >> 30;
    hash *= 0xbf58476d1ce4e5b9ULL;
    hash ^= hash >> 27;
  };
  for (int i = 0; i < n; ++i) {
    mix(x0[i]);
  }
  for (int i = 0; i < n; ++i) {
    mix(x1[i]);
  }
  return hash ^ (hash >> 31);
}

// One more on a counter that only this model's planner thread writes: a plain load and store,
// still atomic for readers on other threads. A fetch_add is a locked instruction on x86, and
// the two per call took about half of this function's own time on lab_lq (perf annotate).
void bump(std::atomic<std::uint64_t>& counter) {
  counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

}  // namespace

SteeringModel::SteeringModel(Problem problem, std::size_t cacheSize)
    : problem_(std::move(problem)), steering_(problem_.system) {
  if (cacheSize == 0) {
    return;
  }
  if (cacheSize > kMaxSteeringCacheSlots) {
    throw InputError("steering_cache_size: must be at most " +
                     std::to_string(kMaxSteeringCacheSlots) + " slots, got " +
                     std::to_string(cacheSize));
  }
  std::size_t slots = 1;
  while (slots < cacheSize) {
    slots <<= 1;
  }
  mask_ = slots - 1;
  constexpr std::size_t kLine = 64;
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  const std::size_t bytes =
      sizeof(SlotHead) + 2 * static_cast<std::size_t>(stateDimension()) * sizeof(double);
  slotBytes_ = (bytes + kLine - 1) / kLine * kLine;
  const std::size_t total = slots * slotBytes_;
  const std::size_t alignment = total >= kHugePage ? kHugePage : kLine;
  const std::size_t rounded = (total + alignment - 1) / alignment * alignment;
  table_.reset(static_cast<unsigned char*>(std::aligned_alloc(alignment, rounded)));
  if (!table_) {
    throw std::bad_alloc();
  }
#ifdef MADV_HUGEPAGE
  if (alignment == kHugePage) {
    madvise(table_.get(), rounded, MADV_HUGEPAGE);  // a hint: without it, 4 KiB pages
  }
#endif
  std::memset(table_.get(), 0, rounded);  // every tag 0: every slot empty
}

void SteeringModel::FreeTable::operator()(unsigned char* table) const {
  std::free(table);
}

dynamics::SteerResult SteeringModel::solve(const double* x0, const double* x1) const {
  bump(calls_);
  if (!table_) {
    bump(solves_);
    return steering_.solve(x0, x1);
  }
  const int n = stateDimension();
  const std::uint64_t hash = hashEdge(x0, x1, n);
  const std::uint64_t tag = hash | 1;
  unsigned char* slot = table_.get() + (hash & mask_) * slotBytes_;
  unsigned char* keys = slot + sizeof(SlotHead);
  const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(double);
  SlotHead head;
  std::memcpy(&head, slot, sizeof head);
  // The tag only filters; a hit is exact: both states' values equal the stored ones.
  if (head.tag == tag && std::memcmp(keys, x0, bytes) == 0 &&
      std::memcmp(keys + bytes, x1, bytes) == 0) {
    return head.result;
  }
  bump(solves_);
  head = {tag, steering_.solve(x0, x1)};
  std::memcpy(slot, &head, sizeof head);
  std::memcpy(keys, x0, bytes);
  std::memcpy(keys + bytes, x1, bytes);
  return head.result;
}

}  // namespace btit::algorithms::kinodynamic
