// Joining results directories of the same experiment (shards) into one.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace btit::runner {

/// Merges the trials of directories into out (absent or empty), ordered by trial ordinal.
/// Throws InputError (out untouched) when a directory holds a different experiment, when two
/// record the same (label, trial), or when out is not empty. Reports counts to log.
void mergeResults(const std::vector<std::string>& directories, const std::string& out,
                  std::ostream& log);

}  // namespace btit::runner
