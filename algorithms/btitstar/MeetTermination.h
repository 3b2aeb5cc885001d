// MEET's termination conditions (MEET_SPEC Sec. 1-3), reproduced faithfully: the `meet` and
// `meet-tc2` policies and the single-condition ablations of btit_theorem1.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::btitstar {

/// Which of MEET's conditions a MeetTermination tests besides TC1a (always on).
struct MeetConditions {
  bool tc1b = true;  ///< TC1b: the other top is not pivotal and its key reached C.
  bool tc2 = false;  ///< TC2: g-sum of non-pivotal tops plus epsilon exceeds C.
  bool tc3 = true;   ///< TC3: after-expansion certificate, incumbent past the midpoint.
  bool tc4 = true;   ///< TC4: after-expansion certificate, incumbent before the midpoint.
  bool tc5 = true;   ///< TC5: after-expansion certificate on plain f.
  bool tc6 = true;   ///< TC6: after-expansion certificate on post-incumbent vertices.
  /// Any of TC3-TC6.
  bool any3to6() const { return tc3 || tc4 || tc5 || tc6; }
  /// Any condition besides TC1a: each is unsound on weighted graphs (MEET_SPEC Sec. 3).
  bool anyBeyondTc1a() const { return tc1b || tc2 || any3to6(); }
};

/// MEET's termination, reference-faithful (MEET_SPEC Sec. 1-3, base variant: the pancake
/// flavour where the spec separates pancake and grid, i.e. `exact` and `arh`). TC1b and
/// TC3-TC6 are NOT sound on weighted graphs (MEET_SPEC headline, regression cases R1 and R2):
/// this policy exists for reproduction and ablation; meet-safe or mm are the sound choices.
///
/// Readings where the spec is silent (documented in README.md): an empty queue's top is
/// non-pivotal with key infinity; TC3-TC6 and the flags need a snapshot, i.e. a meeting in this
/// search (with only an initial incumbent C0, TC1 and TC2 still apply); a meeting vertex
/// without a parent on the other side (that side's root) reads as its own parent for `exact`
/// and as non-pivotal for `arh`; lowPrev is updated after every non-meeting expansion once a
/// snapshot exists.
class MeetTermination : public TerminationPolicy {
 public:
  /// A policy testing TC1a plus the conditions selected by conditions, registered as name.
  MeetTermination(std::string name, MeetConditions conditions);
  /// `meet`: TC1 (a, b) and TC3-TC6, the reference's conditions without TC2.
  static MeetTermination meet();
  /// `meet-tc2`: `meet` plus TC2, MEET's cheap stand-in for MM's g clause.
  static MeetTermination meetTc2();
  /// The registry name given at construction.
  std::string name() const override { return name_; }
  /// Sound only when it tests TC1a alone (then it is meet-safe); `meet` and `meet-tc2` are not.
  bool isSound() const override { return !conditions_.anyBeyondTc1a(); }
  /// MEET's flags read the successors it prunes, so they get their g recorded.
  bool recordsPrunedSuccessors() const override { return true; }
  /// Resets the snapshot and every flag (MEET_SPEC Sec. 1).
  void begin(const SearchState& state) override;
  /// TC1 (a, b) and optionally TC2 (MEET_SPEC Sec. 3); records Ko and Po.
  std::optional<StopReason> beforeExpansion(const SearchState& state,
                                            const SideChoice& choice) override;
  /// Starts the per-expansion quantities of MEET_SPEC Sec. 1.
  void onExpansionStart(const SearchState& state, Direction d, VertexId x) override;
  /// Updates s*, the minimum successor key, post, refine and domSol.
  void onSuccessor(const SearchState& state, Direction d, VertexId x, VertexId y,
                   bool queued) override;
  /// Keeps the expansion's best meeting, with the equal-cost tie quirk.
  bool onMeeting(const SearchState& state, Direction d, VertexId x, VertexId y, double cost,
                 bool improving) override;
  /// Writes the snapshot after a meeting expansion, else tests TC3-TC6 (MEET_SPEC Sec. 2-3).
  std::optional<StopReason> afterExpansion(const SearchState& state, Direction d,
                                           VertexId x) override;
  /// Once C < inf. Before an expansion: TC1a's "k_min"; with TC1b the other top's key
  /// "k_other" and "other_pivotal?" (1 or 0); with TC2 and two tops "gF+gB+eps". After an
  /// expansion that tested TC3-TC6: the best new child's key "Sk" and f "Sf", and the flags
  /// "past_midpoint?" and "refined?" (1 or 0) that select among the certificates.
  void explainCheck(const SearchState& state, const SideChoice& choice, CheckPhase phase,
                    CheckValues& out) override;

 private:
  // The incumbent's snapshot, written after the expansion that met; the names of MEET_SPEC
  // Sec. 1 (the reference's in parentheses) beside each field.
  struct Snapshot {
    bool valid = false;                          // a meeting happened in this search
    VertexId meeting = kNoVertex;                // Ib: the meeting vertex m
    Direction meetingSide = Direction::Forward;  // dirM (IbDir_): the side that expanded p
    bool pastMidpoint = false;                   // over (Ih_): g_D(m) > g_Dbar(m)
    double parentG = 0.0;                        // pG (prtIbG_): g_D(p), p = m's parent on D
    double parentH = 0.0;                        // pH (prtIbH_): h_D(p)
    bool parentPivotal = false;                  // pPiv (prtI_): g_D(p) > h_D(p)
    double meetingG = 0.0;                       // mG (IMV_): g_D(m)
    double meetingH = 0.0;                       // mH (IMV_): h_D(m)
    double meetingKey = 0.0;                     // mKey (IMV_): k_D(m)
    bool meetingPivotal = false;                 // mPiv (IMV_): g_D(m) > h_D(m)
    double meetingOtherG = 0.0;                  // oG (lnh_): g_Dbar(m)
    double smallerMeetingG = kInfinity;          // IGMin: min(g_D(m), g_Dbar(m)), tie rule
    bool heuristicDrops = false;                 // drop (arch_): h_D(p) > h_D(m)
    bool pivotalOnlyOnMeetingSide = false;       // arh: pPiv and not piv_Dbar(parent_Dbar(m))
    bool heuristicExact = false;                 // exact (acrt_), pancake flavour
    bool lastMinKeyReachedCost = false;          // cbt (c_bt): lastMinKey[D] >= C
  };
  // The best meeting of the current expansion, written into the snapshot after its loop.
  struct Candidate {
    bool valid = false;
    VertexId meeting = kNoVertex;        // m
    VertexId parent = kNoVertex;         // p, the expanded vertex
    double smallerMeetingG = kInfinity;  // IGMin of this meeting
  };

  void writeSnapshot(const SearchState& state, Direction d);
  std::optional<StopReason> testCertificates(const SearchState& state, Direction d, VertexId x);

  std::string name_;
  MeetConditions conditions_;
  double epsilon_ = 0.0;  // the cheapest arc cost, TC2's epsilon
  Snapshot snapshot_;
  std::array<bool, 2> refine_{false, false};  // refine[D] (bSoluF_/bSoluB_), sticky
  bool dominatedSolution_ = false;            // domSol (locSol_), sticky
  bool tc6Blocked_ = false;                   // lSpt: TC6 may not fire while it is set
  // lowPrev[D]: the last expansion on D was of a vertex before the midpoint (g < h).
  std::array<bool, 2> lastExpansionBeforeMidpoint_{false, false};
  std::array<double, 2> lastMinKey_{kInfinity, kInfinity};  // lastMinKey[D]
  // post(v) per direction (Spt_) is SearchState::policyMark: the flag is written at every
  // successor's random place, and a table of its own (a byte or a bit per vertex) missed the
  // cache on a 1e6-vertex graph where the vertex's record, just written by the search, does not
  // (experiments/bench: Termination/meet/1e6).
  double otherTopKey_ = kInfinity;  // Ko
  bool otherTopPivotal_ = false;    // Po
  // Per expansion.
  Candidate candidate_;
  bool strictMeetingThisExpansion_ = false;  // an improving meeting happened in this expansion
  bool hasBestSuccessor_ = false;            // s* exists: some successor improved
  double bestSuccessorKey_ = kInfinity;      // Sk: k(s*)
  double bestSuccessorF_ = kInfinity;        // Sf: f(s*)
  bool bestSuccessorPivotal_ = false;        // sP: piv(s*)
  double minSuccessorKey_ = kInfinity;       // becomes lastMinKey[D]
};

}  // namespace btit::btitstar
