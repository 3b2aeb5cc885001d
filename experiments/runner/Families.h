// World-family sweeps in experiment descriptors: a problem given as a family of generated worlds
// (environments/WorldFamilies.h), a list of parameter values and a number of worlds per value
// (experiments/README.md, "World families").
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynamics/LtiSystem.h"
#include "environments/WorldFamilies.h"

namespace btit::runner {

/// The "problem" of a family sweep, checked: {"family", "system", "state_bounds", "parameters",
/// "worlds", "first_seed"}.
struct FamilySpec {
  /// Family name (environments::worldFamilies()).
  std::string family;
  /// The problem's system as every world's problem gives it: a built-in name or a system
  /// object (a system file is read and inlined).
  nlohmann::json system;
  /// The problem's "state_bounds" (null: the system's defaults; required for a system object).
  nlohmann::json stateBounds;
  /// The world's dimension: the system's position dimension.
  int dimension = 2;
  /// The parameter values, in the descriptor's order.
  std::vector<double> parameters;
  /// Worlds per parameter value.
  long worlds = 0;
  /// Seed of the first world of every value; world j has seed first_seed + j.
  std::uint64_t firstSeed = 1;
};

/// One world of a sweep. Unit u is world u mod worlds of parameter value u / worlds.
struct FamilyUnit {
  /// The family parameter.
  double parameter = 0.0;
  /// The world's seed.
  std::uint64_t seed = 0;
  /// Draws discarded before it (environments::FamilyWorld::discarded).
  int discarded = 0;
  /// environments::familyWorldDigest of the world.
  std::string digest;
  /// Its problem descriptor, world inlined (null until generated).
  nlohmann::json problem;
};

/// Most worlds one sweep may hold (parameter values x worlds per value). Resolving draws every
/// world and certifies its path: about 1-2 ms a 2D world, up to 60 ms a 3D one.
inline constexpr long kMaxFamilyUnits = 1000;

/// True when a descriptor's problem value is a family sweep (an object with a "family" key).
bool isFamilyProblem(const nlohmann::json& problem);

/// Checks a family problem (at field of source) and returns it; throws InputError naming the
/// field and the value: unknown keys, an unknown family or system, a system whose positions are
/// not 2D or 3D, an empty list of values, a value outside the family's range or twice, worlds
/// outside [1, 1000], more than kMaxFamilyUnits worlds, seeds beyond kMaxFamilySeed. Only a
/// resolved descriptor (resolved) may hold the list of generated worlds, "generated".
FamilySpec parseFamilySpec(const nlohmann::json& problem, const std::string& source,
                           const std::string& field, bool resolved,
                           const std::string& baseDirectory = ".");

/// The spec as the resolved descriptor writes it (dimension included).
nlohmann::json familySpecToJson(const FamilySpec& spec);

/// Every world of the sweep, generated, with its problem: parameter-major order. Throws
/// InputError naming source and the parameter value (at field) a world could not be drawn at.
std::vector<FamilyUnit> generateFamilyUnits(const FamilySpec& spec, const std::string& source,
                                            const std::string& field);

/// The units' record in the resolved descriptor: [{parameter, seed, discarded, digest}].
nlohmann::json unitsToJson(const std::vector<FamilyUnit>& units);

/// Units read back from a resolved descriptor's list (problems null), checked against spec:
/// the same parameters and seeds in the same order. Throws InputError naming source and field.
std::vector<FamilyUnit> unitsFromJson(const nlohmann::json& list, const FamilySpec& spec,
                                      const std::string& source, const std::string& field);

/// The problem descriptor of a generated world for system: the world inlined, start and goal
/// at rest (the generated positions, every other state coordinate 0). Throws InputError naming
/// source when the system's positions do not have the world's dimension.
nlohmann::json familyProblem(const environments::FamilyWorld& generated,
                             const nlohmann::json& system, const std::string& source,
                             const nlohmann::json& stateBounds = nullptr);

/// A family's system value resolved: a built-in name, a system file (relative to
/// baseDirectory; read and given back inlined as its object) or a system object.
struct FamilySystem {
  dynamics::LtiSystem system;
  /// What the sweep's problems hold: the name of a built-in, else the system object.
  nlohmann::json json;
  bool builtin = false;
};
/// Throws InputError naming source and field (the message of the system's own check).
FamilySystem resolveFamilySystem(const nlohmann::json& system, const std::string& source,
                                 const std::string& field, const std::string& baseDirectory);

/// The position dimension of a problem's system value (a name, a system file relative to the
/// working directory, or an object); throws InputError naming source and field.
int systemPositionDimension(const nlohmann::json& system, const std::string& source,
                            const std::string& field);

/// The record of a world in trial records: {"family", "parameter", "seed"}.
nlohmann::json worldRecord(const std::string& family, const FamilyUnit& unit);

}  // namespace btit::runner
