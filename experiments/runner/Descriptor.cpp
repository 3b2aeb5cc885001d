#include "experiments/runner/Descriptor.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/Problem.h"
#include "algorithms/SystemJson.h"
#include "algorithms/kinodynamic/SteeringModel.h"
#include "common/Error.h"
#include "common/JsonFile.h"
#include "common/Text.h"

namespace btit::runner {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::set<std::string> kConfigKeys = {"planner", "label", "parameters", "adapter"};
const std::set<std::string> kPlannerDefaultKeys = {"parameters", "adapter"};
// The keys of a resolved descriptor (what a results directory's descriptor.json holds).
const std::set<std::string> kResolvedKeys = {"name",   "problem", "problem_source",  "planners",
                                             "trials", "time",    "cost_resolution", "seed"};

json readJsonFile(const std::string& path, const std::string& what) {
  return btit::readJsonFile(path, "cannot read the " + what, "malformed JSON");
}

std::set<std::string> keysOf(const json& object) {
  std::set<std::string> keys;
  for (const auto& [key, value] : object.items()) {
    keys.insert(key);
  }
  return keys;
}

// Rejects keys of object (at field) that are not in allowed: a typo must not silently fall
// back to a default.
void checkKeys(const json& object, const std::set<std::string>& allowed, const std::string& source,
               const std::string& field) {
  if (!object.is_object()) {
    throw InputError(describeInput(source, field, "must be an object, got " + shown(object)));
  }
  for (const auto& [key, value] : object.items()) {
    if (!allowed.count(key)) {
      throw InputError(describeInput(source, field.empty() ? key : field + "." + key,
                                     "unknown key (allowed: " + joined(allowed) + ")"));
    }
  }
}

const json& required(const json& object, const std::string& key, const std::string& source,
                     const std::string& field) {
  const std::string path = field.empty() ? key : field + "." + key;
  if (!object.contains(key) || object.at(key).is_null()) {
    throw InputError(describeInput(source, path, "required"));
  }
  return object.at(key);
}

long positiveInteger(const json& value, const std::string& source, const std::string& field,
                     long highest) {
  if (!value.is_number_integer() || value.get<long>() < 1 || value.get<long>() > highest) {
    throw InputError(describeInput(
        source, field,
        "must be an integer in [1, " + std::to_string(highest) + "], got " + shown(value)));
  }
  return value.get<long>();
}

/// Longest time per trial (s), as for `btit plan --time`.
constexpr double kMaxTrialTime = 1e6;
/// Most cost-over-time grid times per trial (time / cost_resolution).
constexpr double kMaxCostGridPoints = 1e6;

double positiveNumber(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_number() || !std::isfinite(value.get<double>()) || !(value.get<double>() > 0.0)) {
    throw InputError(
        describeInput(source, field, "must be a positive number, got " + shown(value)));
  }
  return value.get<double>();
}

std::string parameterText(const json& value, const std::string& source, const std::string& field) {
  if (value.is_string()) {
    return value.get<std::string>();
  }
  if (value.is_boolean()) {
    return value.get<bool>() ? "1" : "0";
  }
  if (value.is_number()) {
    return value.dump();
  }
  throw InputError(
      describeInput(source, field, "must be a string, a number or a boolean, got " + shown(value)));
}

algorithms::kinodynamic::AdapterOptions adapterFromJson(const json& adapter,
                                                        const std::string& source,
                                                        const std::string& field) {
  checkKeys(adapter, keysOf(defaults().at("adapter")), source, field);
  algorithms::kinodynamic::AdapterOptions options;
  options.statesPerEdge =
      static_cast<int>(positiveInteger(required(adapter, "states_per_edge", source, field), source,
                                       field + ".states_per_edge", 1000000));
  const json& bounds = required(adapter, "check_state_bounds", source, field);
  if (!bounds.is_boolean()) {
    throw InputError(describeInput(source, field + ".check_state_bounds",
                                   "must be true or false, got " + shown(bounds)));
  }
  options.checkStateBounds = bounds.get<bool>();
  options.sampler.attemptsPerCall = static_cast<unsigned int>(
      positiveInteger(required(adapter, "sampler_attempts_per_call", source, field), source,
                      field + ".sampler_attempts_per_call", 100000000));
  const json& cache = required(adapter, "steering_cache_size", source, field);
  constexpr auto kMaxSlots = algorithms::kinodynamic::kMaxSteeringCacheSlots;
  if (!cache.is_number_integer() || cache.get<double>() < 0.0 ||
      cache.get<double>() > static_cast<double>(kMaxSlots)) {
    throw InputError(describeInput(source, field + ".steering_cache_size",
                                   "must be an integer in [0, " + std::to_string(kMaxSlots) +
                                       "] (slots; 0 disables the cache), got " + shown(cache)));
  }
  options.steeringCacheSize = cache.get<std::size_t>();
  // Both null or absent (a merge patch drops null keys): each problem's system default
  // (defaultSampling); both numbers: that mixture.
  const json none;
  const json& fullShare =
      adapter.contains("sampler_full_share") ? adapter.at("sampler_full_share") : none;
  const json& restFraction =
      adapter.contains("sampler_rest_fraction") ? adapter.at("sampler_rest_fraction") : none;
  if (fullShare.is_null() != restFraction.is_null()) {
    throw InputError(describeInput(source, field + ".sampler_full_share",
                                   "set it and sampler_rest_fraction both or neither (null), got " +
                                       shown(fullShare) + " and " + shown(restFraction)));
  }
  const auto share = [&](const json& value, const char* key) {
    const double number = positiveNumber(value, source, field + "." + key);
    if (number > 1.0) {
      throw InputError(
          describeInput(source, field + "." + key, "must be at most 1, got " + shown(value)));
    }
    return number;
  };
  if (!fullShare.is_null()) {
    options.sampler.distribution = algorithms::kinodynamic::SamplingDistribution{
        share(fullShare, "sampler_full_share"), share(restFraction, "sampler_rest_fraction")};
  }
  options.distanceWeight = positiveNumber(required(adapter, "distance_weight", source, field),
                                          source, field + ".distance_weight");
  return options;
}

// A problem given by path is read and its world inlined, so that the resolved descriptor is
// self-contained: a results directory keeps the exact problem its trials ran on.
json inlineProblem(const json& problem, const fs::path& descriptorDirectory,
                   const std::string& source, std::string& problemSource) {
  json inlined;
  fs::path baseDirectory = descriptorDirectory;
  if (problem.is_string()) {
    const fs::path path = descriptorDirectory / problem.get<std::string>();
    problemSource = path.lexically_normal().string();
    inlined = readJsonFile(problemSource, "problem descriptor");
    baseDirectory = path.parent_path();
  } else if (problem.is_object()) {
    problemSource = source + " (inline problem)";
    inlined = problem;
  } else {
    throw InputError(describeInput(source, "problem",
                                   "must be a path or a problem object, got " + shown(problem)));
  }
  if (inlined.is_object() && inlined.contains("world") && inlined.at("world").is_string()) {
    const fs::path world = baseDirectory / inlined.at("world").get<std::string>();
    inlined["world"] = readJsonFile(world.lexically_normal().string(), "world");
  }
  // A system file is inlined too (a built-in name stays a name: the model is in the binary).
  if (inlined.is_object() && inlined.contains("system") && inlined.at("system").is_string() &&
      algorithms::namesSystemFile(inlined.at("system").get<std::string>())) {
    const fs::path system = baseDirectory / inlined.at("system").get<std::string>();
    inlined["system"] = readJsonFile(system.lexically_normal().string(), "system file");
  }
  // The problem loader reports every other mistake, naming the problem's own file.
  algorithms::parseProblem(inlined, problemSource, baseDirectory.string());
  return inlined;
}

}  // namespace

const json& defaults() {
  static const json parsed = json::parse(defaultsText());
  return parsed;
}

json adapterToJson(const algorithms::kinodynamic::AdapterOptions& adapter, bool withHeuristic) {
  json result = {{"states_per_edge", adapter.statesPerEdge},
                 {"check_state_bounds", adapter.checkStateBounds},
                 {"sampler_attempts_per_call", adapter.sampler.attemptsPerCall},
                 {"steering_cache_size", adapter.steeringCacheSize},
                 {"sampler_full_share", adapter.sampler.distribution
                                            ? json(adapter.sampler.distribution->fullShare)
                                            : json(nullptr)},
                 {"sampler_rest_fraction", adapter.sampler.distribution
                                               ? json(adapter.sampler.distribution->restFraction)
                                               : json(nullptr)},
                 {"distance_weight", adapter.distanceWeight}};
  if (withHeuristic) {
    result["heuristic"] = algorithms::kinodynamic::toString(adapter.heuristic);
  }
  return result;
}

namespace {

// Every key of the patch (the descriptor as written), of its adapter and of its planner
// defaults must be one that defaults.json declares.
void checkDescriptorKeys(const json& patch, const json& base, const std::string& path) {
  checkKeys(patch, keysOf(base), path, "");
  if (patch.contains("adapter") && !patch.at("adapter").is_null()) {
    checkKeys(patch.at("adapter"), keysOf(base.at("adapter")), path, "adapter");
  }
  if (!patch.contains("planner_defaults") || patch.at("planner_defaults").is_null()) {
    return;
  }
  if (!patch.at("planner_defaults").is_object()) {
    throw InputError(describeInput(
        path, "planner_defaults", "must be an object, got " + shown(patch.at("planner_defaults"))));
  }
  const auto names = algorithms::plannerNames();
  for (const auto& [planner, entry] : patch.at("planner_defaults").items()) {
    const std::string field = "planner_defaults." + planner;
    // A misspelt planner name would otherwise patch the defaults of no configuration.
    if (std::find(names.begin(), names.end(), planner) == names.end()) {
      throw InputError(describeInput(
          path, field, "unknown planner \"" + planner + "\" (known: " + joined(names) + ")"));
    }
    if (entry.is_null()) {
      continue;
    }
    checkKeys(entry, kPlannerDefaultKeys, path, field);
    if (entry.contains("adapter") && !entry.at("adapter").is_null()) {
      checkKeys(entry.at("adapter"), keysOf(base.at("adapter")), path, field + ".adapter");
    }
  }
}

// One planner configuration (planners[i], at field) with everything it inherits filled in:
// its label, its planner's defaults patched by its own parameters, and the adapter of the
// descriptor patched by its planner's defaults and by its own.
json expandedConfig(const json& config, const std::string& field, const json& plannerDefaults,
                    const json& adapterBase, const json& base, const std::string& path) {
  checkKeys(config, kConfigKeys, path, field);
  const json& planner = required(config, "planner", path, field);
  if (!planner.is_string()) {
    throw InputError(
        describeInput(path, field + ".planner", "must be a planner name, got " + shown(planner)));
  }
  const json entry = plannerDefaults.contains(planner.get<std::string>())
                         ? plannerDefaults.at(planner.get<std::string>())
                         : json::object();
  json parameters = entry.value("parameters", json::object());
  if (config.contains("parameters")) {
    if (!config.at("parameters").is_object()) {
      throw InputError(describeInput(path, field + ".parameters",
                                     "must be an object, got " + shown(config.at("parameters"))));
    }
    parameters.merge_patch(config.at("parameters"));
  }
  json adapter = adapterBase;
  if (entry.contains("adapter") && !entry.at("adapter").is_null()) {
    adapter.merge_patch(entry.at("adapter"));
  }
  if (config.contains("adapter")) {
    checkKeys(config.at("adapter"), keysOf(base.at("adapter")), path, field + ".adapter");
    adapter.merge_patch(config.at("adapter"));
  }
  return {{"label", config.value("label", json(planner))},
          {"planner", planner},
          {"parameters", parameters},
          {"adapter", adapter}};
}

// The planner configurations of the merged descriptor, each expanded (expandedConfig).
json expandedPlanners(const json& merged, const json& base, const std::string& path) {
  const json& planners = required(merged, "planners", path, "");
  if (!planners.is_array() || planners.empty()) {
    throw InputError(describeInput(
        path, "planners",
        "must be a non-empty list of planner configurations, got " + shown(planners)));
  }
  json adapterBase = merged.value("adapter", json());
  if (!adapterBase.is_object()) {
    throw InputError(
        describeInput(path, "adapter", "must be an object, got " + shown(adapterBase)));
  }
  const json plannerDefaults = merged.value("planner_defaults", json::object());
  json expanded = json::array();
  for (std::size_t i = 0; i < planners.size(); ++i) {
    expanded.push_back(expandedConfig(planners[i], "planners[" + std::to_string(i) + "]",
                                      plannerDefaults, adapterBase, base, path));
  }
  return expanded;
}

}  // namespace

Experiment resolveDescriptor(const std::string& path, const Overrides& overrides) {
  const json patch = readJsonFile(path, "experiment descriptor");
  const json& base = defaults();
  checkDescriptorKeys(patch, base, path);
  json merged = base;
  merged.merge_patch(patch);
  if (overrides.trials) {
    merged["trials"] = *overrides.trials;
  }
  if (overrides.time) {
    merged["time"] = *overrides.time;
  }

  const fs::path directory = fs::path(path).parent_path();
  json resolved;
  const json name = merged.value("name", json());
  if (!name.is_null() && !name.is_string()) {
    throw InputError(describeInput(path, "name", "must be a string, got " + shown(name)));
  }
  resolved["name"] = name.is_string() ? name.get<std::string>() : fs::path(path).stem().string();
  std::string problemSource;
  const json& problem = required(merged, "problem", path, "");
  std::vector<FamilyUnit> units;
  if (isFamilyProblem(problem)) {
    // A family sweep records its worlds by digest (they are code, not files): a resumed run
    // whose generator draws other worlds is another experiment.
    const FamilySpec spec = parseFamilySpec(problem, path, "problem", false, directory.string());
    units = generateFamilyUnits(spec, path, "problem");
    resolved["problem"] = familySpecToJson(spec);
    resolved["problem"]["generated"] = unitsToJson(units);
    problemSource = path + " (family " + spec.family + ")";
  } else {
    resolved["problem"] = inlineProblem(problem, directory, path, problemSource);
  }
  resolved["problem_source"] = problemSource;
  resolved["planners"] = expandedPlanners(merged, base, path);
  for (const char* key : {"trials", "time", "cost_resolution", "seed"}) {
    // A key patched to null is gone; experimentFromResolved reports it as required.
    resolved[key] = merged.contains(key) ? merged.at(key) : json();
  }
  Experiment experiment = experimentFromResolved(resolved, path);
  for (std::size_t u = 0; u < units.size(); ++u) {
    experiment.units[u].problem = std::move(units[u].problem);
  }
  // The parameters the descriptor sets in planner_defaults reach only the configurations of
  // that planner; validateExperiment checks them even when no configuration runs it.
  if (patch.contains("planner_defaults") && patch.at("planner_defaults").is_object()) {
    const json& patched = merged.at("planner_defaults");
    for (const auto& [planner, entry] : patch.at("planner_defaults").items()) {
      if (!patched.contains(planner) || !patched.at(planner).contains("parameters")) {
        continue;
      }
      const json& parameters = patched.at(planner).at("parameters");
      if (!parameters.is_object()) {
        throw InputError(describeInput(path, "planner_defaults." + planner + ".parameters",
                                       "must be an object, got " + shown(parameters)));
      }
      auto& texts = experiment.plannerDefaults[planner];
      for (const auto& [key, value] : parameters.items()) {
        texts[key] =
            parameterText(value, path, "planner_defaults." + planner + ".parameters." + key);
      }
    }
  }
  return experiment;
}

namespace {

// The budget of a resolved experiment: trials, time per trial, cost grid resolution, seed.
void readBudget(const json& resolved, const std::string& source, Experiment& experiment) {
  experiment.trials =
      positiveInteger(required(resolved, "trials", source, ""), source, "trials", 100000000);
  experiment.time = positiveNumber(required(resolved, "time", source, ""), source, "time");
  // A longer budget would overflow the trial's deadline on the steady clock.
  if (experiment.time > kMaxTrialTime) {
    throw InputError(describeInput(
        source, "time",
        "must be at most " + shown(json(kMaxTrialTime)) + " s, got " + shown(resolved.at("time"))));
  }
  experiment.costResolution =
      positiveNumber(required(resolved, "cost_resolution", source, ""), source, "cost_resolution");
  // The exports and plots walk the grid r, 2r, ..., time: bound its length.
  if (experiment.time / experiment.costResolution > kMaxCostGridPoints) {
    throw InputError(describeInput(source, "cost_resolution",
                                   "gives more than " + shown(json(kMaxCostGridPoints)) +
                                       " grid times over " + shown(resolved.at("time")) +
                                       " s, got " + shown(resolved.at("cost_resolution"))));
  }
  if (experiment.costResolution > experiment.time) {
    throw InputError(describeInput(source, "cost_resolution",
                                   "must not exceed the time per trial (" +
                                       shown(resolved.at("time")) + " s), got " +
                                       shown(resolved.at("cost_resolution"))));
  }
  const json& seed = required(resolved, "seed", source, "");
  if (!seed.is_number_integer() || seed.get<long long>() < 0 ||
      seed.get<long long>() > 4294967295LL) {
    throw InputError(
        describeInput(source, "seed", "must be an integer in [0, 4294967295], got " + shown(seed)));
  }
  experiment.seed = static_cast<std::uint32_t>(seed.get<long long>());
}

// One resolved planner configuration (at field): a registered planner, a label not in labels
// (added to it), its parameters as text and its adapter.
PlannerConfig plannerConfigFrom(const json& config, const std::string& field,
                                const std::string& source, std::set<std::string>& labels) {
  checkKeys(config, kConfigKeys, source, field);
  PlannerConfig parsed;
  const auto names = algorithms::plannerNames();
  const json& planner = required(config, "planner", source, field);
  if (!planner.is_string() ||
      std::find(names.begin(), names.end(), planner.get<std::string>()) == names.end()) {
    throw InputError(
        describeInput(source, field + ".planner",
                      "unknown planner " + shown(planner) + " (known: " + joined(names) + ")"));
  }
  parsed.planner = planner.get<std::string>();
  const json& label = required(config, "label", source, field);
  if (!label.is_string() || label.get<std::string>().empty() ||
      label.get<std::string>().find_first_of("\n\r") != std::string::npos) {
    throw InputError(describeInput(source, field + ".label",
                                   "must be a non-empty one-line string, got " + shown(label)));
  }
  parsed.label = label.get<std::string>();
  if (!labels.insert(parsed.label).second) {
    throw InputError(
        describeInput(source, field + ".label",
                      "duplicate label " + shown(label) + " (each configuration needs its own)"));
  }
  const json& parameters = required(config, "parameters", source, field);
  if (!parameters.is_object()) {
    throw InputError(describeInput(source, field + ".parameters",
                                   "must be an object, got " + shown(parameters)));
  }
  const std::string parametersField = field + ".parameters.";
  for (const auto& [key, value] : parameters.items()) {
    parsed.parameters[key] = parameterText(value, source, parametersField + key);
  }
  parsed.adapter =
      adapterFromJson(required(config, "adapter", source, field), source, field + ".adapter");
  parsed.adapter.heuristic = algorithms::findPlanner(parsed.planner).heuristic;
  return parsed;
}

}  // namespace

Experiment experimentFromResolved(const json& resolved, const std::string& source) {
  if (!resolved.is_object()) {
    throw InputError(describeInput(source, "", "must be a JSON object"));
  }
  rejectUnknownKeys(resolved, kResolvedKeys, source, "");
  if (resolved.contains("problem_source") && !resolved.at("problem_source").is_string()) {
    throw InputError(describeInput(
        source, "problem_source", "must be a string, got " + shown(resolved.at("problem_source"))));
  }
  Experiment experiment;
  experiment.resolved = resolved;
  const json& name = required(resolved, "name", source, "");
  if (!name.is_string()) {
    throw InputError(describeInput(source, "name", "must be a string, got " + shown(name)));
  }
  experiment.name = name.get<std::string>();
  experiment.problem = required(resolved, "problem", source, "");
  if (isFamilyProblem(experiment.problem)) {
    experiment.family = parseFamilySpec(experiment.problem, source, "problem", true);
    if (!experiment.problem.contains("generated")) {
      throw InputError(describeInput(source, "problem.generated", "required"));
    }
    experiment.units = unitsFromJson(experiment.problem.at("generated"), *experiment.family, source,
                                     "problem.generated");
  }
  readBudget(resolved, source, experiment);
  std::set<std::string> labels;
  const json& planners = required(resolved, "planners", source, "");
  if (!planners.is_array() || planners.empty()) {
    throw InputError(describeInput(source, "planners", "must be a non-empty list"));
  }
  for (std::size_t i = 0; i < planners.size(); ++i) {
    experiment.configs.push_back(
        plannerConfigFrom(planners[i], "planners[" + std::to_string(i) + "]", source, labels));
  }
  return experiment;
}

json trialProblem(const Experiment& experiment, long trial) {
  const FamilyUnit* unit = experiment.unitOf(trial);
  if (unit == nullptr) {
    return experiment.problem;
  }
  if (!unit->problem.is_null()) {
    return unit->problem;
  }
  const FamilySpec& spec = *experiment.family;
  const std::string where = experiment.resolved.value("problem_source", "problem");
  const environments::FamilyWorld generated = environments::generateFamilyWorld(
      spec.family, spec.dimension, unit->parameter, unit->seed, where);
  const std::string digest = environments::familyWorldDigest(generated);
  if (digest != unit->digest) {
    throw InputError(describeInput(
        where, "problem.generated",
        "world " + spec.family + " " + json(unit->parameter).dump() + " seed " +
            std::to_string(unit->seed) + " is now drawn with digest " + digest + ", not " +
            unit->digest + " as recorded: this btit generates other worlds"));
  }
  return familyProblem(generated, spec.system, where, spec.stateBounds);
}

void validateExperiment(const Experiment& experiment, const std::string& source) {
  // Every world of a sweep is a problem of its own; the planners are built on the first.
  for (std::size_t u = 1; u < experiment.units.size(); ++u) {
    algorithms::parseProblem(trialProblem(experiment, static_cast<long>(u)),
                             source + ": problem.generated[" + std::to_string(u) + "]", ".");
  }
  const algorithms::Problem problem =
      algorithms::parseProblem(trialProblem(experiment, 0), source + ": problem", ".");
  for (const auto& [planner, parameters] : experiment.plannerDefaults) {
    try {
      algorithms::kinodynamic::AdapterOptions adapter;
      adapter.heuristic = algorithms::findPlanner(planner).heuristic;
      algorithms::kinodynamic::KinodynamicSetup setup(problem, adapter);
      algorithms::makePlanner(planner, setup.spaceInformation(), parameters);
    } catch (const InputError& error) {
      throw InputError(describeInput(source, "planner_defaults." + planner, error.what()));
    }
  }
  for (std::size_t i = 0; i < experiment.configs.size(); ++i) {
    const PlannerConfig& config = experiment.configs[i];
    const std::string field = "planners[" + std::to_string(i) + "] (label '" + config.label + "')";
    try {
      algorithms::kinodynamic::KinodynamicSetup setup(problem, config.adapter);
      algorithms::makePlanner(config.planner, setup.spaceInformation(), config.parameters);
    } catch (const InputError& error) {
      throw InputError(describeInput(source, field, error.what()));
    }
  }
}

bool sameExperiment(const json& a, const json& b) {
  json left = a;
  json right = b;
  for (json* side : {&left, &right}) {
    if (side->is_object()) {
      side->erase("name");
      side->erase("problem_source");
    }
  }
  return left == right;
}

nlohmann::json withoutTrials(const json& descriptor) {
  json copy = descriptor;
  if (copy.is_object()) {
    copy.erase("trials");
  }
  return copy;
}

bool sameExperimentButTrials(const json& a, const json& b) {
  return sameExperiment(withoutTrials(a), withoutTrials(b));
}

}  // namespace btit::runner
