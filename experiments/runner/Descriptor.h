// Experiment descriptors: a JSON patch over experiments/defaults.json naming a problem, planner
// configurations, a number of trials and a time budget (experiments/README.md). Resolving one
// yields the complete experiment, which is what a results directory records and compares.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/kinodynamic/KinodynamicSetup.h"

namespace btit::runner {

/// The text of experiments/defaults.json, compiled into the binary.
const char* defaultsText();

/// experiments/defaults.json, parsed.
const nlohmann::json& defaults();

/// One planner configuration of an experiment, every default applied.
struct PlannerConfig {
  /// Unique name of the configuration in results and plots, e.g. "BIT*".
  std::string label;
  /// Registry name of the planner, e.g. "bitstar".
  std::string planner;
  /// OMPL parameter name -> value, as makePlanner takes them.
  std::map<std::string, std::string> parameters;
  /// Adapter options of this configuration.
  algorithms::kinodynamic::AdapterOptions adapter;
};

/// Command-line overrides of a descriptor; they become part of the resolved descriptor.
struct Overrides {
  /// --trials: trials per configuration.
  std::optional<long> trials;
  /// --time: seconds per trial.
  std::optional<double> time;
};

/// A resolved experiment: the complete JSON (defaults applied, problem inlined) and its parts.
struct Experiment {
  /// The resolved descriptor, as written to DIR/descriptor.json.
  nlohmann::json resolved;
  /// The descriptor's name (its file stem unless it sets "name").
  std::string name;
  /// The problem descriptor with its world inlined: self-contained.
  nlohmann::json problem;
  /// Planner configurations, in descriptor order.
  std::vector<PlannerConfig> configs;
  /// Trials per configuration.
  long trials = 0;
  /// Time budget per trial (s).
  double time = 0.0;
  /// Resolution of the cost-over-time grid of exports (s).
  double costResolution = 0.0;
  /// Base seed of the per-trial seeds.
  std::uint32_t seed = 0;
};

/// Reads the descriptor at path, applies it as a JSON merge patch (RFC 7386) over the defaults,
/// applies overrides, and checks every key and value. Throws InputError naming the file, the
/// field and the value. Does not load the problem into OMPL (see validateExperiment).
Experiment resolveDescriptor(const std::string& path, const Overrides& overrides = {});

/// Rebuilds an experiment from a resolved descriptor (DIR/descriptor.json); source names it in
/// errors.
Experiment experimentFromResolved(const nlohmann::json& resolved, const std::string& source);

/// Loads the problem and builds every planner configuration once (OMPL checks each parameter
/// name and value), without planning. Throws InputError naming source and the configuration.
void validateExperiment(const Experiment& experiment, const std::string& source);

/// Adapter options as JSON (the descriptor's "adapter" keys), heuristic included when asked.
nlohmann::json adapterToJson(const algorithms::kinodynamic::AdapterOptions& adapter,
                             bool withHeuristic);

/// True when two resolved descriptors describe the same experiment: equal except for "name"
/// and "problem_source", which only label it.
bool sameExperiment(const nlohmann::json& a, const nlohmann::json& b);

/// The same experiment up to its number of trials: a results directory grows when a run asks
/// for more trials of it (trial k is the same trial whatever the count: its seeds and its place
/// in the runner's order depend on k and the configurations only).
bool sameExperimentButTrials(const nlohmann::json& a, const nlohmann::json& b);

/// a and b without their "trials" (for comparing and naming differences other than the count).
nlohmann::json withoutTrials(const nlohmann::json& descriptor);

}  // namespace btit::runner
