#include "algorithms/btitstar/FirstIntersectionThenMeetTermination.h"

namespace btit::btitstar {

void FirstIntersectionThenMeetTermination::begin(const SearchState& state) {
  firstIntersection_ = !(state.incumbentCost() < kInfinity);
  meet_.begin(state);
}

std::optional<StopReason> FirstIntersectionThenMeetTermination::beforeExpansion(
    const SearchState& state, const SideChoice& choice) {
  if (firstIntersection_) {
    return std::nullopt;
  }
  return meet_.beforeExpansion(state, choice);
}

void FirstIntersectionThenMeetTermination::onExpansionStart(const SearchState& state, Direction d,
                                                            VertexId x) {
  if (!firstIntersection_) {
    meet_.onExpansionStart(state, d, x);
  }
}

void FirstIntersectionThenMeetTermination::onSuccessor(const SearchState& state, Direction d,
                                                       VertexId x, VertexId y, bool queued) {
  if (!firstIntersection_) {
    meet_.onSuccessor(state, d, x, y, queued);
  }
}

bool FirstIntersectionThenMeetTermination::onMeeting(const SearchState& state, Direction d,
                                                     VertexId x, VertexId y, double cost,
                                                     bool improving) {
  if (firstIntersection_) {
    return improving;  // Alg. 2 l. 18-19
  }
  return meet_.onMeeting(state, d, x, y, cost, improving);
}

std::optional<StopReason> FirstIntersectionThenMeetTermination::afterExpansion(
    const SearchState& state, Direction d, VertexId x) {
  if (firstIntersection_) {
    return std::nullopt;
  }
  return meet_.afterExpansion(state, d, x);
}

void FirstIntersectionThenMeetTermination::explainCheck(const SearchState& state,
                                                        const SideChoice& choice, CheckPhase phase,
                                                        CheckValues& out) {
  if (!firstIntersection_) {
    meet_.explainCheck(state, choice, phase, out);
  }
}

}  // namespace btit::btitstar
