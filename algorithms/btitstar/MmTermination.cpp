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

MmTermination::Bound MmTermination::bound(const SearchState& state) {
  const Direction F = Direction::Forward;
  const Direction B = Direction::Backward;
  Bound b{};
  b.cPr = std::min(minimum(state, F, kPr), minimum(state, B, kPr));
  b.fMinF = minimum(state, F, kF);
  b.fMinB = minimum(state, B, kF);
  b.gSum = minimum(state, F, kG) + minimum(state, B, kG) + epsilon_;
  b.value = std::max({b.cPr, b.fMinF, b.fMinB, b.gSum});
  return b;
}

std::optional<StopReason> MmTermination::beforeExpansion(const SearchState& state,
                                                         const SideChoice&) {
  const double U = state.incumbentCost();
  if (!(U < kInfinity)) {
    return std::nullopt;
  }
  if (U <= bound(state).value) {
    return StopReason::MmBound;
  }
  return std::nullopt;
}

void MmTermination::explainCheck(const SearchState& state, const SideChoice&, CheckPhase phase,
                                 CheckValues& out) {
  // Only where beforeExpansion computed the bound: its heaps' tops are live then, so reading
  // them again pops nothing and changes nothing the policy decides later.
  if (phase != CheckPhase::BeforeExpansion || !(state.incumbentCost() < kInfinity)) {
    return;
  }
  const Bound b = bound(state);
  out.add("C_pr", b.cPr);
  out.add("fmin_F", b.fMinF);
  out.add("fmin_B", b.fMinB);
  out.add("gmin_F+gmin_B+eps", b.gSum);
  out.add("bound", b.value);
}

}  // namespace btit::btitstar
