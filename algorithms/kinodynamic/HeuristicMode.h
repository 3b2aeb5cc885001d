// Which motion-cost heuristic the objective gives a planner.
#pragma once

#include <string>

namespace btit::algorithms::kinodynamic {

/// The edge heuristic a planner is given (OptimizationObjective::motionCostHeuristic).
enum class HeuristicMode {
  /// The steering cost c*(x0, x1) itself: admissible (it ignores obstacles and bounds) and
  /// directed. Right for planners that evaluate heuristics forward only (BIT*, ABIT*).
  Steering,
  /// PositionLowerBound: symmetric and consistent, as AIT*'s reverse search requires.
  SymmetricPositionBound,
};

/// "steering" or "symmetric-position-bound", for logs and solution files.
inline std::string toString(HeuristicMode mode) {
  return mode == HeuristicMode::Steering ? "steering" : "symmetric-position-bound";
}

}  // namespace btit::algorithms::kinodynamic
