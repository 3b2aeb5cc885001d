#include "experiments/runner/Families.h"

#include <charconv>
#include <cmath>
#include <set>

#include "algorithms/SystemJson.h"
#include "common/Error.h"
#include "common/JsonFile.h"
#include "common/Text.h"
#include "dynamics/LtiSystem.h"

namespace btit::runner {

using nlohmann::json;

namespace {

const std::set<std::string> kFamilyKeys = {"family", "system",     "state_bounds", "parameters",
                                           "worlds", "first_seed", "dimension",    "generated"};
constexpr long kMaxWorldsPerValue = 1000;

std::string joinField(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

// Shortest text that reads back as the same double ("4", "0.4").
std::string number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// "file: field", the prefix of a message about that field.
std::string at(const std::string& source, const std::string& field) {
  return field.empty() ? source : source + ": " + field;
}

}  // namespace

bool isFamilyProblem(const json& problem) {
  return problem.is_object() && problem.contains("family");
}

FamilySystem resolveFamilySystem(const json& system, const std::string& source,
                                 const std::string& field, const std::string& baseDirectory) {
  const algorithms::ResolvedSystem named =
      algorithms::resolveSystem(system, source, baseDirectory, field);
  FamilySystem resolved;
  resolved.system = named.system;
  resolved.builtin = named.builtin;
  // A system file is inlined: every world's problem, and the resolved descriptor a resumed run
  // compares, then hold the system itself, not a path that may point elsewhere tomorrow.
  const bool file = system.is_string() && !named.builtin;
  resolved.json = file ? algorithms::systemToJson(named.system) : system;
  return resolved;
}

int systemPositionDimension(const json& system, const std::string& source,
                            const std::string& field) {
  return resolveFamilySystem(system, source, field, ".").system.positionDimension;
}

FamilySpec parseFamilySpec(const json& problem, const std::string& source, const std::string& field,
                           bool resolved, const std::string& baseDirectory) {
  if (!problem.is_object()) {
    throw InputError(describeInput(source, field, "must be an object, got " + shown(problem)));
  }
  for (const auto& [key, value] : problem.items()) {
    if (key == "generated" && !resolved) {
      throw InputError(describeInput(source, joinField(field, key),
                                     "is written by btit when it resolves the descriptor (the "
                                     "list of generated worlds), not given"));
    }
    if (!kFamilyKeys.count(key)) {
      throw InputError(describeInput(source, joinField(field, key),
                                     "unknown key (allowed: " + joined(kFamilyKeys) + ")"));
    }
  }
  const auto required = [&](const char* key) -> const json& {
    if (!problem.contains(key) || problem.at(key).is_null()) {
      throw InputError(describeInput(source, joinField(field, key), "required"));
    }
    return problem.at(key);
  };
  FamilySpec spec;
  const json& family = required("family");
  if (!family.is_string()) {
    throw InputError(describeInput(source, joinField(field, "family"),
                                   "must be a family name, got " + shown(family)));
  }
  spec.family = family.get<std::string>();
  const environments::FamilyInfo& info =
      environments::findFamily(spec.family, at(source, joinField(field, "family")));
  const FamilySystem system =
      resolveFamilySystem(required("system"), source, joinField(field, "system"), baseDirectory);
  spec.system = system.json;
  spec.dimension = system.system.positionDimension;
  if (problem.contains("state_bounds")) {
    // Checked against the system with every world's problem (validateExperiment); as in a
    // problem file, explicit bounds give every coordinate, positions included.
    spec.stateBounds = problem.at("state_bounds");
  } else if (!system.builtin) {
    throw InputError(describeInput(source, joinField(field, "state_bounds"),
                                   "is required with system '" + system.system.name +
                                       "', which is not built in: its coordinates have no "
                                       "default bounds"));
  }
  if (spec.dimension != 2 && spec.dimension != 3) {
    throw InputError(describeInput(source, joinField(field, "system"),
                                   "families are 2D or 3D; the system's positions have " +
                                       std::to_string(spec.dimension) + " coordinates"));
  }
  if (problem.contains("dimension") && !(problem.at("dimension").is_number_integer() &&
                                         problem.at("dimension").get<long>() == spec.dimension)) {
    throw InputError(describeInput(source, joinField(field, "dimension"),
                                   "must be the system's position dimension " +
                                       std::to_string(spec.dimension) + ", got " +
                                       shown(problem.at("dimension"))));
  }
  const json& parameters = required("parameters");
  const std::string parametersField = joinField(field, "parameters");
  if (!parameters.is_array() || parameters.empty()) {
    throw InputError(describeInput(
        source, parametersField, "must be a non-empty list of numbers, got " + shown(parameters)));
  }
  std::set<double> seen;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const json& value = parameters[i];
    const std::string entry = parametersField + "[" + std::to_string(i) + "]";
    const int index = spec.dimension - 2;
    if (!value.is_number() || !std::isfinite(value.get<double>()) ||
        value.get<double>() < info.lowest[index] || value.get<double>() > info.highest[index]) {
      throw InputError(
          describeInput(source, entry,
                        "must be a " + info.parameter + " in [" + number(info.lowest[index]) +
                            ", " + number(info.highest[index]) + "] for " + spec.family + " in " +
                            std::to_string(spec.dimension) + "D, got " + shown(value)));
    }
    if (!seen.insert(value.get<double>()).second) {
      throw InputError(describeInput(source, entry, "repeats the value " + shown(value)));
    }
    spec.parameters.push_back(value.get<double>());
  }
  const json& worlds = required("worlds");
  if (!worlds.is_number_integer() || worlds.get<long long>() < 1 ||
      worlds.get<long long>() > kMaxWorldsPerValue) {
    throw InputError(describeInput(source, joinField(field, "worlds"),
                                   "must be an integer in [1, " +
                                       std::to_string(kMaxWorldsPerValue) + "], got " +
                                       shown(worlds)));
  }
  spec.worlds = worlds.get<long>();
  if (spec.worlds * static_cast<long>(spec.parameters.size()) > kMaxFamilyUnits) {
    throw InputError(describeInput(
        source, joinField(field, "worlds"),
        std::to_string(spec.worlds) + " worlds x " + std::to_string(spec.parameters.size()) +
            " values exceed the " + std::to_string(kMaxFamilyUnits) + " worlds of one sweep"));
  }
  if (problem.contains("first_seed")) {
    const json& first = problem.at("first_seed");
    const long long highest =
        static_cast<long long>(environments::kMaxFamilySeed) - (spec.worlds - 1);
    if (!first.is_number_integer() || first.get<long long>() < 0 ||
        first.get<long long>() > highest) {
      throw InputError(describeInput(
          source, joinField(field, "first_seed"),
          "must be an integer in [0, " + std::to_string(highest) + "] (the last world's seed " +
              "is first_seed + worlds - 1 <= " + std::to_string(environments::kMaxFamilySeed) +
              "), got " + shown(first)));
    }
    spec.firstSeed = first.get<std::uint64_t>();
  }
  return spec;
}

json familySpecToJson(const FamilySpec& spec) {
  json out = {{"family", spec.family},       {"system", spec.system},
              {"dimension", spec.dimension}, {"parameters", spec.parameters},
              {"worlds", spec.worlds},       {"first_seed", spec.firstSeed}};
  if (!spec.stateBounds.is_null()) out["state_bounds"] = spec.stateBounds;
  return out;
}

json familyProblem(const environments::FamilyWorld& generated, const json& system,
                   const std::string& source, const json& stateBounds) {
  const FamilySystem resolved = resolveFamilySystem(system, source, "system", ".");
  const dynamics::LtiSystem& model = resolved.system;
  if (model.positionDimension != generated.dimension) {
    throw InputError(
        describeInput(source, "system",
                      shown(system) + " moves in " + std::to_string(model.positionDimension) +
                          "D; the family's world is " + std::to_string(generated.dimension) + "D"));
  }
  const auto atRest = [&](const Eigen::VectorXd& position) {
    json state = json::array();
    for (int i = 0; i < model.stateDimension(); ++i) {
      state.push_back(i < generated.dimension ? position[i] : 0.0);
    }
    return state;
  };
  json problem = {{"system", resolved.json},
                  {"world", environments::worldToJson(generated.world)},
                  {"start", atRest(generated.start)},
                  {"goal", atRest(generated.goal)}};
  if (!stateBounds.is_null()) problem["state_bounds"] = stateBounds;
  return problem;
}

std::vector<FamilyUnit> generateFamilyUnits(const FamilySpec& spec, const std::string& source,
                                            const std::string& field) {
  std::vector<FamilyUnit> units;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const double parameter = spec.parameters[i];
    const std::string where =
        at(source, joinField(field, "parameters") + "[" + std::to_string(i) + "]");
    for (long j = 0; j < spec.worlds; ++j) {
      const std::uint64_t seed = spec.firstSeed + static_cast<std::uint64_t>(j);
      const environments::FamilyWorld generated =
          environments::generateFamilyWorld(spec.family, spec.dimension, parameter, seed, where);
      FamilyUnit unit;
      unit.parameter = parameter;
      unit.seed = seed;
      unit.discarded = generated.discarded;
      unit.digest = environments::familyWorldDigest(generated);
      unit.problem = familyProblem(generated, spec.system, source, spec.stateBounds);
      units.push_back(std::move(unit));
    }
  }
  return units;
}

json unitsToJson(const std::vector<FamilyUnit>& units) {
  json list = json::array();
  for (const FamilyUnit& unit : units) {
    list.push_back({{"parameter", unit.parameter},
                    {"seed", unit.seed},
                    {"discarded", unit.discarded},
                    {"digest", unit.digest}});
  }
  return list;
}

std::vector<FamilyUnit> unitsFromJson(const json& list, const FamilySpec& spec,
                                      const std::string& source, const std::string& field) {
  const std::size_t expected = spec.parameters.size() * static_cast<std::size_t>(spec.worlds);
  if (!list.is_array() || list.size() != expected) {
    throw InputError(describeInput(
        source, field,
        "must list the sweep's " + std::to_string(expected) + " worlds, got " + shown(list)));
  }
  std::vector<FamilyUnit> units;
  for (std::size_t u = 0; u < list.size(); ++u) {
    const json& entry = list[u];
    const std::string at = field + "[" + std::to_string(u) + "]";
    const double parameter = spec.parameters[u / static_cast<std::size_t>(spec.worlds)];
    const std::uint64_t seed = spec.firstSeed + u % static_cast<std::size_t>(spec.worlds);
    if (!entry.is_object() || !entry.contains("parameter") || !entry.contains("seed") ||
        !entry.contains("discarded") || !entry.contains("digest") ||
        !entry.at("parameter").is_number() || entry.at("parameter").get<double>() != parameter ||
        !entry.at("seed").is_number_unsigned() || entry.at("seed").get<std::uint64_t>() != seed ||
        !entry.at("discarded").is_number_integer() || !entry.at("digest").is_string()) {
      throw InputError(describeInput(source, at,
                                     "must be {parameter: " + json(parameter).dump() +
                                         ", seed: " + std::to_string(seed) +
                                         ", discarded, digest}, got " + shown(entry)));
    }
    FamilyUnit unit;
    unit.parameter = parameter;
    unit.seed = seed;
    unit.discarded = entry.at("discarded").get<int>();
    unit.digest = entry.at("digest").get<std::string>();
    units.push_back(std::move(unit));
  }
  return units;
}

json worldRecord(const std::string& family, const FamilyUnit& unit) {
  return {{"family", family}, {"parameter", unit.parameter}, {"seed", unit.seed}};
}

}  // namespace btit::runner
