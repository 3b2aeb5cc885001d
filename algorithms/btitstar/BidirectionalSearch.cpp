#include "algorithms/btitstar/BidirectionalSearch.h"

#include <algorithm>
#include <utility>

namespace btit::btitstar {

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

void BidirectionalSearch::queue(Direction d, VertexId v) {
  const SearchState& s = *state_;
  queues_[index(d)].push({s.key(d, v), s.costToCome(d, v), s.heuristic(d, v), nextOrder_++, v});
  policy_->onQueued(s, d, v);
}

const BidirectionalSearch::QueueEntry* BidirectionalSearch::top(Direction d) {
  // Lazy deletion: an entry is stale once its vertex is closed or its g has improved since.
  Queue& q = queues_[index(d)];
  while (!q.empty()) {
    const QueueEntry& e = q.top();
    if (!state_->isClosed(d, e.vertex) && e.g == state_->costToCome(d, e.vertex)) {
      return &e;
    }
    q.pop();
  }
  return nullptr;
}

void BidirectionalSearch::recordMeeting(VertexId y, SearchResult& result) {
  SearchState& s = *state_;
  // The forward half start .. y and the backward half y .. goal, both along tree parents.
  std::vector<VertexId> forwardHalf;
  for (VertexId v = y; v != kNoVertex; v = s.parent(Direction::Forward, v)) {
    forwardHalf.push_back(v);
  }
  std::reverse(forwardHalf.begin(), forwardHalf.end());
  std::vector<VertexId> backwardHalf;
  for (VertexId v = y; v != kNoVertex; v = s.parent(Direction::Backward, v)) {
    backwardHalf.push_back(v);
  }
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
  const VertexId join = backwardHalf[joinB];
  std::vector<VertexId> path(forwardHalf.begin(), forwardHalf.begin() + joinF + 1);
  path.insert(path.end(), backwardHalf.begin() + joinB + 1, backwardHalf.end());
  s.incumbentCost_ =
      s.costToCome(Direction::Forward, join) + s.costToCome(Direction::Backward, join);
  s.incumbentVertex_ = join;
  result.cost = s.incumbentCost_;
  result.path = std::move(path);
  ++result.improvements;
  if (options_.onImprovement) {
    options_.onImprovement(result.cost, result.path);
  }
}

bool BidirectionalSearch::expand(Direction d, SearchResult& result) {
  SearchState& s = *state_;
  const Direction other = opposite(d);
  const std::size_t i = index(d);
  const VertexId x = top(d)->vertex;
  queues_[i].pop();
  s.closed_[i][x] = 1;  // Alg. 2 l. 1: x joins the tree of d for good (no reopening)
  ++result.expansions[i];
  if (options_.recordExpansions) {
    result.expanded.push_back({d, x, s.costToCome(d, x)});
  }
  policy_->onExpansionStart(s, d, x);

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
    ++result.edgesEvaluated;
    if (!graph_.isValid(d, x, y)) {
      continue;  // Alg. 2 l. 9-10: non-lazy, before g is set
    }
    s.g_[i][y] = gy;  // Alg. 2 l. 11-13
    s.parent_[i][y] = x;
    if (!pruned) {
      queue(d, y);  // Alg. 2 l. 21-22
    }
    policy_->onSuccessor(s, d, x, y, !pruned);
    if (gOther < kInfinity && gy + gOther <= C) {  // Alg. 2 l. 14: y is in the other tree
      if (improvingMeeting) {
        recordMeeting(y, result);  // Alg. 2 l. 17
      }
      if (policy_->onMeeting(s, d, x, y, gy + gOther, improvingMeeting) && improvingMeeting) {
        return true;  // Alg. 2 l. 18-19: first intersection ends this search
      }
    }
  }
  return false;
}

SearchResult BidirectionalSearch::run() {
  SearchResult result;
  state_ =
      std::make_unique<SearchState>(graph_, options_.heuristicUpdate, options_.initialIncumbent);
  SearchState& s = *state_;
  for (Queue& q : queues_) {
    q = Queue();
  }
  nextOrder_ = 0;
  positionInPath_.assign(graph_.vertexCount(), kNotOnPath);
  prune_ = options_.prune && policy_->permitsPruning();

  for (Direction d : kDirections) {  // Alg. 1 l. 6: Q_F <- {start}, Q_B <- {goal}
    s.g_[index(d)][s.root(d)] = 0.0;
  }
  policy_->begin(s);
  recordPruned_ = policy_->recordsPrunedSuccessors();
  for (Direction d : kDirections) {
    queue(d, s.root(d));
  }
  if (s.root(Direction::Forward) == s.root(Direction::Backward) && 0.0 < s.incumbentCost()) {
    recordMeeting(s.root(Direction::Forward), result);  // start = goal: the empty motion
  }

  while (true) {
    if (options_.abort && options_.abort()) {
      result.stopReason = StopReason::Aborted;
      result.aborted = true;
      break;
    }
    SideChoice choice;
    for (Direction d : kDirections) {
      if (const QueueEntry* e = top(d)) {
        choice.top[index(d)] = e->vertex;
        choice.topKey[index(d)] = e->key;
      }
    }
    if (choice.top[0] == kNoVertex && choice.top[1] == kNoVertex) {
      result.stopReason = StopReason::QueuesEmpty;  // MEET_SPEC Sec. 1: both empty, not either
      break;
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

    ++result.terminationChecks;
    if (auto reason = policy_->beforeExpansion(s, choice)) {
      result.stopReason = *reason;
      break;
    }
    if (expand(choice.side, result)) {
      result.stopReason = StopReason::FirstIntersection;
      break;
    }
    ++result.terminationChecks;
    if (auto reason = policy_->afterExpansion(s, choice.side, choice.top[index(choice.side)])) {
      result.stopReason = *reason;
      break;
    }
  }
  return result;
}

}  // namespace btit::btitstar
