// The vertices of btit's search graphs and the paths of their trees, shared by both search cores
// (BTIT*'s bidirectional search and EIT*'s effort search) and the planners that bind them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace btit {

/// Vertex identifier: a graph numbers its vertices 0 .. vertexCount() - 1. EIT*'s ids are stable
/// for the life of a search (a pruned vertex keeps its id and stops appearing as a neighbour).
using VertexId = std::uint32_t;

/// "No vertex": the parent of a root, the top of an empty queue.
inline constexpr VertexId kNoVertex = std::numeric_limits<VertexId>::max();

/// Positive infinity: the cost of "no path", the g of an ungenerated vertex, "no estimate yet".
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The branch of a search tree from v up to its root, v first: v, parent(v), ... until a vertex
/// whose parent is kNoVertex. A walk is cut after maxLength vertices (a guard for a caller that
/// cannot rule out a cycle; the vertex count of its graph bounds every real branch).
template <typename Parent>
std::vector<VertexId> branchToRoot(
    VertexId v, Parent&& parent, std::size_t maxLength = std::numeric_limits<std::size_t>::max()) {
  std::vector<VertexId> branch;
  for (; v != kNoVertex && branch.size() < maxLength; v = parent(v)) {
    branch.push_back(v);
  }
  return branch;
}

/// The path of a search tree from its root to v, root first: branchToRoot reversed.
template <typename Parent>
std::vector<VertexId> pathFromRoot(
    VertexId v, Parent&& parent, std::size_t maxLength = std::numeric_limits<std::size_t>::max()) {
  std::vector<VertexId> path = branchToRoot(v, parent, maxLength);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace btit
