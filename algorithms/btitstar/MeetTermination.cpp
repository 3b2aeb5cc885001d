#include "algorithms/btitstar/MeetTermination.h"

#include <algorithm>
#include <utility>

namespace btit::btitstar {

std::optional<StopReason> Tc1aTermination::beforeExpansion(const SearchState& state,
                                                           const SideChoice& choice) {
  // MEET_SPEC Sec. 3 TC1a: k-underbar >= C.
  if (state.incumbentCost() < kInfinity && choice.minKey() >= state.incumbentCost()) {
    return StopReason::TC1a;
  }
  return std::nullopt;
}

MeetTermination::MeetTermination(std::string name, MeetConditions conditions)
    : name_(std::move(name)), conditions_(conditions) {}

void MeetTermination::begin(const SearchState& state) {
  epsilon_ = state.minimumArcCost();
  snap_ = Snapshot();
  refine_ = {false, false};
  domSol_ = false;
  lSpt_ = false;
  lowPrev_ = {false, false};
  lastMinKey_ = {kInfinity, kInfinity};
  for (auto& p : post_) {
    p.assign((state.vertexCount() + 63) / 64, 0);
  }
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
        !state.isPivotal(Direction::Backward, tB) && tF != snap_.meeting && tB != snap_.meeting &&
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
  hadStrict_ = false;
  hasStar_ = false;
  starKey_ = kInfinity;
  starF_ = kInfinity;
  starPivotal_ = false;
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
  post_[index(d)][y / 64] |= std::uint64_t{1} << (y % 64);  // post(y): improved once C < inf
  // s*: smallest key; a tie keeps the first unless !over, k = C, y not pivotal, h <= oG.
  if (!hasStar_ || ky < starKey_ ||
      (ky == starKey_ && snap_.valid && !snap_.over && ky == C && !pivY && hy <= snap_.oG)) {
    hasStar_ = true;
    starKey_ = ky;
    starF_ = gy + hy;
    starPivotal_ = pivY;
  }
  if (!snap_.valid) {
    return;
  }
  const double gx = state.costToCome(d, x);
  const double hx = state.heuristic(d, x);
  const bool pivX = state.isPivotal(d, x);
  bool refines = false;  // refine[D] (bSoluF_/bSoluB_), sticky
  if (snap_.over) {
    // A pivotal y is judged by the meeting's g unless p, x and the side all match (k_y < C).
    const bool byMeetingG = pivY && !(snap_.pPiv && d == snap_.side && pivX);
    refines = byMeetingG ? !snap_.drop && gy <= snap_.mG : ky < C;
  } else {
    const bool loose = snap_.mH >= snap_.oG || (pivX && gx != snap_.pG && hx != snap_.pH);
    refines = loose ? ky <= C : ky < C;
  }
  if (refines) {
    refine_[index(d)] = true;
  }
  const bool dom = gx >= snap_.pG && hx >= snap_.pH;
  if (snap_.over && !pivX && dom && gy + hy < C) {
    domSol_ = true;  // domSol (locSol_), sticky
  }
}

bool MeetTermination::onMeeting(const SearchState& state, Direction d, VertexId x, VertexId y,
                                double, bool improving) {
  const double igMin = std::min(state.costToCome(d, y), state.costToCome(opposite(d), y));
  if (improving) {
    // The reference keeps an expansion's first meeting; MEET_SPEC Sec. 1 says keep the best,
    // and each improving meeting is better than the one before it.
    candidate_ = {true, y, x, igMin};
    hadStrict_ = true;
  } else if (!hadStrict_ && (candidate_.valid || snap_.valid)) {
    // The tie quirk: an equal-cost meeting with a smaller min(g_D, g_Dbar) replaces Ib.
    const double current = candidate_.valid ? candidate_.igMin : snap_.igMin;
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
  s.side = d;
  s.mG = state.costToCome(d, m);
  s.oG = state.costToCome(other, m);
  s.over = s.mG > s.oG;
  s.pG = state.costToCome(d, p);
  s.pH = state.heuristic(d, p);
  s.pPiv = s.pG > s.pH;
  s.mH = state.heuristic(d, m);
  s.mKey = state.key(d, m);
  s.mPiv = s.mG > s.mH;
  s.igMin = std::min(s.mG, s.oG);
  s.drop = s.pH > s.mH;
  const VertexId q = state.parent(other, m);
  const double hq = q == kNoVertex ? state.heuristic(other, m) : state.heuristic(other, q);
  const bool pivQ = q != kNoVertex && state.isPivotal(other, q);
  s.arh = s.pPiv && !pivQ;                                               // pancake arh
  s.exact = s.mH >= s.oG && !s.drop && hq <= state.heuristic(other, m);  // pancake acrt_
  s.cbt = lastMinKey_[index(d)] >= state.incumbentCost();
  snap_ = s;
  refine_ = {false, false};
  domSol_ = false;
  lSpt_ = s.exact;
}

std::optional<StopReason> MeetTermination::testCertificates(const SearchState& state, Direction d,
                                                            VertexId x) {
  const double C = state.incumbentCost();
  const double gx = state.costToCome(d, x);
  const double hx = state.heuristic(d, x);
  const bool pivX = gx > hx;
  const bool same = d == snap_.side;
  const bool dom = gx >= snap_.pG && hx >= snap_.pH;
  const bool sdom = dom && (gx > snap_.pG || hx > snap_.pH);
  const bool eq = gx == snap_.pG && hx == snap_.pH;
  const bool post = ((post_[index(d)][x / 64] >> (x % 64)) & 1U) != 0;
  const bool refined = refine_[index(d)];
  const double Ko = otherTopKey_;
  if (post && Ko < C && starKey_ < C) {
    lSpt_ = true;  // lSpt, before the TCs
  }
  // TC3 (over): the incumbent lies past the midpoint and x is no closer to either end than p.
  if (snap_.over) {
    const bool tc3 = pivX ? (snap_.pPiv && sdom) : (!domSol_ ? sdom : (snap_.drop && dom));
    if (tc3 && conditions_.tc3) {
      return StopReason::TC3;
    }
  }
  // TC4 (not over, nothing refined on this side since the meeting).
  if (!snap_.over && !refined && !(same && eq && starF_ < C && Ko < C)) {
    bool tc4 = false;
    if (!same) {
      tc4 = dom || starKey_ >= C;
    } else if (!pivX) {
      tc4 = (!eq || hx >= snap_.oG) && (gx != hx || lowPrev_[index(opposite(d))]) &&
            ((!starPivotal_ && starKey_ >= C) || dom);
    } else {
      tc4 = sdom || starKey_ >= C;
    }
    if (tc4 && conditions_.tc4) {
      return StopReason::TC4;
    }
  }
  // TC5: even the best new child's plain f reaches C.
  if (conditions_.tc5 && !refined && starF_ >= C &&
      (!same || (snap_.cbt && !(same && eq) && !snap_.arh && (!snap_.over || !starPivotal_)))) {
    return StopReason::TC5;
  }
  // TC6: x postdates the incumbent, h was not exact at the meeting, cheapest child k >= C.
  if (conditions_.tc6 && post && !lSpt_ && !snap_.over && !starPivotal_ && starKey_ >= C &&
      gx < hx) {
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
  if (!(state.incumbentCost() < kInfinity) || !snap_.valid) {
    return std::nullopt;
  }
  std::optional<StopReason> reason;
  if (hasStar_ && conditions_.any3to6()) {
    reason = testCertificates(state, d, x);
  }
  lowPrev_[index(d)] = state.costToCome(d, x) < state.heuristic(d, x);  // after the TCs
  lowPrev_[index(opposite(d))] = false;
  return reason;
}

void FirstIntersectionThenMeet::begin(const SearchState& state) {
  firstIntersection_ = !(state.incumbentCost() < kInfinity);
  meet_.begin(state);
}

std::optional<StopReason> FirstIntersectionThenMeet::beforeExpansion(const SearchState& state,
                                                                     const SideChoice& choice) {
  if (firstIntersection_) {
    return std::nullopt;
  }
  return meet_.beforeExpansion(state, choice);
}

void FirstIntersectionThenMeet::onExpansionStart(const SearchState& state, Direction d,
                                                 VertexId x) {
  if (!firstIntersection_) {
    meet_.onExpansionStart(state, d, x);
  }
}

void FirstIntersectionThenMeet::onSuccessor(const SearchState& state, Direction d, VertexId x,
                                            VertexId y, bool queued) {
  if (!firstIntersection_) {
    meet_.onSuccessor(state, d, x, y, queued);
  }
}

bool FirstIntersectionThenMeet::onMeeting(const SearchState& state, Direction d, VertexId x,
                                          VertexId y, double cost, bool improving) {
  if (firstIntersection_) {
    return improving;  // Alg. 2 l. 18-19
  }
  return meet_.onMeeting(state, d, x, y, cost, improving);
}

std::optional<StopReason> FirstIntersectionThenMeet::afterExpansion(const SearchState& state,
                                                                    Direction d, VertexId x) {
  if (firstIntersection_) {
    return std::nullopt;
  }
  return meet_.afterExpansion(state, d, x);
}

}  // namespace btit::btitstar
