// A kinodynamic planning problem: a system, a world, a start and a goal state, read from the
// problem descriptor contract of docs/ARCHITECTURE.md.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/LtiSystem.h"
#include "environments/World.h"

namespace btit::algorithms {

/// One planning problem with every default resolved, ready for the OMPL adapter.
struct Problem {
  /// Where the problem came from (descriptor path), used to prefix error messages.
  std::string source;
  /// The system; its lower/upper are the resolved state bounds of this problem.
  dynamics::LtiSystem system;
  /// The world the position coordinates live in.
  environments::World world;
  /// Start state (system.stateDimension() values).
  Eigen::VectorXd start;
  /// Goal state (system.stateDimension() values).
  Eigen::VectorXd goal;
};

/// Reads a problem descriptor. A relative "world" path is resolved against the descriptor's
/// folder. Throws InputError naming the file, the field and the value on any bad input.
Problem loadProblem(const std::string& path);

/// Parses a problem descriptor; source prefixes error messages and baseDirectory resolves a
/// relative "world" path.
Problem parseProblem(const nlohmann::json& descriptor, const std::string& source,
                     const std::string& baseDirectory);

}  // namespace btit::algorithms
