#include "algorithms/eitstar/EffortSearch.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace btit::eitstar {

EffortSearch::EffortSearch(EffortGraph& graph, SearchOptions options)
    : graph_(graph),
      options_(options),
      sparseLevel_(std::max(1, options.initialSparseLevel)),
      epsilon_(options.initialEpsilon) {}

void EffortSearch::adopt() {
  const std::size_t n = graph_.vertexCount();
  const std::size_t goalCount = static_cast<std::size_t>(
      std::count_if(vertices_.begin(), vertices_.end(), [](const Vertex& v) { return v.goal; }));
  if (vertices_.size() < n) vertices_.resize(n);
  for (VertexId s : graph_.starts()) vertices_[s].start = true;
  for (VertexId goal : graph_.goals()) vertices_[goal].goal = true;
  // New goals change h_g of every vertex.
  const bool newGoals = goalCount != graph_.goals().size();
  for (VertexId v = 0; v < n; ++v) {
    Vertex& x = vertices_[v];
    if (!x.alive || (x.known && !newGoals)) continue;
    if (!x.known) {
      x.hs = x.fs = kInfinity;
      for (VertexId s : graph_.starts()) {
        x.hs = std::min(x.hs, x.start ? 0.0 : graph_.heuristicCost(s, v));
        x.fs = std::min(x.fs, x.start ? 0.0 : static_cast<double>(graph_.fullChecks(s, v)));
      }
      if (x.start) {
        x.g = 0.0;
        x.forwardParent = kNoVertex;
        if (events_) events_->reached(SearchSide::Forward, v, kNoVertex, 0.0);
      }
    }
    x.hg = kInfinity;
    for (VertexId goal : graph_.goals()) {
      x.hg = std::min(x.hg, x.goal ? 0.0 : graph_.heuristicCost(v, goal));
    }
    x.known = true;
  }
}

void EffortSearch::startBatch() {
  if (events_) events_->searchStarted(bestCost_);
  adopt();
  ++batches_;
  sparseLevel_ = std::max(1, options_.initialSparseLevel);
  restartReverse();
  forward_.clear();
  openTargets_ = 0;
  for (VertexId s : graph_.starts()) expandForward(s, kNoVertex);
}

EffortSearch::Step EffortSearch::iterate() {
  if (continueReverse()) {
    reverseStep();
    return Step::Reverse;
  }
  if (continueForward()) {
    forwardStep();
    return Step::Forward;
  }
  return Step::NeedsBatch;
}

bool EffortSearch::continueReverse() {
  if (reverse_.empty()) return false;
  if (forward_.empty()) return true;
  const VertexId target = forward_.front(epsilon_).second;
  const bool informed = reverseClosed(target) && forward_.minLowerBound() < reverse_.minK1();
  const bool allClosed = openTargets_ == 0;
  const bool greedyReady = epsilon_ == kInfinity && inReverseTree(target);
  return !(informed || allClosed || greedyReady);
}

bool EffortSearch::continueForward() const {
  return !forward_.empty() && forward_.minLowerBound() < bestCost_;
}

const std::vector<VertexId>& EffortSearch::adjacency(VertexId v) {
  std::vector<VertexId>& out = adjacency_;
  out.clear();
  const Vertex& x = vertices_[v];
  const auto& near = graph_.neighbours(v);
  out.reserve(near.size() + x.children.size() + 1);
  for (VertexId y : near) {
    if (vertices_[y].alive) out.push_back(y);
  }
  if (x.forwardParent != kNoVertex) out.push_back(x.forwardParent);
  out.insert(out.end(), x.children.begin(), x.children.end());
  return out;
}

EdgeRecord EffortSearch::record(VertexId a, VertexId b) const {
  const auto it = records_.find(pairKey(a, b));
  return it == records_.end() ? EdgeRecord{} : it->second;
}

bool EffortSearch::blacklisted(VertexId a, VertexId b) const {
  const auto it = records_.find(pairKey(a, b));
  return it != records_.end() && it->second.status == EdgeStatus::Blacklisted;
}

double EffortSearch::remaining(VertexId a, VertexId b) {
  const auto it = records_.find(pairKey(a, b));
  const int done = it == records_.end() ? 0 : it->second.checksDone;
  if (it != records_.end() && it->second.status == EdgeStatus::Whitelisted) return 0.0;
  return static_cast<double>(std::max(0, graph_.fullChecks(a, b) - done));
}

bool EffortSearch::checkedValid(VertexId a, VertexId b, int level, SearchSide side) {
  EdgeRecord& rec = records_[pairKey(a, b)];
  if (rec.status == EdgeStatus::Whitelisted) return true;
  if (rec.status == EdgeStatus::Blacklisted) return false;
  const int full = graph_.fullChecks(a, b);
  // Sparse levels beyond E are clamped (EIT_SPEC Sec. 5, extrapolated sparse checks); only
  // ranks not checked before are checked (skipped points), and the record only grows.
  const int target = std::min(level, full);
  if (rec.checksDone < target) {
    const int firstInvalid = graph_.check(a, b, rec.checksDone, target);
    const int checked = (firstInvalid < target ? firstInvalid + 1 : target) - rec.checksDone;
    counters_.stateChecks += static_cast<std::uint64_t>(checked);
    rec.checksDone += checked;
    if (firstInvalid < target) {
      rec.status = EdgeStatus::Blacklisted;
      ++counters_.edgesBlacklisted;
      if (events_) events_->edgeChecked(side, a, b, false);
      return false;
    }
  }
  if (rec.checksDone >= full) {
    rec.status = EdgeStatus::Whitelisted;
    ++counters_.edgesWhitelisted;
    if (events_) events_->edgeChecked(side, a, b, true);
  }
  return true;
}

ForwardKeys EffortSearch::forwardKeys(VertexId u, VertexId v) {
  const double g = vertices_[u].g;
  ForwardKeys keys;
  keys.lowerBound = g + graph_.heuristicCost(u, v) + reverseCostToGo(v);
  keys.estimate = g + graph_.estimatedCost(u, v) + (inReverseTree(v) ? vertices_[v].er : kInfinity);
  keys.effort = reverseEffortToGo(v) + remaining(u, v);
  return keys;
}

void EffortSearch::forwardInsert(VertexId u, VertexId v, const ForwardKeys& keys) {
  if (!forward_.contains(u, v) && !reverseClosed(v)) ++openTargets_;
  forward_.insertOrUpdate(u, v, keys);
}

void EffortSearch::forwardErase(VertexId u, VertexId v) {
  if (!forward_.contains(u, v)) return;
  if (!reverseClosed(v)) --openTargets_;
  forward_.erase(u, v);
}

void EffortSearch::close(VertexId v) {
  if (reverseClosed(v)) return;
  vertices_[v].closedTag = reverseTag_;
  openTargets_ -= forward_.sourceCount(v);
}

void EffortSearch::refreshForwardInto(VertexId v) {
  for (VertexId x : forward_.sourcesOf(v)) forward_.insertOrUpdate(x, v, forwardKeys(x, v));
}

void EffortSearch::expandForward(VertexId v, VertexId exclude) {
  const bool goal = vertices_[v].goal;
  for (VertexId n : adjacency(v)) {
    if (n == v || n == exclude || vertices_[n].start || (goal && vertices_[n].goal) ||
        blacklisted(v, n)) {
      continue;
    }
    forwardInsert(v, n, forwardKeys(v, n));
  }
}

std::size_t EffortSearch::expandReverse(VertexId s, VertexId exclude, bool filter) {
  const Vertex& source = vertices_[s];
  std::size_t inserted = 0;
  for (VertexId t : adjacency(s)) {
    // Goals are reverse roots: an edge into one can never lower its h^_r = 0.
    if (t == s || t == exclude || vertices_[t].goal || blacklisted(t, s)) continue;
    // k1 >= h^_r(s) + h_s(t) since h^ >= 0: the same verdict as below, without the edge's h^.
    const bool bounded = filter && std::isfinite(bestCost_);
    if (bounded && source.hr + vertices_[t].hs > bestCost_) continue;
    ReverseKeys keys;
    keys.k2 = source.hr + graph_.heuristicCost(t, s);
    keys.k1 = keys.k2 + vertices_[t].hs;
    if (bounded && keys.k1 > bestCost_) continue;
    keys.k3 = source.fr + remaining(t, s) + vertices_[t].fs;
    reverse_.insertOrUpdate(s, t, keys);
    ++inserted;
  }
  return inserted;
}

void EffortSearch::restartReverse() {
  reverse_.clear();
  ++reverseTag_;
  if (events_) events_->treeCleared(SearchSide::Backward);
  // Every vertex is open again.
  openTargets_ = forward_.size();
  for (VertexId goal : graph_.goals()) {
    Vertex& x = vertices_[goal];
    if (!x.alive) continue;
    x.reverseTag = reverseTag_;
    x.hr = x.er = x.fr = 0.0;
    x.reverseParent = kNoVertex;
    if (events_) events_->reached(SearchSide::Backward, goal, kNoVertex, 0.0);
  }
  for (VertexId goal : graph_.goals()) {
    if (vertices_[goal].alive && expandReverse(goal, kNoVertex, false) == 0) close(goal);
  }
}

void EffortSearch::rebuildForwardKeys() {
  for (std::uint64_t key : forward_.edges()) {
    forward_.insertOrUpdate(keySource(key), keyTarget(key),
                            forwardKeys(keySource(key), keyTarget(key)));
  }
}

void EffortSearch::reverseStep() {
  const double key = events_ ? reverse_.minK1() : 0.0;
  const auto [s, t] = reverse_.pop();
  ++counters_.reverseSteps;
  if (events_) events_->expanded(SearchSide::Backward, s, vertices_[s].hr, key);
  close(s);
  if (inReverseTree(t) && vertices_[t].reverseParent == s) {
    if (expandReverse(t, s, true) == 0) close(t);
    return;
  }
  // The cheap test first: a sparse check is spent only on an edge that would improve t.
  const double hr = vertices_[s].hr + graph_.heuristicCost(t, s);
  if (!(hr < reverseCostToGo(t))) return;
  const bool valid = checkedValid(t, s, sparseLevel_, SearchSide::Backward);
  // The check changed rem(t => s), part of the queued forward edge's effort.
  if (forward_.contains(t, s)) forward_.insertOrUpdate(t, s, forwardKeys(t, s));
  if (!valid) return;
  Vertex& target = vertices_[t];
  const Vertex& source = vertices_[s];
  if (!inReverseTree(t)) {
    target.reverseTag = reverseTag_;
    target.er = target.fr = kInfinity;
  }
  target.reverseParent = s;
  target.hr = hr;
  target.er = std::min(target.er, source.er + graph_.estimatedCost(t, s));
  target.fr = std::min(target.fr, source.fr + remaining(t, s));
  if (events_) events_->reached(SearchSide::Backward, t, s, hr);
  refreshForwardInto(t);
  if (expandReverse(t, s, true) == 0) close(t);
}

void EffortSearch::forwardStep() {
  const auto [u, v] = forward_.front(epsilon_);
  if (events_) {
    events_->expanded(SearchSide::Forward, u, vertices_[u].g, forward_.keys(u, v).lowerBound);
  }
  forwardErase(u, v);
  ++counters_.forwardSteps;
  Vertex& target = vertices_[v];
  if (target.forwardParent == u) {
    // A tree edge (kept from an earlier batch): no check, just continue below it.
    if (!target.goal) expandForward(v, kNoVertex);
    return;
  }
  const double gu = vertices_[u].g;
  const double h = graph_.heuristicCost(u, v);
  if (!(gu + h < target.g)) return;
  if (!(gu + h + reverseCostToGo(v) < bestCost_)) return;  // lb >= c_best: cannot help
  if (!checkedValid(u, v, graph_.fullChecks(u, v), SearchSide::Forward)) {
    // Only the motion u => v failed: the reverse tree used it iff v is u's reverse parent
    // (EIT_SPEC Sec. 3.4 item 4).
    if (inReverseTree(u) && vertices_[u].reverseParent == v) {
      sparseLevel_ = std::min(2 * sparseLevel_ + 1, 1 << 30);
      restarts_.push_back({u, v, sparseLevel_});
      restartReverse();
      rebuildForwardKeys();
    }
    return;
  }
  const double cost = graph_.trueCost(u, v);
  const double g = gu + cost;
  if (!(g < target.g && g + reverseCostToGo(v) < bestCost_)) return;
  if (target.forwardParent != kNoVertex) {
    auto& siblings = vertices_[target.forwardParent].children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), v));
  }
  target.forwardParent = u;
  target.parentCost = cost;
  target.g = g;
  vertices_[u].children.push_back(v);
  if (events_) events_->reached(SearchSide::Forward, v, u, g);
  // v's subtree gets cheaper: every changed vertex is re-expanded with its new keys (EIT_SPEC
  // Sec. 5, stale forward keys), every goal in it may improve the solution.
  std::vector<VertexId> changed{v};
  for (std::size_t i = 0; i < changed.size(); ++i) {
    const Vertex& w = vertices_[changed[i]];
    for (VertexId c : w.children) {
      vertices_[c].g = w.g + vertices_[c].parentCost;
      changed.push_back(c);
    }
  }
  for (VertexId w : changed) {
    if (vertices_[w].goal) {
      updateSolution(w);
    } else {
      expandForward(w, w == v ? u : kNoVertex);
    }
  }
}

void EffortSearch::updateSolution(VertexId goal) {
  const double g = vertices_[goal].g;
  if (!(g < bestCost_)) return;
  bestCost_ = g;
  bestPath_ = pathFromRoot(
      goal, [this](VertexId x) { return vertices_[x].forwardParent; }, vertices_.size() + 1);
  if (epsilon_ == kInfinity) epsilon_ = 1.0;
  if (events_) {
    // The meeting after the incumbent it made, as BTIT*'s (common/SearchEvents.h).
    events_->improved(bestCost_, bestPath_);
    events_->met(SearchSide::Forward, vertices_[goal].forwardParent, goal, g, true);
  }
  if (onSolution_) onSolution_(bestCost_, bestPath_);
}

void EffortSearch::detach(VertexId v) {
  Vertex& x = vertices_[v];
  if (x.forwardParent != kNoVertex) {
    auto& siblings = vertices_[x.forwardParent].children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), v));
  }
  std::vector<VertexId> subtree{v};
  for (std::size_t i = 0; i < subtree.size(); ++i) {
    Vertex& w = vertices_[subtree[i]];
    subtree.insert(subtree.end(), w.children.begin(), w.children.end());
    w.children.clear();
    w.forwardParent = kNoVertex;
    w.g = kInfinity;
    if (events_) events_->detached(SearchSide::Forward, subtree[i]);
  }
}

std::vector<VertexId> EffortSearch::prune() {
  std::vector<VertexId> removed;
  if (!std::isfinite(bestCost_)) return removed;
  const std::unordered_set<VertexId> onPath(bestPath_.begin(), bestPath_.end());
  for (VertexId v = 0; v < vertices_.size(); ++v) {
    const Vertex& x = vertices_[v];
    if (!x.alive || x.start || x.goal || onPath.count(v) != 0 || !(x.hs + x.hg > bestCost_)) {
      continue;
    }
    detach(v);
    vertices_[v].alive = false;
    removed.push_back(v);
  }
  return removed;
}

bool EffortSearch::consistent(std::string* failure) const {
  const auto fail = [&](const std::string& why) {
    if (failure != nullptr) *failure = why;
    return false;
  };
  if (!forward_.consistent()) return fail("forward queue indices disagree");
  if (!reverse_.consistent()) return fail("reverse queue index disagrees");
  std::size_t open = 0;
  for (std::uint64_t key : forward_.edges()) {
    if (!reverseClosed(keyTarget(key))) ++open;
  }
  if (open != openTargets_) return fail("open-target count is stale");
  for (VertexId v = 0; v < vertices_.size(); ++v) {
    const Vertex& x = vertices_[v];
    if (x.start) {
      if (x.g != 0.0) return fail("a start has g != 0");
      continue;
    }
    if (x.forwardParent == kNoVertex) {
      if (x.g != kInfinity) return fail("vertex " + std::to_string(v) + " has g but no parent");
      continue;
    }
    const Vertex& p = vertices_[x.forwardParent];
    const double expected = p.g + x.parentCost;
    if (!(std::abs(x.g - expected) <= 1e-12 * std::max(1.0, expected))) {
      return fail("vertex " + std::to_string(v) + ": g != g(parent) + c");
    }
    if (std::find(p.children.begin(), p.children.end(), v) == p.children.end()) {
      return fail("vertex " + std::to_string(v) + " is missing from its parent's children");
    }
  }
  return true;
}

}  // namespace btit::eitstar
