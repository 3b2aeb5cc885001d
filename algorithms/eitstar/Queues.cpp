#include "algorithms/eitstar/Queues.h"

#include <algorithm>

namespace btit::eitstar {

void ForwardQueue::insertOrUpdate(VertexId u, VertexId v, const ForwardKeys& keys) {
  cached_ = false;
  const std::uint64_t key = pairKey(u, v);
  const auto [it, inserted] = entries_.try_emplace(key, keys);
  if (!inserted) {
    const ForwardKeys& old = it->second;
    byLb_.erase({old.lowerBound, key});
    byEst_.erase({old.estimate, old.lowerBound, key});
    byEff_.erase({old.effort, old.lowerBound, key});
    it->second = keys;
  } else {
    sources_[v].push_back(u);
  }
  byLb_.insert({keys.lowerBound, key});
  byEst_.insert({keys.estimate, keys.lowerBound, key});
  byEff_.insert({keys.effort, keys.lowerBound, key});
}

void ForwardQueue::erase(VertexId u, VertexId v) {
  const std::uint64_t key = pairKey(u, v);
  const auto it = entries_.find(key);
  if (it == entries_.end()) return;
  cached_ = false;
  const ForwardKeys& old = it->second;
  byLb_.erase({old.lowerBound, key});
  byEst_.erase({old.estimate, old.lowerBound, key});
  byEff_.erase({old.effort, old.lowerBound, key});
  entries_.erase(it);
  auto& sources = sources_[v];
  sources.erase(std::find(sources.begin(), sources.end(), u));
  if (sources.empty()) sources_.erase(v);
}

double ForwardQueue::minLowerBound() const {
  return byLb_.empty() ? kInfinity : std::get<0>(*byLb_.begin());
}

std::pair<VertexId, VertexId> ForwardQueue::front(double epsilon) const {
  if (cached_ && cachedEpsilon_ == epsilon) return cachedFront_;
  const double lowest = std::get<0>(*byLb_.begin());
  const double cheapest = std::get<0>(*byEst_.begin());
  const double focalBound = inflate(epsilon, cheapest);
  // e1: least effort among the edges with est <= eps C (ties: smaller lb, then ids).
  std::uint64_t best = std::get<2>(*byEff_.begin());
  // With an infinite focal bound every edge is eligible: the effort index has the answer.
  if (focalBound != kInfinity) {
    bool found = false;
    ByEff bestKey{};
    for (const auto& [est, lb, key] : byEst_) {
      if (!(est <= focalBound)) break;
      const ByEff candidate{entries_.at(key).effort, lb, key};
      if (!found || candidate < bestKey) {
        bestKey = candidate;
        found = true;
      }
    }
    best = std::get<2>(bestKey);
  }
  const std::uint64_t chosen = entries_.at(best).estimate < inflate(epsilon, lowest) ? best
                               : cheapest < inflate(epsilon, lowest) ? std::get<2>(*byEst_.begin())
                                                                     : std::get<1>(*byLb_.begin());
  cached_ = true;
  cachedEpsilon_ = epsilon;
  cachedFront_ = {keySource(chosen), keyTarget(chosen)};
  return cachedFront_;
}

std::pair<VertexId, VertexId> ForwardQueue::pop(double epsilon) {
  const auto edge = front(epsilon);
  erase(edge.first, edge.second);
  return edge;
}

void ForwardQueue::clear() {
  cached_ = false;
  entries_.clear();
  byLb_.clear();
  byEst_.clear();
  byEff_.clear();
  sources_.clear();
}

std::vector<std::uint64_t> ForwardQueue::edges() const {
  std::vector<std::uint64_t> keys;
  keys.reserve(entries_.size());
  for (const auto& [lb, key] : byLb_) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<VertexId> ForwardQueue::sourcesOf(VertexId v) const {
  const auto it = sources_.find(v);
  return it == sources_.end() ? std::vector<VertexId>{} : it->second;
}

bool ForwardQueue::consistent() const {
  if (byLb_.size() != entries_.size() || byEst_.size() != entries_.size() ||
      byEff_.size() != entries_.size()) {
    return false;
  }
  std::size_t sourced = 0;
  for (const auto& [v, sources] : sources_) {
    sourced += sources.size();
    for (VertexId u : sources) {
      if (!contains(u, v)) return false;
    }
  }
  if (sourced != entries_.size()) return false;
  for (const auto& [key, k] : entries_) {
    if (byLb_.count({k.lowerBound, key}) == 0 ||
        byEst_.count({k.estimate, k.lowerBound, key}) == 0 ||
        byEff_.count({k.effort, k.lowerBound, key}) == 0) {
      return false;
    }
  }
  return true;
}

void ReverseQueue::place(std::size_t index, const Element& element) {
  heap_[index] = element;
  position_[element.key] = index;
}

void ReverseQueue::siftUp(std::size_t index) {
  const Element element = heap_[index];
  while (index > 0) {
    const std::size_t parent = (index - 1) / 2;
    if (!(element < heap_[parent])) break;
    place(index, heap_[parent]);
    index = parent;
  }
  place(index, element);
}

void ReverseQueue::siftDown(std::size_t index) {
  const Element element = heap_[index];
  const std::size_t n = heap_.size();
  while (true) {
    std::size_t child = 2 * index + 1;
    if (child >= n) break;
    if (child + 1 < n && heap_[child + 1] < heap_[child]) ++child;
    if (!(heap_[child] < element)) break;
    place(index, heap_[child]);
    index = child;
  }
  place(index, element);
}

void ReverseQueue::insertOrUpdate(VertexId s, VertexId t, const ReverseKeys& keys) {
  const Element element{keys.k1, keys.k2, keys.k3, pairKey(s, t)};
  const auto it = position_.find(element.key);
  if (it == position_.end()) {
    heap_.push_back(element);
    position_.emplace(element.key, heap_.size() - 1);
    siftUp(heap_.size() - 1);
    return;
  }
  const std::size_t index = it->second;
  const bool decreased = element < heap_[index];
  heap_[index] = element;
  if (decreased) {
    siftUp(index);
  } else {
    siftDown(index);
  }
}

std::pair<VertexId, VertexId> ReverseQueue::pop() {
  const std::uint64_t key = heap_.front().key;
  position_.erase(key);
  const Element last = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) {
    heap_.front() = last;
    siftDown(0);
  }
  return {keySource(key), keyTarget(key)};
}

void ReverseQueue::clear() {
  heap_.clear();
  position_.clear();
}

bool ReverseQueue::consistent() const {
  if (position_.size() != heap_.size()) return false;
  for (std::size_t i = 0; i < heap_.size(); ++i) {
    const auto it = position_.find(heap_[i].key);
    if (it == position_.end() || it->second != i) return false;
    if (i > 0 && heap_[i] < heap_[(i - 1) / 2]) return false;
  }
  return true;
}

}  // namespace btit::eitstar
