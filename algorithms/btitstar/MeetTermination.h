// MEET's termination conditions (MEET_SPEC Sec. 1-3), reproduced faithfully, and the sound
// TC1a-only variant.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::btitstar {

/// TC1a only (`meet-safe`): stop before an expansion once the smaller top key reaches C. Sound
/// on weighted graphs: a cheaper path keeps a frontier vertex with g <= C*/2 and f <= C*, so a
/// key <= C* < C (MEET_SPEC Sec. 3 TC1a; MM's "U <= C" clause).
class Tc1aTermination : public TerminationPolicy {
 public:
  /// "meet-safe".
  std::string name() const override { return "meet-safe"; }
  /// MEET_SPEC Sec. 3 TC1a.
  std::optional<StopReason> beforeExpansion(const SearchState& state,
                                            const SideChoice& choice) override;
};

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
  /// The registry name given at construction.
  std::string name() const override { return name_; }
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

 private:
  // The incumbent's snapshot; reference names in MEET_SPEC Sec. 1.
  struct Snapshot {
    bool valid = false;
    VertexId meeting = kNoVertex;         // Ib
    Direction side = Direction::Forward;  // dirM
    bool over = false;
    double pG = 0.0, pH = 0.0;
    bool pPiv = false;
    double mG = 0.0, mH = 0.0, mKey = 0.0;
    bool mPiv = false;
    double oG = 0.0;
    double igMin = kInfinity;
    bool drop = false, arh = false, exact = false, cbt = false;
  };
  // The best meeting of the current expansion, written into the snapshot after its loop.
  struct Candidate {
    bool valid = false;
    VertexId meeting = kNoVertex;
    VertexId parent = kNoVertex;
    double igMin = kInfinity;
  };

  void writeSnapshot(const SearchState& state, Direction d);
  std::optional<StopReason> testCertificates(const SearchState& state, Direction d, VertexId x);

  std::string name_;
  MeetConditions conditions_;
  double epsilon_ = 0.0;
  Snapshot snap_;
  std::array<bool, 2> refine_{false, false};  // bSoluF_/bSoluB_
  bool domSol_ = false;                       // locSol_
  bool lSpt_ = false;
  std::array<bool, 2> lowPrev_{false, false};
  std::array<double, 2> lastMinKey_{kInfinity, kInfinity};
  // post(v) per direction (Spt_), one bit per vertex: the flag is written at every successor's
  // random place, and a byte table of a 1e6-vertex graph (1 MB per side) misses the cache
  // where a bit table (125 kB) stays in L2 (experiments/bench: Termination/meet/1e6).
  std::array<std::vector<std::uint64_t>, 2> post_;
  double otherTopKey_ = kInfinity;  // Ko
  bool otherTopPivotal_ = false;    // Po
  // Per expansion.
  Candidate candidate_;
  bool hadStrict_ = false;
  bool hasStar_ = false;
  double starKey_ = kInfinity, starF_ = kInfinity;  // Sk, Sf
  bool starPivotal_ = false;                        // sP
  double minSuccessorKey_ = kInfinity;
};

/// The paper's policy (`first-intersection-then-meet`, Sec. IV-A "Termination Condition"):
/// stop at the first intersection while no incumbent exists when the search starts (C0 = inf),
/// then MEET's TC1 and TC3-TC6, without TC2.
class FirstIntersectionThenMeet : public TerminationPolicy {
 public:
  /// "first-intersection-then-meet".
  std::string name() const override { return "first-intersection-then-meet"; }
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

 private:
  bool firstIntersection_ = true;
  MeetTermination meet_{"meet", MeetConditions{}};  // TC1, TC3-TC6: no TC2
};

}  // namespace btit::btitstar
