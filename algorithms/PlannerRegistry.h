// The planner registry: a planner name and parameters -> an OMPL planner on a kinodynamic
// space, plus what the adapter must provide for it.
#pragma once

#include <ompl/base/Planner.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "algorithms/kinodynamic/HeuristicMode.h"

namespace btit::algorithms {

/// One registered planner.
struct PlannerEntry {
  /// Registry name, e.g. "bitstar".
  std::string name;
  /// One-line description for --help and listings.
  std::string summary;
  /// The edge heuristic the adapter must give this planner.
  kinodynamic::HeuristicMode heuristic = kinodynamic::HeuristicMode::Steering;
  /// Builds the planner with OMPL's defaults.
  std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&)> create;
  /// btit's defaults, applied over OMPL's before the user's parameters (the paper's setup).
  std::map<std::string, std::string> defaults;
  /// Parameters that must keep these values because the planner is only correct with directed
  /// edges this way (e.g. RRT*'s delayed collision checking); they are applied with the
  /// defaults, and a user value that differs is an InputError.
  std::map<std::string, std::string> required = {};
};

/// Every registered planner, in listing order.
const std::vector<PlannerEntry>& plannerEntries();

/// The entry named name; throws InputError listing the known names otherwise.
const PlannerEntry& findPlanner(const std::string& name);

/// Names of all registered planners, in listing order.
std::vector<std::string> plannerNames();

/// Builds planner name on si, applies the entry's defaults, then sets params by OMPL's declared
/// parameter names. Throws
/// InputError naming the parameter, the value and the planner's allowed names when a name is
/// unknown or a value is refused, and naming the parameter and the value when it changes a
/// required one.
ompl::base::PlannerPtr makePlanner(const std::string& name,
                                   const ompl::base::SpaceInformationPtr& si,
                                   const std::map<std::string, std::string>& params);

/// Every declared parameter of planner with its current value (for result files).
std::map<std::string, std::string> plannerParameters(const ompl::base::Planner& planner);

}  // namespace btit::algorithms
