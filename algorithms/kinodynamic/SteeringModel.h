// The problem and its steering function, shared by every part of the OMPL adapter so that all
// of them count steering evaluations in one place and share one cache of directed edges.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "algorithms/Problem.h"
#include "dynamics/Steering.h"

namespace btit::algorithms::kinodynamic {

/// Most slots of a steering cache: 2^22, a table of 512 MiB for the 2D double integrator (128-byte
/// slots) and 768 MiB for the quadrotor (192 bytes). The size is checked before anything is
/// allocated: near 2^57 slots the table's byte size wrapped around to nothing while its mask
/// still addressed every slot.
inline constexpr std::size_t kMaxSteeringCacheSlots = std::size_t{1} << 22;

/// A Problem with its Steering built once, and a cache of solved directed edges.
///
/// Planners ask for the same directed edge many times: BIT* evaluates c*(x0, x1) as the edge
/// heuristic, again as the edge cost and again in the motion validator, and c*(start, x) in
/// every sort key. The cache is direct-mapped and keyed by the values of both states (not their
/// addresses, which OMPL reuses), so a hit is always exact. It is not synchronised: a model
/// serves one planner thread at a time (the counters alone may be read from other threads).
class SteeringModel {
 public:
  /// Builds the steering function of problem.system (with its resolved bounds) and a cache of
  /// cacheSize entries (rounded up to a power of two; 0 disables caching). Throws InputError
  /// for more than kMaxSteeringCacheSlots.
  explicit SteeringModel(Problem problem, std::size_t cacheSize = std::size_t{1} << 16);

  /// The problem this model was built from.
  const Problem& problem() const { return problem_; }
  /// The underlying steering function (uncounted, uncached: for tests and solution writers).
  const dynamics::Steering& steering() const { return steering_; }
  /// Number of state coordinates.
  int stateDimension() const { return problem_.system.stateDimension(); }
  /// Number of position coordinates (the first ones of a state).
  int positionDimension() const { return problem_.system.positionDimension; }

  /// Optimal steering from x0 to x1, from the cache when this edge was solved recently.
  dynamics::SteerResult solve(const double* x0, const double* x1) const;
  /// Optimal trajectory for a known steering result (not counted: no root finding).
  dynamics::Trajectory trajectory(const double* x0, const double* x1,
                                  const dynamics::SteerResult& result) const {
    return steering_.trajectory(x0, x1, result);
  }
  /// The same, written into out (reuses its storage: no allocation once out has grown).
  void trajectory(const double* x0, const double* x1, const dynamics::SteerResult& result,
                  dynamics::Trajectory& out) const {
    steering_.trajectory(x0, x1, result, out);
  }
  /// Steering requests so far (cache hits included); relaxed, readable from any thread.
  std::uint64_t steeringCalls() const { return calls_.load(std::memory_order_relaxed); }
  /// Steering problems actually solved so far (cache misses).
  std::uint64_t steeringSolves() const { return solves_.load(std::memory_order_relaxed); }

 private:
  Problem problem_;
  dynamics::Steering steering_;
  // A slot: its tag (the edge's hash with the low bit set; 0 while empty), the result, then x0
  // and x1 (2 n values), padded to whole cache lines, so a lookup reads one place. Lookups took
  // about a fifth of a run on lab_lq (perf); with flags, keys and results in three arrays the
  // run had 21% more L2 misses (cachegrind, 6 batches of 300).
  struct SlotHead {
    std::uint64_t tag;
    dynamics::SteerResult result;
  };
  struct FreeTable {
    void operator()(unsigned char* table) const;
  };
  std::size_t mask_ = 0;       // cache slots - 1; no cache when table_ is null
  std::size_t slotBytes_ = 0;  // a multiple of 64, the slots aligned to 64
  // The slots, on huge pages where the system grants them: a lookup goes to a random slot of a
  // table of 8 MB (DI) to 12 MB (quadrotor), 2,000 to 3,000 pages of 4 KiB, more than a TLB
  // holds; 2 MiB pages make that 4 to 6.
  std::unique_ptr<unsigned char[], FreeTable> table_;
  mutable std::atomic<std::uint64_t> calls_{0};
  mutable std::atomic<std::uint64_t> solves_{0};
};

}  // namespace btit::algorithms::kinodynamic
