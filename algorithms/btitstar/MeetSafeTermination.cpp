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

}  // namespace btit::btitstar
