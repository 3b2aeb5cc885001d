// btit in one header, for OMPL programs that link btit::btit (README "btit in your own OMPL
// program"): BTIT* and EIT* as OMPL planners, the planner and termination-policy registries
// (docs/EXTENDING.md), the loader that turns a btit problem file into OMPL's SpaceInformation
// and ProblemDefinition with btit's steering, validity checking and objective, and where an
// OMPL benchmark's console file goes (algorithms/BenchmarkConsole.h).
#pragma once

#include <memory>
#include <string>

#include "algorithms/BenchmarkConsole.h"
#include "algorithms/PlannerRegistry.h"
#include "algorithms/PlanningRun.h"
#include "algorithms/Problem.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/BTITstar.h"
#include "algorithms/planners/EITstar.h"
#include "common/Error.h"

namespace btit {

/// The package's version, as find_package(btit) checks it.
inline constexpr const char* kPackageVersion = "0.3.0";

/// Reads the btit problem file at path (algorithms::loadProblem: system, world, start, goal) and
/// builds OMPL's SpaceInformation and ProblemDefinition for it: steering interpolation, the
/// collision and state-bound validity checker, the trajectory motion validator and the
/// kinodynamic objective (c*). For AIT* set options.heuristic to
/// algorithms::findPlanner("aitstar").heuristic. Throws InputError naming the file, the field and
/// the value on bad input.
inline std::shared_ptr<algorithms::kinodynamic::KinodynamicSetup> loadSetup(
    const std::string& path, const algorithms::kinodynamic::AdapterOptions& options = {}) {
  return std::make_shared<algorithms::kinodynamic::KinodynamicSetup>(algorithms::loadProblem(path),
                                                                     options);
}

}  // namespace btit
