#include "algorithms/Problem.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "algorithms/SystemJson.h"
#include "common/Error.h"
#include "common/JsonFile.h"
#include "environments/CollisionChecker.h"

namespace btit::algorithms {

namespace {

std::string formatVector(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out.precision(12);
  out << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out << (i ? ", " : "") << v(i);
  }
  out << "]";
  return out.str();
}

Eigen::VectorXd readVector(const nlohmann::json& j, const std::string& source,
                           const std::string& field, int expectedSize) {
  if (!j.is_array()) {
    throw InputError(describeInput(source, field, "must be an array of numbers, got " + shown(j)));
  }
  if (static_cast<int>(j.size()) != expectedSize) {
    throw InputError(describeInput(source, field,
                                   "must have " + std::to_string(expectedSize) +
                                       " entries (the system's state dimension), got " +
                                       std::to_string(j.size()) + ": " + shown(j)));
  }
  Eigen::VectorXd v(expectedSize);
  for (int i = 0; i < expectedSize; ++i) {
    const auto& entry = j[static_cast<std::size_t>(i)];
    const std::string entryField = field + "[" + std::to_string(i) + "]";
    if (!entry.is_number()) {
      throw InputError(describeInput(source, entryField, "must be a number, got " + shown(entry)));
    }
    v(i) = entry.get<double>();
    if (!std::isfinite(v(i))) {
      throw InputError(describeInput(source, entryField, "must be finite, got " + shown(entry)));
    }
  }
  return v;
}

// Resolves the state bounds: explicit state_bounds win, else positions from the world and the
// remaining coordinates from the system's model.
void resolveBounds(dynamics::LtiSystem& system, const environments::World& world,
                   const nlohmann::json& descriptor, const std::string& source) {
  const int n = system.stateDimension();
  for (int i = 0; i < world.dimension; ++i) {
    system.lower(i) = world.lower(i);
    system.upper(i) = world.upper(i);
  }
  if (descriptor.contains("state_bounds")) {
    const auto& bounds = descriptor["state_bounds"];
    if (!bounds.is_object()) {
      throw InputError(describeInput(source, "state_bounds",
                                     "must be an object {lower, upper}, got " + shown(bounds)));
    }
    for (const auto& [key, value] : bounds.items()) {
      if (key != "lower" && key != "upper") {
        throw InputError(
            describeInput(source, "state_bounds." + key, "unknown key (allowed: lower, upper)"));
      }
    }
    for (const char* side : {"lower", "upper"}) {
      if (!bounds.contains(side)) {
        throw InputError(describeInput(source, std::string("state_bounds.") + side, "is missing"));
      }
    }
    system.lower = readVector(bounds["lower"], source, "state_bounds.lower", n);
    system.upper = readVector(bounds["upper"], source, "state_bounds.upper", n);
  }
  // The state space's measure (the product of its spans) sets the planners' r-disc radius and
  // informed-sampling measure: an infinite or zero one fails far from here ("no solution",
  // OMPL's errors), so it is refused as the bounds that cause it.
  double measure = 1.0;
  for (int i = 0; i < n; ++i) {
    if (!(system.lower(i) < system.upper(i))) {
      throw InputError(
          describeInput(source, "state_bounds",
                        "lower bound of " + system.stateNames[static_cast<std::size_t>(i)] + " (" +
                            std::to_string(system.lower(i)) + ") must be below its upper bound (" +
                            std::to_string(system.upper(i)) + ")"));
    }
    const double span = system.upper(i) - system.lower(i);
    if (!std::isfinite(span)) {
      throw InputError(describeInput(source, "state_bounds",
                                     "the span of " +
                                         system.stateNames[static_cast<std::size_t>(i)] + " from " +
                                         shown(system.lower(i)) + " to " + shown(system.upper(i)) +
                                         " is beyond double range"));
    }
    measure *= span;
  }
  if (!std::isnormal(measure)) {
    throw InputError(describeInput(source, "state_bounds",
                                   "the state space's measure (the product of the spans of its " +
                                       std::to_string(n) + " coordinates) is " + shown(measure) +
                                       ": it must be finite and above zero"));
  }
}

void checkState(const Eigen::VectorXd& x, const char* field, const Problem& problem,
                const environments::CollisionChecker& checker) {
  const auto& system = problem.system;
  for (int i = 0; i < system.stateDimension(); ++i) {
    if (x(i) < system.lower(i) || x(i) > system.upper(i)) {
      throw InputError(describeInput(
          problem.source, std::string(field) + "[" + std::to_string(i) + "]",
          system.stateNames[static_cast<std::size_t>(i)] + " = " + std::to_string(x(i)) +
              " is outside the state bounds [" + std::to_string(system.lower(i)) + ", " +
              std::to_string(system.upper(i)) + "]"));
    }
  }
  if (!checker.isValid(x.data())) {
    throw InputError(describeInput(problem.source, field,
                                   formatVector(x) +
                                       " is in collision (or the robot leaves the "
                                       "world bounds) in world '" +
                                       problem.world.name + "'"));
  }
}

}  // namespace

Problem parseProblem(const nlohmann::json& descriptor, const std::string& source,
                     const std::string& baseDirectory) {
  if (!descriptor.is_object()) {
    throw InputError(describeInput(source, "", "must be a JSON object, got " + shown(descriptor)));
  }
  static const char* const kKeys[] = {"system", "world", "start", "goal", "state_bounds"};
  for (const auto& [key, value] : descriptor.items()) {
    bool known = false;
    for (const char* allowed : kKeys) {
      known = known || key == allowed;
    }
    if (!known) {
      throw InputError(describeInput(
          source, key, "unknown key (allowed: system, world, start, goal, state_bounds)"));
    }
  }
  for (const char* required : {"system", "world", "start", "goal"}) {
    if (!descriptor.contains(required)) {
      throw InputError(describeInput(source, required, "is missing"));
    }
  }

  Problem problem;
  problem.source = source;
  const ResolvedSystem resolved = resolveSystem(descriptor["system"], source, baseDirectory);
  problem.system = resolved.system;
  if (!resolved.builtin && !descriptor.contains("state_bounds")) {
    throw InputError(
        describeInput(source, "state_bounds",
                      "is required with system '" + problem.system.name +
                          "', which is not built in: its coordinates have no default bounds"));
  }

  const auto& worldField = descriptor["world"];
  if (worldField.is_string()) {
    std::filesystem::path worldPath = worldField.get<std::string>();
    if (worldPath.is_relative()) {
      worldPath = std::filesystem::path(baseDirectory) / worldPath;
    }
    // Only a missing file is reported here; loadWorld names every other reason (a FIFO, a
    // directory, a permission, a symbolic link loop).
    struct stat status {};
    if (::lstat(worldPath.c_str(), &status) != 0 && errno == ENOENT) {
      throw InputError(describeInput(
          source, "world",
          "world file " + shown(worldField) + " not found (looked at " + worldPath.string() + ")"));
    }
    problem.world = environments::loadWorld(worldPath.string());
  } else if (worldField.is_object()) {
    problem.world = environments::parseWorld(worldField, source + ": world");
  } else {
    throw InputError(describeInput(
        source, "world", "must be a path or an inline world object, got " + shown(worldField)));
  }
  if (problem.world.dimension != problem.system.positionDimension) {
    throw InputError(describeInput(
        source, "world",
        "world '" + problem.world.name + "' has dimension " +
            std::to_string(problem.world.dimension) + " but system '" + problem.system.name +
            "' has " + std::to_string(problem.system.positionDimension) + " position coordinates"));
  }

  resolveBounds(problem.system, problem.world, descriptor, source);
  const int n = problem.system.stateDimension();
  problem.start = readVector(descriptor["start"], source, "start", n);
  problem.goal = readVector(descriptor["goal"], source, "goal", n);
  const environments::CollisionChecker checker(problem.world);
  checkState(problem.start, "start", problem, checker);
  checkState(problem.goal, "goal", problem, checker);
  return problem;
}

Problem loadProblem(const std::string& path) {
  const nlohmann::json descriptor =
      readJsonFile(path, "cannot open the problem file", "malformed JSON");
  const auto base = std::filesystem::path(path).parent_path().string();
  return parseProblem(descriptor, path, base.empty() ? "." : base);
}

}  // namespace btit::algorithms
