// Results directory -> OMPL benchmark log, the text format that OMPL's
// ompl_benchmark_statistics turns into a Planner Arena database.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace btit::runner {

/// Writes the trials of directory as an OMPL benchmark log: one planner block per
/// configuration (its resolved parameters as common properties), one run per trial, and the
/// best cost over time on the descriptor's cost_resolution grid as progress data. Every record
/// is checked (TrialRecord.h); the directory is locked meanwhile (ResultsDirectory.h), and a
/// torn last line left out is reported to notes. Throws InputError naming file, line, field.
void exportOmplLog(const std::string& directory, std::ostream& log, std::ostream& notes);

/// One planner's best cost at each time of the grid res, 2 res, ... <= limit, from its
/// improvement events ({time, cost}); infinity before the first solution. analysis/plot_results.py
/// computes its figures' grid itself (analysis/README.md says why the two differ and both exist).
std::vector<std::pair<double, double>> costGrid(const nlohmann::json& improvements, double limit,
                                                double resolution);

}  // namespace btit::runner
