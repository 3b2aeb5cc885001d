#include "algorithms/btitstar/MeetTermination.h"

#include <algorithm>
#include <utility>

namespace btit::btitstar {

MeetTermination::MeetTermination(std::string name, MeetConditions conditions)
    : name_(std::move(name)), conditions_(conditions) {}

MeetTermination MeetTermination::meet() {
  return MeetTermination("meet", MeetConditions{});
}

MeetTermination MeetTermination::meetTc2() {
  MeetConditions withTc2;
  withTc2.tc2 = true;
  return MeetTermination("meet-tc2", withTc2);
}

void MeetTermination::begin(const SearchState& state) {
  epsilon_ = state.minimumArcCost();
  snapshot_ = Snapshot();
  refine_ = {false, false};
  dominatedSolution_ = false;
  tc6Blocked_ = false;
  lastExpansionBeforeMidpoint_ = {false, false};
  lastMinKey_ = {kInfinity, kInfinity};
  state.clearPolicyMarks();  // post(v), kept in the search's vertex records
  otherTopKey_ = kInfinity;
  otherTopPivotal_ = false;
}

std::optional<StopReason> MeetTermination::beforeExpansion(const SearchState& state,
                                                           const SideChoice& choice) {
  const Direction other = opposite(choice.side);
  const VertexId otherTop = choice.top[index(other)];
  // MEET_SPEC Sec. 2: Ko, Po from this iteration's choice; an empty side is a non-pivotal top
  // with key infinity (Sec. 1 "Loop end").
  otherTopKey_ = choice.topKey[index(other)];
  otherTopPivotal_ = otherTop != kNoVertex && state.isPivotal(other, otherTop);
  const double C = state.incumbentCost();
  if (!(C < kInfinity)) {
    return std::nullopt;
  }
  if (choice.minKey() >= C) {
    return StopReason::TC1a;  // TC1a
  }
  if (conditions_.tc1b && !otherTopPivotal_ && otherTopKey_ >= C) {
    return StopReason::TC1b;
  }
  if (conditions_.tc2) {
    const VertexId tF = choice.top[0];
    const VertexId tB = choice.top[1];
    // TC2: non-pivotal tops other than Ib whose g-sum plus epsilon exceeds C.
    if (tF != kNoVertex && tB != kNoVertex && !state.isPivotal(Direction::Forward, tF) &&
        !state.isPivotal(Direction::Backward, tB) && tF != snapshot_.meeting &&
        tB != snapshot_.meeting &&
        state.costToCome(Direction::Forward, tF) + state.costToCome(Direction::Backward, tB) +
                epsilon_ >
            C) {
      return StopReason::TC2;
    }
  }
  return std::nullopt;
}

void MeetTermination::onExpansionStart(const SearchState&, Direction, VertexId) {
  candidate_ = Candidate();
  strictMeetingThisExpansion_ = false;
  hasBestSuccessor_ = false;
  bestSuccessorKey_ = kInfinity;
  bestSuccessorF_ = kInfinity;
  bestSuccessorPivotal_ = false;
  minSuccessorKey_ = kInfinity;
}

void MeetTermination::onSuccessor(const SearchState& state, Direction d, VertexId x, VertexId y,
                                  bool) {
  const double C = state.incumbentCost();
  const double gy = state.costToCome(d, y);
  const double hy = state.heuristic(d, y);
  const double ky = state.key(d, y);
  const bool pivY = state.isPivotal(d, y);
  minSuccessorKey_ = std::min(minSuccessorKey_, ky);  // lastMinKey[D]
  if (!(C < kInfinity)) {
    return;
  }
  state.setPolicyMark(d, y);  // post(y): improved once C < inf
  // s*: smallest key; a tie keeps the first unless !over, k = C, y not pivotal, h <= oG.
  if (!hasBestSuccessor_ || ky < bestSuccessorKey_ ||
      (ky == bestSuccessorKey_ && snapshot_.valid && !snapshot_.pastMidpoint && ky == C && !pivY &&
       hy <= snapshot_.meetingOtherG)) {
    hasBestSuccessor_ = true;
    bestSuccessorKey_ = ky;
    bestSuccessorF_ = gy + hy;
    bestSuccessorPivotal_ = pivY;
  }
  if (!snapshot_.valid) {
    return;
  }
  const double gx = state.costToCome(d, x);
  const double hx = state.heuristic(d, x);
  const bool pivX = state.isPivotal(d, x);
  bool refines = false;  // refine[D] (bSoluF_/bSoluB_), sticky
  if (snapshot_.pastMidpoint) {
    // A pivotal y is judged by the meeting's g unless p, x and the side all match (k_y < C).
    const bool byMeetingG =
        pivY && !(snapshot_.parentPivotal && d == snapshot_.meetingSide && pivX);
    refines = byMeetingG ? !snapshot_.heuristicDrops && gy <= snapshot_.meetingG : ky < C;
  } else {
    const bool loose = snapshot_.meetingH >= snapshot_.meetingOtherG ||
                       (pivX && gx != snapshot_.parentG && hx != snapshot_.parentH);
    refines = loose ? ky <= C : ky < C;
  }
  if (refines) {
    refine_[index(d)] = true;
  }
  const bool dom = gx >= snapshot_.parentG && hx >= snapshot_.parentH;
  if (snapshot_.pastMidpoint && !pivX && dom && gy + hy < C) {
    dominatedSolution_ = true;  // domSol (locSol_), sticky
  }
}

bool MeetTermination::onMeeting(const SearchState& state, Direction d, VertexId x, VertexId y,
                                double, bool improving) {
  const double igMin = std::min(state.costToCome(d, y), state.costToCome(opposite(d), y));
  if (improving) {
    // The reference keeps an expansion's first meeting; MEET_SPEC Sec. 1 says keep the best,
    // and each improving meeting is better than the one before it.
    candidate_ = {true, y, x, igMin};
    strictMeetingThisExpansion_ = true;
  } else if (!strictMeetingThisExpansion_ && (candidate_.valid || snapshot_.valid)) {
    // The tie quirk: an equal-cost meeting with a smaller min(g_D, g_Dbar) replaces Ib.
    const double current =
        candidate_.valid ? candidate_.smallerMeetingG : snapshot_.smallerMeetingG;
    if (igMin < current) {
      candidate_ = {true, y, x, igMin};
    }
  }
  return false;
}

void MeetTermination::writeSnapshot(const SearchState& state, Direction d) {
  const Direction other = opposite(d);
  const VertexId m = candidate_.meeting;
  const VertexId p = candidate_.parent;
  Snapshot s;
  s.valid = true;
  s.meeting = m;
  s.meetingSide = d;
  s.meetingG = state.costToCome(d, m);
  s.meetingOtherG = state.costToCome(other, m);
  s.pastMidpoint = s.meetingG > s.meetingOtherG;
  s.parentG = state.costToCome(d, p);
  s.parentH = state.heuristic(d, p);
  s.parentPivotal = s.parentG > s.parentH;
  s.meetingH = state.heuristic(d, m);
  s.meetingKey = state.key(d, m);
  s.meetingPivotal = s.meetingG > s.meetingH;
  s.smallerMeetingG = std::min(s.meetingG, s.meetingOtherG);
  s.heuristicDrops = s.parentH > s.meetingH;
  const VertexId q = state.parent(other, m);
  const double hq = q == kNoVertex ? state.heuristic(other, m) : state.heuristic(other, q);
  const bool pivQ = q != kNoVertex && state.isPivotal(other, q);
  s.pivotalOnlyOnMeetingSide = s.parentPivotal && !pivQ;  // pancake arh
  s.heuristicExact = s.meetingH >= s.meetingOtherG && !s.heuristicDrops &&
                     hq <= state.heuristic(other, m);  // pancake acrt_
  s.lastMinKeyReachedCost = lastMinKey_[index(d)] >= state.incumbentCost();
  snapshot_ = s;
  refine_ = {false, false};
  dominatedSolution_ = false;
  tc6Blocked_ = s.heuristicExact;
}

std::optional<StopReason> MeetTermination::testCertificates(const SearchState& state, Direction d,
                                                            VertexId x) {
  const double C = state.incumbentCost();
  const double gx = state.costToCome(d, x);
  const double hx = state.heuristic(d, x);
  const bool pivX = gx > hx;
  const bool same = d == snapshot_.meetingSide;
  const bool dom = gx >= snapshot_.parentG && hx >= snapshot_.parentH;
  const bool sdom = dom && (gx > snapshot_.parentG || hx > snapshot_.parentH);
  const bool eq = gx == snapshot_.parentG && hx == snapshot_.parentH;
  const bool post = state.policyMark(d, x);
  const bool refined = refine_[index(d)];
  const double Ko = otherTopKey_;
  if (post && Ko < C && bestSuccessorKey_ < C) {
    tc6Blocked_ = true;  // lSpt, before the TCs
  }
  // TC3 (over): the incumbent lies past the midpoint and x is no closer to either end than p.
  if (snapshot_.pastMidpoint) {
    const bool tc3 = pivX ? (snapshot_.parentPivotal && sdom)
                          : (!dominatedSolution_ ? sdom : (snapshot_.heuristicDrops && dom));
    if (tc3 && conditions_.tc3) {
      return StopReason::TC3;
    }
  }
  // TC4 (not over, nothing refined on this side since the meeting).
  if (!snapshot_.pastMidpoint && !refined && !(same && eq && bestSuccessorF_ < C && Ko < C)) {
    bool tc4 = false;
    if (!same) {
      tc4 = dom || bestSuccessorKey_ >= C;
    } else if (!pivX) {
      tc4 = (!eq || hx >= snapshot_.meetingOtherG) &&
            (gx != hx || lastExpansionBeforeMidpoint_[index(opposite(d))]) &&
            ((!bestSuccessorPivotal_ && bestSuccessorKey_ >= C) || dom);
    } else {
      tc4 = sdom || bestSuccessorKey_ >= C;
    }
    if (tc4 && conditions_.tc4) {
      return StopReason::TC4;
    }
  }
  // TC5: even the best new child's plain f reaches C.
  if (conditions_.tc5 && !refined && bestSuccessorF_ >= C &&
      (!same ||
       (snapshot_.lastMinKeyReachedCost && !(same && eq) && !snapshot_.pivotalOnlyOnMeetingSide &&
        (!snapshot_.pastMidpoint || !bestSuccessorPivotal_)))) {
    return StopReason::TC5;
  }
  // TC6: x postdates the incumbent, h was not exact at the meeting, cheapest child k >= C.
  if (conditions_.tc6 && post && !tc6Blocked_ && !snapshot_.pastMidpoint &&
      !bestSuccessorPivotal_ && bestSuccessorKey_ >= C && gx < hx) {
    return StopReason::TC6;
  }
  return std::nullopt;
}

std::optional<StopReason> MeetTermination::afterExpansion(const SearchState& state, Direction d,
                                                          VertexId x) {
  if (candidate_.valid) {  // MEET_SPEC Sec. 2: "if that expansion had a meeting: continue"
    writeSnapshot(state, d);
    return std::nullopt;
  }
  lastMinKey_[index(d)] = minSuccessorKey_;
  if (!(state.incumbentCost() < kInfinity) || !snapshot_.valid) {
    return std::nullopt;
  }
  std::optional<StopReason> reason;
  if (hasBestSuccessor_ && conditions_.any3to6()) {
    reason = testCertificates(state, d, x);
  }
  lastExpansionBeforeMidpoint_[index(d)] =
      state.costToCome(d, x) < state.heuristic(d, x);  // after the TCs
  lastExpansionBeforeMidpoint_[index(opposite(d))] = false;
  return reason;
}

void MeetTermination::explainCheck(const SearchState& state, const SideChoice& choice,
                                   CheckPhase phase, CheckValues& out) {
  const double C = state.incumbentCost();
  if (!(C < kInfinity)) {
    return;
  }
  if (phase == CheckPhase::BeforeExpansion) {
    out.add("k_min", choice.minKey());
    if (conditions_.tc1b) {
      out.add("k_other", otherTopKey_);
      out.add("other_pivotal?", otherTopPivotal_ ? 1.0 : 0.0);
    }
    const VertexId tF = choice.top[0];
    const VertexId tB = choice.top[1];
    if (conditions_.tc2 && tF != kNoVertex && tB != kNoVertex) {
      out.add("gF+gB+eps", state.costToCome(Direction::Forward, tF) +
                               state.costToCome(Direction::Backward, tB) + epsilon_);
    }
    return;
  }
  // afterExpansion tested the certificates only without a meeting in this expansion, with a
  // snapshot and a best successor (the same test as there).
  if (candidate_.valid || !snapshot_.valid || !hasBestSuccessor_ || !conditions_.any3to6()) {
    return;
  }
  out.add("Sk", bestSuccessorKey_);
  out.add("Sf", bestSuccessorF_);
  out.add("past_midpoint?", snapshot_.pastMidpoint ? 1.0 : 0.0);
  out.add("refined?", refine_[index(choice.side)] ? 1.0 : 0.0);
}

}  // namespace btit::btitstar
