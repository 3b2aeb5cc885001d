// Trial records that the schema and an experiment accept, for tests and fuzz targets that
// write results directories by hand.
#pragma once

#include <nlohmann/json.hpp>

#include "experiments/runner/Descriptor.h"
#include "experiments/runner/TrialRecord.h"

namespace btit::testing {

/// A record of trial `trial` of configuration `config` of experiment, as the runner writes one
/// for a solved trial (every field of experiments/trial_record.schema.json filled in, and the
/// world of a family sweep's trial).
inline nlohmann::json exampleRecord(const runner::Experiment& experiment, std::size_t config,
                                    long trial) {
  const runner::TrialPlace place = runner::trialPlace(experiment, config, trial);
  nlohmann::json record = {
      {"label", experiment.configs[config].label},
      {"planner", experiment.configs[config].planner},
      {"trial", trial},
      {"ordinal", place.ordinal},
      {"seed", place.seed},
      {"status", "solved"},
      {"time_limit", experiment.time},
      {"parameters", {{"samples_per_batch", "100"}}},
      {"adapter", {{"states_per_edge", 200}, {"heuristic", "steering"}}},
      {"setup_time", 0.02},
      {"improvements", {{{"time", 0.01}, {"cost", 12.5}}}},
      {"first_solution", {{"time", 0.01}, {"cost", 12.5}}},
      {"final_cost", 12.5},
      {"progress", {{"iterations", 10}}},
      {"counters",
       {{"steering_calls", 5}, {"steering_solves", 4}, {"motion_checks", 3}, {"state_checks", 2}}},
      {"planning_time", experiment.time},
      {"wall_time", experiment.time + 0.03},
      {"overhead", {{"total", 0.03}}},
      {"peak_memory_kib", 10240},
      {"exit", {{"code", 0}}},
      {"jobs", 1},
      {"host", "test"},
      {"btit_version", "test"}};
  if (const runner::FamilyUnit* unit = experiment.unitOf(trial)) {
    record["world"] = runner::worldRecord(experiment.family->family, *unit);
  }
  return record;
}

}  // namespace btit::testing
