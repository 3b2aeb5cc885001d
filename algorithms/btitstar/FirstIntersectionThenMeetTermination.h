// The paper's own termination policy, `first-intersection-then-meet` (Sec. IV-A).
#pragma once

#include <optional>
#include <string>

#include "algorithms/btitstar/MeetTermination.h"
#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::btitstar {

/// The paper's policy (`first-intersection-then-meet`, Sec. IV-A "Termination Condition"):
/// stop at the first intersection while no incumbent exists when the search starts (C0 = inf),
/// then MEET's TC1 and TC3-TC6, without TC2. Not sound: neither phase is (MEET_SPEC Sec. 3).
class FirstIntersectionThenMeetTermination : public TerminationPolicy {
 public:
  /// "first-intersection-then-meet".
  std::string name() const override { return "first-intersection-then-meet"; }
  /// Not sound: the first intersection and MEET's TC1b, TC3-TC6 may stop above the optimum.
  bool isSound() const override { return false; }
  /// Chooses the phase from the initial incumbent.
  void begin(const SearchState& state) override;
  /// MEET records pruned successors; the first-intersection phase does not need them.
  bool recordsPrunedSuccessors() const override { return !firstIntersection_; }
  /// Delegates to MEET in the MEET phase.
  std::optional<StopReason> beforeExpansion(const SearchState& state,
                                            const SideChoice& choice) override;
  /// Delegates to MEET in the MEET phase.
  void onExpansionStart(const SearchState& state, Direction d, VertexId x) override;
  /// Delegates to MEET in the MEET phase.
  void onSuccessor(const SearchState& state, Direction d, VertexId x, VertexId y,
                   bool queued) override;
  /// Ends the search at the first improving meeting in the first-intersection phase.
  bool onMeeting(const SearchState& state, Direction d, VertexId x, VertexId y, double cost,
                 bool improving) override;
  /// Delegates to MEET in the MEET phase.
  std::optional<StopReason> afterExpansion(const SearchState& state, Direction d,
                                           VertexId x) override;
  /// MEET's values in the MEET phase; nothing in the first-intersection phase (it compares
  /// nothing: the first improving meeting ends the search).
  void explainCheck(const SearchState& state, const SideChoice& choice, CheckPhase phase,
                    CheckValues& out) override;

 private:
  bool firstIntersection_ = true;  // the phase: no incumbent when this search began
  MeetTermination meet_ = MeetTermination::meet();  // TC1, TC3-TC6: no TC2
};

}  // namespace btit::btitstar
