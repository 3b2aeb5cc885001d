#include "algorithms/btitstar/BidirectionalSearch.h"

#include <algorithm>
#include <array>
#include <utility>

namespace btit::btitstar {

namespace {

SearchSide sideOf(Direction d) {
  return d == Direction::Forward ? SearchSide::Forward : SearchSide::Backward;
}

}  // namespace

bool BidirectionalSearch::LaterEntry::operator()(const QueueEntry& a, const QueueEntry& b) const {
  // std::priority_queue pops the greatest element: "a later than b" puts b first. Order: key,
  // then smaller g (BTIT*'s {g + h', g} key, MEET_SPEC Sec. 5.1), then smaller h, then FIFO.
  if (a.key != b.key) {
    return a.key > b.key;
  }
  if (a.g != b.g) {
    return a.g > b.g;
  }
  if (a.h != b.h) {
    return a.h > b.h;
  }
  return a.order > b.order;
}

BidirectionalSearch::BidirectionalSearch(SearchGraph& graph, const SearchOptions& options)
    : BidirectionalSearch(graph, options, makeTerminationPolicy(options.termination)) {}

BidirectionalSearch::BidirectionalSearch(SearchGraph& graph, SearchOptions options,
                                         std::unique_ptr<TerminationPolicy> policy)
    : graph_(graph), options_(std::move(options)), policy_(std::move(policy)) {
  checkInflation(options_.inflation);
}

void BidirectionalSearch::setInflation(double e) {
  checkInflation(e);
  options_.inflation = e;
}

BidirectionalSearch::Clock::duration BidirectionalSearch::HookClock::readCost() {
  // The median interval between two back-to-back clock reads, measured once per process: a
  // timed hook call's interval holds the hook and about one read.
  static const Clock::duration cost = [] {
    std::array<Clock::duration, 101> intervals;
    for (auto& interval : intervals) {
      const auto t0 = Clock::now();
      interval = Clock::now() - t0;
    }
    std::nth_element(intervals.begin(), intervals.begin() + 50, intervals.end());
    return intervals[50];
  }();
  return cost;
}

double BidirectionalSearch::HookClock::estimateSeconds() const {
  const double read = std::chrono::duration<double>(readCost()).count();
  double seconds = 0.0;
  for (std::size_t h = 0; h < kHooks; ++h) {
    if (timed[h] > 0) {
      const double measured = std::chrono::duration<double>(time[h]).count();
      const double hooks = std::max(0.0, measured - read * static_cast<double>(timed[h]));
      seconds += hooks * static_cast<double>(calls[h]) / static_cast<double>(timed[h]);
    }
  }
  return seconds;
}

void BidirectionalSearch::queue(Direction d, VertexId v) {
  const SearchState& s = *state_;
  queues_[index(d)].push({s.key(d, v), s.costToCome(d, v), s.heuristic(d, v), nextOrder_++, v});
  HookTimer timer(hookClock_, kQueued);
  policy_->onQueued(s, d, v);
}

const BidirectionalSearch::QueueEntry* BidirectionalSearch::top(Direction d) {
  return liveTop(queues_[index(d)], *state_, d);
}

std::vector<VertexId> BidirectionalSearch::meetingPath(VertexId y, VertexId& join) {
  const SearchState& s = *state_;
  // The forward half start .. y and the backward half y .. goal, both along tree parents.
  const std::vector<VertexId> forwardHalf =
      pathFromRoot(y, [&s](VertexId v) { return s.parent(Direction::Forward, v); });
  const std::vector<VertexId> backwardHalf =
      branchToRoot(y, [&s](VertexId v) { return s.parent(Direction::Backward, v); });
  // The halves may share a vertex besides y (a tree changed since the other side's meeting
  // test saw it). Joining at the shared vertex nearest the goal removes every repeat and only
  // shortens the path; its cost is then g_F + g_B there, as both halves' ancestors are closed.
  for (std::size_t k = 0; k < forwardHalf.size(); ++k) {
    positionInPath_[forwardHalf[k]] = k;  // O(path length), not quadratic, on long paths
  }
  std::size_t joinB = 0;
  std::size_t joinF = forwardHalf.size() - 1;
  for (std::size_t k = backwardHalf.size(); k-- > 0;) {
    if (positionInPath_[backwardHalf[k]] != kNotOnPath) {
      joinB = k;
      joinF = positionInPath_[backwardHalf[k]];
      break;
    }
  }
  for (VertexId v : forwardHalf) {
    positionInPath_[v] = kNotOnPath;
  }
  join = backwardHalf[joinB];
  std::vector<VertexId> path(forwardHalf.begin(), forwardHalf.begin() + joinF + 1);
  path.insert(path.end(), backwardHalf.begin() + joinB + 1, backwardHalf.end());
  return path;
}

std::optional<bool> BidirectionalSearch::knownValidity(VertexId tail, VertexId head) {
  const auto it = learned_.find(edgeKey(tail, head));
  if (it != learned_.end()) {
    return it->second;
  }
  return graph_.knownValidity(Direction::Forward, tail, head);
}

bool BidirectionalSearch::abortRequested() {
  if (!aborted_ && options_.abort && options_.abort()) {
    aborted_ = true;
  }
  return aborted_;
}

bool BidirectionalSearch::validatePath(const std::vector<VertexId>& path, SearchResult& result) {
  // LazySP's "forward" edge selector: check the unknown edges from the start, stop at the
  // first invalid one (it alone forces the re-run).
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const VertexId tail = path[k];
    const VertexId head = path[k + 1];
    const std::optional<bool> known = knownValidity(tail, head);
    if (known && *known) {
      continue;
    }
    bool valid = false;
    if (!known) {
      if (abortRequested()) {
        return false;  // not a rejection: the caller reads aborted_
      }
      ++result.edgesEvaluated;
      valid = graph_.isValid(Direction::Forward, tail, head);
      learned_[edgeKey(tail, head)] = valid;
      if (options_.events) {
        options_.events->edgeChecked(SearchSide::Forward, tail, head, valid);
      }
    }
    if (!valid) {
      invalidTail_ = tail;
      invalidHead_ = head;
      return false;
    }
  }
  return true;
}

void BidirectionalSearch::acceptMeeting(std::vector<VertexId> path, VertexId join,
                                        SearchResult& result) {
  SearchState& s = *state_;
  s.incumbentCost_ =
      s.costToCome(Direction::Forward, join) + s.costToCome(Direction::Backward, join);
  result.cost = s.incumbentCost_;
  result.path = std::move(path);
  ++result.improvements;
  if (options_.events) {
    options_.events->improved(result.cost, result.path);
  }
  if (options_.onImprovement) {
    options_.onImprovement(result.cost, result.path, result.totalExpansions());
  }
}

void BidirectionalSearch::resetSubtree(Direction d, std::vector<VertexId>& changed) {
  SearchState& s = *state_;
  // Forward tree edge tail -> head: parent_F(head) = tail; backward: parent_B(tail) = head.
  const VertexId top = d == Direction::Forward ? invalidHead_ : invalidTail_;
  const VertexId above = d == Direction::Forward ? invalidTail_ : invalidHead_;
  if (s.parent(d, top) != above) {
    return;
  }
  const std::size_t n = s.vertexCount();
  subtreeMark_.assign(n, 0);
  subtreeMark_[top] = 1;
  for (VertexId v = 0; v < n; ++v) {
    if (subtreeMark_[v] != 0 || !(s.costToCome(d, v) < kInfinity)) {
      continue;
    }
    chain_.clear();
    VertexId w = v;
    while (w != kNoVertex && subtreeMark_[w] == 0) {
      chain_.push_back(w);
      w = s.parent(d, w);
    }
    const char mark = w == kNoVertex ? 2 : subtreeMark_[w];
    for (VertexId c : chain_) {
      subtreeMark_[c] = mark;
    }
  }
  for (VertexId v = 0; v < n; ++v) {
    if (subtreeMark_[v] == 1) {
      SearchState::Record& r = s.record(d, v);
      r.g = kInfinity;
      r.parent = kNoVertex;
      r.closed = false;  // reopened: its g came through the invalid edge
      changed.push_back(v);
      if (options_.events) {
        options_.events->detached(sideOf(d), v);
      }
    }
  }
}

void BidirectionalSearch::rederive(Direction d, VertexId v) {
  SearchState& s = *state_;
  const bool forward = d == Direction::Forward;
  double best = kInfinity;
  VertexId bestParent = kNoVertex;
  graph_.neighbours(opposite(d), v, repairArcs_);  // the arcs into v on side d
  for (const Arc& arc : repairArcs_) {
    const VertexId u = arc.target;
    if (!s.isClosed(d, u) || !(s.costToCome(d, u) + arc.cost < best)) {
      continue;
    }
    const std::optional<bool> known = forward ? knownValidity(u, v) : knownValidity(v, u);
    if (known && !*known) {
      continue;
    }
    best = s.costToCome(d, u) + arc.cost;
    bestParent = u;
  }
  if (bestParent == kNoVertex) {
    return;
  }
  const double gOther = s.costToCome(opposite(d), v);
  const double C = s.incumbentCost();
  const bool improvingMeeting = gOther < kInfinity && best + gOther < C;
  const bool pruned = prune_ && C < kInfinity && !(s.keyFor(d, v, best) < C) && !improvingMeeting;
  if (pruned && !recordPruned_) {
    return;
  }
  s.record(d, v).g = best;
  s.record(d, v).parent = bestParent;
  if (options_.events) {
    options_.events->reached(sideOf(d), v, bestParent, best);
  }
  if (!pruned) {
    queue(d, v);
  }
}

BidirectionalSearch::ExpansionEnd BidirectionalSearch::repair(SearchResult& result) {
  SearchState& s = *state_;
  // Work list of (side, vertex) whose g changed and whose meeting must be re-tested, as an
  // expansion tests the meeting of every g it sets.
  std::vector<std::pair<Direction, VertexId>> retest;
  auto resetAndRederive = [&] {
    for (Direction d : kDirections) {
      std::vector<VertexId> changed;
      resetSubtree(d, changed);
      result.repairedVertices += changed.size();
      for (VertexId v : changed) {
        rederive(d, v);  // closed predecessors are all outside the subtree, so order is free
      }
      for (VertexId v : changed) {
        retest.emplace_back(d, v);
      }
    }
  };
  resetAndRederive();
  while (!retest.empty()) {
    const auto [d, v] = retest.back();
    retest.pop_back();
    const double g = s.costToCome(d, v);
    const double gOther = s.costToCome(opposite(d), v);
    if (!(g < kInfinity && gOther < kInfinity && g + gOther < s.incumbentCost())) {
      continue;
    }
    VertexId join = kNoVertex;
    std::vector<VertexId> path = meetingPath(v, join);
    if (!validatePath(path, result)) {
      if (aborted_) {
        return ExpansionEnd::Aborted;
      }
      ++result.lazyRepairs;
      resetAndRederive();  // v's path used the new invalid edge, so v is re-tested too
      continue;
    }
    acceptMeeting(std::move(path), join, result);
    if (options_.events) {
      options_.events->met(sideOf(d), s.parent(d, v), v, g + gOther, true);
    }
    bool stop = false;
    {
      HookTimer timer(hookClock_, kMeeting);
      stop = policy_->onMeeting(s, d, s.parent(d, v), v, g + gOther, true);
    }
    if (stop) {
      return ExpansionEnd::FirstIntersection;
    }
  }
  return ExpansionEnd::Continue;
}

bool BidirectionalSearch::inPreviousTree(VertexId tail, VertexId head) const {
  // Forward tree: parent_F(head) = tail; backward tree: parent_B(tail) = head (the backward
  // parent is the next vertex towards the goal). Vertices added since have no entry.
  const auto& pF = previousParent_[index(Direction::Forward)];
  const auto& pB = previousParent_[index(Direction::Backward)];
  return (head < pF.size() && pF[head] == tail) || (tail < pB.size() && pB[tail] == head);
}

template <bool kRecord>
BidirectionalSearch::ExpansionEnd BidirectionalSearch::expand(Direction d, SearchResult& result) {
  SearchState& s = *state_;
  const Direction other = opposite(d);
  const std::size_t i = index(d);
  const bool forward = d == Direction::Forward;
  const QueueEntry* entry = top(d);
  const VertexId x = entry->vertex;
  if constexpr (kRecord) {
    options_.events->expanded(sideOf(d), x, s.costToCome(d, x), entry->key);
  }
  queues_[i].pop();
  s.record(d, x).closed = true;  // Alg. 2 l. 1: x joins the tree of d for good (no reopening)
  ++result.expansions[i];
  if (options_.recordExpansions) {
    result.expanded.push_back({d, x, s.costToCome(d, x)});
  }
  {
    HookTimer timer(hookClock_, kStart);
    policy_->onExpansionStart(s, d, x);
  }

  const double gx = s.costToCome(d, x);
  graph_.neighbours(d, x, arcs_);
  for (const Arc& arc : arcs_) {  // Alg. 2 l. 2
    const VertexId y = arc.target;
    if (s.isClosed(d, y)) {
      continue;
    }
    const double gy = gx + arc.cost;
    if (!(gy < s.costToCome(d, y))) {
      continue;  // Alg. 2 l. 8
    }
    const double gOther = s.costToCome(other, y);
    const double C = s.incumbentCost();
    const bool improvingMeeting = gOther < kInfinity && gy + gOther < C;
    // MEET_SPEC Sec. 1 "Pruning": once C < inf a successor enters the queue only if k < C;
    // improving meeting vertices always do. Skipping it before its collision check saves the
    // check (as the BTIT* reference does); MEET's conditions need its g, so they record it.
    const bool pruned = prune_ && C < kInfinity && !(s.keyFor(d, y, gy) < C) && !improvingMeeting;
    if (pruned && !recordPruned_) {
      continue;
    }
    const VertexId tail = forward ? x : y;  // the directed edge the arc stands for
    const VertexId head = forward ? y : x;
    if (lazy_) {
      // Lazy: an edge of unknown validity is taken as valid; only a known-invalid one is
      // skipped. The edges are checked when a path through them would become the incumbent.
      const std::optional<bool> known = knownValidity(tail, head);
      if (known && !*known) {
        continue;
      }
    } else if (inPreviousTree(tail, head)) {
      ++result.reWalkedEdges;  // persist: re-walked without a collision check (Alg. 2 l. 5-7)
    } else {
      // An edge whose validity the graph already knows costs no termination check: a
      // persistent search re-walks its trees after every batch over arcs checked before, and
      // the condition (a clock read) then took more time than the edges (4% of a 2 s run).
      const std::optional<bool> known = graph_.knownValidity(d, x, y);
      if (!known && abortRequested()) {
        return ExpansionEnd::Aborted;  // x stays closed; only checked edges are in the trees
      }
      ++result.edgesEvaluated;
      bool valid = false;
      if (known) {
        valid = *known;
      } else {
        valid = graph_.isValid(d, x, y);
        if constexpr (kRecord) {
          options_.events->edgeChecked(sideOf(d), tail, head, valid);
        }
      }
      if (!valid) {
        continue;  // Alg. 2 l. 9-10: non-lazy, before g is set
      }
    }
    s.record(d, y).g = gy;  // Alg. 2 l. 11-13
    s.record(d, y).parent = x;
    if constexpr (kRecord) {
      options_.events->reached(sideOf(d), y, x, gy);
    }
    if (!pruned) {
      queue(d, y);  // Alg. 2 l. 21-22
    }
    {
      HookTimer timer(hookClock_, kSuccessor);
      policy_->onSuccessor(s, d, x, y, !pruned);
    }
    if (gOther < kInfinity && gy + gOther <= C) {  // Alg. 2 l. 14: y is in the other tree
      if (const auto end = meet(d, x, y, gy + gOther, improvingMeeting, result)) {
        return *end;
      }
    }
  }
  return ExpansionEnd::Continue;
}

std::optional<BidirectionalSearch::ExpansionEnd> BidirectionalSearch::meet(Direction d, VertexId x,
                                                                           VertexId y, double cost,
                                                                           bool improving,
                                                                           SearchResult& result) {
  SearchState& s = *state_;
  // The meeting's event comes after the incumbent it made (a replay then shows that incumbent
  // at the meeting's step), or after the check that rejected it (lazy).
  const auto recordMeeting = [&] {
    if (options_.events) {
      options_.events->met(sideOf(d), x, y, cost, improving);
    }
  };
  if (improving) {
    VertexId join = kNoVertex;
    std::vector<VertexId> path = meetingPath(y, join);
    if (lazy_ && !validatePath(path, result)) {
      if (aborted_) {
        return ExpansionEnd::Aborted;  // the candidate is neither accepted nor rejected
      }
      recordMeeting();
      ++result.lazyRepairs;  // the candidate had an invalid edge
      if (options_.lazyRecovery == LazyRecovery::Rerun) {
        return ExpansionEnd::CandidateRejected;  // LazySP: search again with what we know
      }
      const ExpansionEnd end = repair(result);
      if (end != ExpansionEnd::Continue || !s.isClosed(d, x)) {
        return end;  // x itself hung below the invalid edge: it is open again
      }
      return std::nullopt;
    }
    acceptMeeting(std::move(path), join, result);  // Alg. 2 l. 17
  }
  recordMeeting();
  bool stop = false;
  {
    HookTimer timer(hookClock_, kMeeting);
    stop = policy_->onMeeting(s, d, x, y, cost, improving);
  }
  if (stop && improving) {
    return ExpansionEnd::FirstIntersection;  // Alg. 2 l. 18-19
  }
  return std::nullopt;
}

void BidirectionalSearch::recordCheck(CheckPhase phase, const SideChoice& choice,
                                      const std::optional<StopReason>& reason) {
  CheckValues values;
  policy_->explainCheck(*state_, choice, phase, values);
  TerminationCheckEvent check;
  check.afterExpansion = phase == CheckPhase::AfterExpansion;
  check.side = sideOf(choice.side);
  check.top = choice.top;
  check.topKey = choice.topKey;
  check.incumbent = state_->incumbentCost();
  check.stop = reason ? toString(*reason) : nullptr;
  check.count = values.count;
  check.names = values.names.data();
  check.values = values.values.data();
  options_.events->terminationChecked(check);
}

void BidirectionalSearch::beginSearch(double incumbent, SearchResult& result) {
  if (state_) {
    state_->reset(graph_, options_.heuristicUpdate, incumbent, options_.inflation);
  } else {
    state_ = std::make_unique<SearchState>(graph_, options_.heuristicUpdate, incumbent,
                                           options_.inflation);
  }
  SearchState& s = *state_;
  aborted_ = false;
  for (Queue& q : queues_) {
    q = Queue();
  }
  nextOrder_ = 0;
  positionInPath_.assign(graph_.vertexCount(), kNotOnPath);
  prune_ = options_.prune && policy_->permitsPruning();

  if (options_.events) {
    options_.events->searchStarted(incumbent);
    options_.events->treeCleared(SearchSide::Forward);
    options_.events->treeCleared(SearchSide::Backward);
  }
  for (Direction d : kDirections) {  // Alg. 1 l. 6: Q_F <- {start}, Q_B <- {goal}
    s.record(d, s.root(d)).g = 0.0;
    if (options_.events) {
      options_.events->reached(sideOf(d), s.root(d), kNoVertex, 0.0);
    }
  }
  {
    HookTimer timer(hookClock_, kBegin);
    policy_->begin(s);
  }
  recordPruned_ = policy_->recordsPrunedSuccessors();
  for (Direction d : kDirections) {
    queue(d, s.root(d));
  }
  if (s.root(Direction::Forward) == s.root(Direction::Backward) && 0.0 < s.incumbentCost()) {
    acceptMeeting({s.root(Direction::Forward)}, s.root(Direction::Forward), result);
  }
}

std::optional<StopReason> BidirectionalSearch::chooseSide(SideChoice& choice) {
  const SearchState& s = *state_;
  for (Direction d : kDirections) {
    if (const QueueEntry* e = top(d)) {
      choice.top[index(d)] = e->vertex;
      choice.topKey[index(d)] = e->key;
    }
  }
  if (choice.top[0] == kNoVertex && choice.top[1] == kNoVertex) {
    return StopReason::QueuesEmpty;
  }
  if (!(s.incumbentCost() < kInfinity) &&
      (choice.top[0] == kNoVertex || choice.top[1] == kNoVertex)) {
    // No incumbent and no pruning yet: the empty side closed everything it reaches without
    // meeting the other tree (which holds the other root), so this graph has no path
    // (Alg. 1 l. 4 samples the next batch here). With C < inf pruning may have emptied it.
    return StopReason::OneQueueEmpty;
  }
  // MEET_SPEC Sec. 1 "Choosing the side": smaller top key; tie: smaller g; then Forward.
  const auto topG = [&](Direction d) {
    return choice.top[index(d)] == kNoVertex ? kInfinity : s.costToCome(d, choice.top[index(d)]);
  };
  const bool forward =
      choice.top[1] == kNoVertex ||
      (choice.top[0] != kNoVertex && (choice.topKey[0] < choice.topKey[1] ||
                                      (choice.topKey[0] == choice.topKey[1] &&
                                       topG(Direction::Forward) <= topG(Direction::Backward))));
  choice.side = forward ? Direction::Forward : Direction::Backward;
  return std::nullopt;
}

bool BidirectionalSearch::search(double incumbent, SearchResult& result) {
  beginSearch(incumbent, result);
  SearchState& s = *state_;
  while (true) {
    if (abortRequested()) {
      result.stopReason = StopReason::Aborted;
      return true;
    }
    SideChoice choice;
    if (const auto empty = chooseSide(choice)) {
      result.stopReason = *empty;
      return true;
    }
    ++result.terminationChecks;
    std::optional<StopReason> reason;
    {
      HookTimer timer(hookClock_, kBefore);
      reason = policy_->beforeExpansion(s, choice);
    }
    if (options_.events) {
      recordCheck(CheckPhase::BeforeExpansion, choice, reason);
    }
    if (reason) {
      result.stopReason = *reason;
      return true;
    }
    const ExpansionEnd end =
        options_.events ? expand<true>(choice.side, result) : expand<false>(choice.side, result);
    if (end == ExpansionEnd::CandidateRejected) {
      return false;
    }
    if (end == ExpansionEnd::Aborted) {
      result.stopReason = StopReason::Aborted;
      return true;
    }
    if (end == ExpansionEnd::FirstIntersection) {
      result.stopReason = StopReason::FirstIntersection;
      return true;
    }
    ++result.terminationChecks;
    {
      HookTimer timer(hookClock_, kAfter);
      reason = policy_->afterExpansion(s, choice.side, choice.top[index(choice.side)]);
    }
    if (options_.events) {
      recordCheck(CheckPhase::AfterExpansion, choice, reason);
    }
    if (reason) {
      result.stopReason = *reason;
      return true;
    }
  }
}

SearchResult BidirectionalSearch::run() {
  SearchResult result;
  hookClock_ = HookClock();
  lazy_ = options_.edgeEvaluation == EdgeEvaluation::Lazy;
  const bool persist = options_.treeReuse == TreeReuse::Persist;
  if (!persist) {
    previousParent_[0].clear();
    previousParent_[1].clear();
    learned_.clear();
  }
  // Lazy: each rejected candidate adds a known-invalid edge, so the re-runs end. A re-run
  // starts from the best accepted (fully checked) path, so callbacks keep decreasing.
  double incumbent = options_.initialIncumbent;
  while (true) {
    ++result.lazySearches;
    const std::size_t before = result.totalExpansions();
    const bool ended = search(incumbent, result);
    if (options_.events) {
      options_.events->searchEnded(ended ? toString(result.stopReason) : "candidate-rejected");
    }
    if (ended) {
      break;
    }
    result.reRunExpansions += result.totalExpansions() - before;
    incumbent = std::min(incumbent, result.cost);
  }
  if (persist && !lazy_) {
    // Eager: every parent edge passed isValid (or was itself re-walked), so both trees can be
    // re-walked next time. Lazy keeps learned_ instead, which holds every checked edge.
    for (Direction d : kDirections) {
      std::vector<VertexId>& parents = previousParent_[index(d)];
      parents.resize(state_->vertexCount());
      for (std::size_t v = 0; v < parents.size(); ++v) {
        parents[v] = state_->parent(d, static_cast<VertexId>(v));
      }
    }
  }
  result.terminationSeconds = hookClock_.estimateSeconds();
  return result;
}

}  // namespace btit::btitstar
