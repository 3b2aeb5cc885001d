// The per-batch modes of a BTIT* search that the planner exposes as parameters: whether the
// trees persist across batches (tree_reuse) and when edges are collision checked
// (edge_evaluation), with their parameter names.
#pragma once

#include <string>
#include <vector>

namespace btit::btitstar {

/// What a BidirectionalSearch keeps from one run() (batch) to the next.
enum class TreeReuse {
  /// Every run starts from empty trees and forgets every edge it checked ("restart").
  Restart,
  /// The paper's persistent trees (Alg. 1 l. 1-6, Alg. 2 l. 5-7): a run re-queues the roots
  /// and re-walks the edges of the previous run's trees without collision checks ("persist").
  Persist,
};

/// When the search calls SearchGraph::isValid.
enum class EdgeEvaluation {
  /// The paper's: an arc is checked when it would improve g, before g is set (Alg. 2 l. 9).
  Eager,
  /// Arcs of unknown validity are assumed valid; the edges of a candidate solution are
  /// checked only when it would become the incumbent (LazySP / BLIT* style).
  Lazy,
};

/// What lazy evaluation does when a candidate solution has an invalid edge.
enum class LazyRecovery {
  /// Reset the subtrees hanging below the invalid edge, re-derive their g from the closed
  /// vertices outside them and go on (LPA*-style repair of both trees).
  Repair,
  /// Abandon the search and run it again from empty trees with every result cached (LazySP).
  Rerun,
};

/// "restart" or "persist".
const char* toString(TreeReuse reuse);
/// "eager" or "lazy".
const char* toString(EdgeEvaluation evaluation);
/// "repair" or "rerun".
const char* toString(LazyRecovery recovery);
/// Parses "restart" / "persist"; InputError naming the value and the allowed values otherwise.
TreeReuse treeReuseFromString(const std::string& name);
/// Parses "eager" / "lazy"; InputError naming the value and the allowed values otherwise.
EdgeEvaluation edgeEvaluationFromString(const std::string& name);
/// The accepted names of tree_reuse, in declaration order.
std::vector<std::string> treeReuseNames();
/// The accepted names of edge_evaluation, in declaration order.
std::vector<std::string> edgeEvaluationNames();

/// Throws InputError unless e is a finite inflation factor >= 1 (field names the parameter).
void checkInflation(double e, const std::string& field = "inflation");

}  // namespace btit::btitstar
