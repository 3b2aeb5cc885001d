// The "system" of a problem file: a built-in name, a path to a system file, or a system object
// written inline (docs/ARCHITECTURE.md, "System object"), and the object of a system.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/LtiSystem.h"

namespace btit::algorithms {

/// What a problem's "system" field resolved to.
struct ResolvedSystem {
  /// The system, with no state bounds yet: lower and upper are -/+ the largest double, which
  /// a problem replaces with the world's and its "state_bounds".
  dynamics::LtiSystem system;
  /// True for a built-in model (its own bounds are the defaults); false for a system object.
  bool builtin = false;
};

/// Reads a system object: {"name", "A", "B", "R", "position_dimension"} and optionally "c"
/// (zero), "state_names" ("x1", "x2", ...) and "description". Throws InputError naming source
/// and field (e.g. "system.A[2][1]") for an unknown key, a missing one, a wrong shape, an
/// entry that is not a finite number, R not symmetric positive definite, (A, B) not
/// controllable, or a built-in model's name on matrices that are not that model's.
dynamics::LtiSystem parseSystemObject(const nlohmann::json& object, const std::string& source,
                                      const std::string& field = "system");

/// A JSON file holding a system object.
dynamics::LtiSystem loadSystemFile(const std::string& path);

/// True when a "system" string names a system file (it ends in ".json") rather than a model.
bool namesSystemFile(const std::string& text);

/// A problem's "system" field: a built-in name, a system file (relative to baseDirectory) or
/// an inline object. Throws InputError naming source and name (the field's name in source,
/// "system" in a problem file, "problem.system" in a world-family sweep).
ResolvedSystem resolveSystem(const nlohmann::json& field, const std::string& source,
                             const std::string& baseDirectory, const std::string& name = "system");

/// The system object of a system (without its bounds): what parseSystemObject reads back.
nlohmann::json systemToJson(const dynamics::LtiSystem& system);

}  // namespace btit::algorithms
