#include "algorithms/btitstar/MeetSafeTermination.h"

namespace btit::btitstar {

std::optional<StopReason> MeetSafeTermination::beforeExpansion(const SearchState& state,
                                                               const SideChoice& choice) {
  // MEET_SPEC Sec. 3 TC1a: k-underbar >= C.
  if (state.incumbentCost() < kInfinity && choice.minKey() >= state.incumbentCost()) {
    return StopReason::TC1a;
  }
  return std::nullopt;
}

void MeetSafeTermination::explainCheck(const SearchState& state, const SideChoice& choice,
                                       CheckPhase phase, CheckValues& out) {
  if (phase == CheckPhase::BeforeExpansion && state.incumbentCost() < kInfinity) {
    out.add("k_min", choice.minKey());
  }
}

}  // namespace btit::btitstar
