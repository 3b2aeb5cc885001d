// The `meet-safe` termination policy: MEET's TC1a alone, the sound part of MEET.
#pragma once

#include <optional>
#include <string>

#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::btitstar {

/// TC1a only (`meet-safe`): stop before an expansion once the smaller top key reaches C. Sound
/// on weighted graphs: a cheaper path keeps a frontier vertex with g <= C*/2 and f <= C*, so a
/// key <= C* < C (MEET_SPEC Sec. 3 TC1a; MM's "U <= C" clause).
class MeetSafeTermination : public TerminationPolicy {
 public:
  /// "meet-safe".
  std::string name() const override { return "meet-safe"; }
  /// Sound (MEET_SPEC Sec. 3 TC1a).
  bool isSound() const override { return true; }
  /// MEET_SPEC Sec. 3 TC1a.
  std::optional<StopReason> beforeExpansion(const SearchState& state,
                                            const SideChoice& choice) override;
  /// TC1a's smaller top key "k_min" (before an expansion, once C < inf).
  void explainCheck(const SearchState& state, const SideChoice& choice, CheckPhase phase,
                    CheckValues& out) override;
};

}  // namespace btit::btitstar
