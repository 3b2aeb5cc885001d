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
  /// min(c*(x0, x1), c*(x1, x0)): symmetric and admissible in both directions, and never below
  /// PositionLowerBound (a lower bound of both), but not consistent in general: a tighter
  /// alternative for AIT* (algorithms/README.md, "The AIT* heuristic").
  SymmetricSteering,
};

/// "steering", "symmetric-position-bound" or "symmetric-steering", for logs and solution files.
inline std::string toString(HeuristicMode mode) {
  switch (mode) {
    case HeuristicMode::Steering:
      return "steering";
    case HeuristicMode::SymmetricPositionBound:
      return "symmetric-position-bound";
    case HeuristicMode::SymmetricSteering:
      return "symmetric-steering";
  }
  return "unknown";
}

}  // namespace btit::algorithms::kinodynamic
