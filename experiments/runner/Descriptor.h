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
#include "experiments/runner/Families.h"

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
  /// The problem descriptor with its world inlined: self-contained. For a family sweep, the
  /// sweep (FamilySpec's JSON and the list of its worlds, "generated").
  nlohmann::json problem;
  /// A family sweep's description, when the problem is one.
  std::optional<FamilySpec> family;
  /// A family sweep's worlds (empty otherwise): unit u is world u mod worlds of parameter value
  /// u / worlds. Their problems are set when the experiment was resolved from its descriptor.
  std::vector<FamilyUnit> units;
  /// Planner configurations, in descriptor order.
  std::vector<PlannerConfig> configs;
  /// Trials per configuration; in a family sweep, per configuration and world.
  long trials = 0;
  /// Time budget per trial (s).
  double time = 0.0;
  /// Resolution of the cost-over-time grid of exports (s).
  double costResolution = 0.0;
  /// Base seed of the per-trial seeds.
  std::uint32_t seed = 0;

  /// Trial indices per configuration: trials, times the number of worlds of a family sweep.
  /// Trial index t of a sweep is repetition t / worlds on world t mod worlds, so the first
  /// trials x worlds indices stay the same trials whatever the number of repetitions.
  long trialsPerConfiguration() const {
    return trials * static_cast<long>(units.empty() ? 1 : units.size());
  }
  /// The world of trial index t of a family sweep (null for a fixed problem).
  const FamilyUnit* unitOf(long trial) const {
    return units.empty() ? nullptr : &units[static_cast<std::size_t>(trial) % units.size()];
  }
  /// The parameters the descriptor's planner_defaults give each planner it names (defaults
  /// applied), checked by validateExperiment even for a planner no configuration runs; empty
  /// for an experiment read back from a results directory.
  std::map<std::string, std::map<std::string, std::string>> plannerDefaults;
};

/// The problem descriptor (world inlined) that trial index t plans on: the experiment's
/// problem, or the world of the trial in a family sweep (generated again when the experiment was
/// read back from a resolved descriptor; InputError when it no longer matches its digest).
nlohmann::json trialProblem(const Experiment& experiment, long trial);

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
