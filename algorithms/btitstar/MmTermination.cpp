#include "algorithms/btitstar/MmTermination.h"

#include <algorithm>

namespace btit::btitstar {

void MmTermination::begin(const SearchState& state) {
  epsilon_ = state.minimumArcCost();
  for (auto& side : heaps_) {
    for (Heap& h : side) {
      h = Heap();
    }
  }
}

void MmTermination::onQueued(const SearchState& state, Direction d, VertexId v) {
  const double g = state.costToCome(d, v);
  const double f = g + state.heuristic(d, v);
  auto& heaps = heaps_[index(d)];
  // MM's own pr = max(f, 2g), whatever key the search orders by (heuristic update off).
  heaps[kPr].push({std::max(f, 2.0 * g), g, v});
  heaps[kF].push({f, g, v});
  heaps[kG].push({g, g, v});
}

double MmTermination::minimum(const SearchState& state, Direction d, Measure m) {
  const Entry* top = liveTop(heaps_[index(d)][m], state, d);
  return top != nullptr ? top->value : kInfinity;
}

std::optional<StopReason> MmTermination::beforeExpansion(const SearchState& state,
                                                         const SideChoice&) {
  const double U = state.incumbentCost();
  if (!(U < kInfinity)) {
    return std::nullopt;
  }
  const Direction F = Direction::Forward;
  const Direction B = Direction::Backward;
  const double cPr = std::min(minimum(state, F, kPr), minimum(state, B, kPr));
  const double bound = std::max({cPr, minimum(state, F, kF), minimum(state, B, kF),
                                 minimum(state, F, kG) + minimum(state, B, kG) + epsilon_});
  if (U <= bound) {
    return StopReason::MmBound;
  }
  return std::nullopt;
}

}  // namespace btit::btitstar
