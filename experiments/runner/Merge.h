// Joining results directories of the same experiment (shards) into one.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace btit::runner {

/// Merges the trials of directories into out (absent or empty), ordered by trial ordinal, with
/// a machine.json naming the machines they ran on (mergedMachine). Throws InputError (out
/// untouched) when a directory holds a different experiment, when two record the same (label,
/// trial), when out is not empty, or, unless allowMixed, when their machine.json files name
/// different CPU models (a directory without one counts as the model "unknown"). Reports counts
/// to log.
void mergeResults(const std::vector<std::string>& directories, const std::string& out,
                  std::ostream& log, bool allowMixed = false);

}  // namespace btit::runner
