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

/// Every registered planner, in listing order: the built-in ones (PlannerRegistry.cpp), then
/// those a program added with registerPlanner.
const std::vector<PlannerEntry>& plannerEntries();

/// Adds a planner to the registry (docs/EXTENDING.md, "A planner"); a program that extends btit
/// calls it before it plans or runs an experiment. Throws InputError when the name is taken or
/// not one word, or when entry.create is empty.
void registerPlanner(PlannerEntry entry);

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

/// One parameter a planner declares: its value as built by makePlanner with no user
/// parameters (OMPL's default with btit's defaults over it) and OMPL's range suggestion
/// ("1:1:1000000", or the allowed values "on,off").
struct DeclaredParameter {
  std::string name;
  std::string value;
  std::string range;
};

/// The parameters planner name declares, in name order (declared parameters do not depend on
/// the problem: they are read from a planner on a plain 2D space). For `--list-params` and
/// `btit list`.
std::vector<DeclaredParameter> declaredParameters(const std::string& name);

/// Every declared parameter of planner with its current value (for result files).
std::map<std::string, std::string> plannerParameters(const ompl::base::Planner& planner);

}  // namespace btit::algorithms
