#include "algorithms/btitstar/SearchState.h"

#include <algorithm>

namespace btit::btitstar {

SearchState::SearchState(const SearchGraph& graph, bool heuristicUpdate, double initialIncumbent,
                         double inflation) {
  reset(graph, heuristicUpdate, initialIncumbent, inflation);
}

void SearchState::reset(const SearchGraph& graph, bool heuristicUpdate, double initialIncumbent,
                        double inflation) {
  roots_ = {graph.root(Direction::Forward), graph.root(Direction::Backward)};
  heuristicUpdate_ = heuristicUpdate;
  inflation_ = inflation;
  incumbentCost_ = initialIncumbent;
  minimumArcCost_ = graph.minimumArcCost();
  const std::size_t n = graph.vertexCount();
  for (Direction d : kDirections) {
    std::vector<Record>& side = records_[index(d)];
    if (side.capacity() < n) side.reserve(std::max(n, 2 * side.capacity()));
    side.assign(n, Record{});
    for (std::size_t v = 0; v < n; ++v) {
      side[v].h = graph.heuristic(d, static_cast<VertexId>(v));
    }
  }
}

void SearchState::clearPolicyMarks() const {
  for (const auto& side : records_) {
    for (const Record& r : side) r.policyMark = false;
  }
}

double SearchState::keyFor(Direction d, VertexId v, double g) const {
  // ABIT*-style inflation of h only; with e = 1 the product is exact, so the keys (and the
  // expansion order) are those of the uninflated search bit for bit.
  const double h = inflation_ * heuristic(d, v);
  return heuristicUpdate_ ? g + std::max(h, g) : g + h;
}

}  // namespace btit::btitstar
