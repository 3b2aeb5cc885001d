// `btit status`: how far the results directories of one experiment (one directory, or the
// shards of a run) are: trials recorded per configuration and per directory, what is missing
// and what is recorded twice.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "experiments/runner/Shard.h"

namespace btit::runner {

/// One configuration over all directories.
struct ConfigurationStatus {
  std::string label;
  long recorded = 0;  ///< Distinct trials recorded.
  long expected = 0;  ///< Trials the directories' shards hold.
  long crashed = 0;   ///< Of the recorded, status "crashed".
  long overran = 0;   ///< Of the recorded, status "overran".
};

/// One directory.
struct DirectoryStatus {
  std::string directory;
  std::vector<Shard> shards;  ///< Its shards (--shard, machine.json's runs, or 1/1).
  long recorded = 0;          ///< Distinct trials it records.
  long expected = 0;          ///< Trials of its shards.
  long missing = 0;           ///< Trials of its shards recorded in no directory.
};

/// The state of an experiment's results.
struct ResultsStatus {
  std::string name;   ///< The experiment's name.
  long trials = 0;    ///< Trials per configuration.
  double time = 0.0;  ///< Budget per trial (s).
  long total = 0;     ///< Trials of the whole experiment.
  long expected = 0;  ///< Trials of the directories' shards together.
  long recorded = 0;  ///< Of those, recorded.
  std::vector<ConfigurationStatus> configurations;
  std::vector<DirectoryStatus> directories;
  std::vector<std::string> duplicates;  ///< "trial T of 'LABEL' in A and B", one per repeat.
  /// Every trial of the directories' shards recorded exactly once.
  bool complete() const { return recorded == expected && duplicates.empty(); }
};

/// Reads the directories (one experiment: refused with InputError otherwise, as by merge). A
/// directory's shards are shard when given (one directory only), else those its machine.json
/// records, else the whole experiment.
ResultsStatus resultsStatus(const std::vector<std::string>& directories,
                            const std::optional<Shard>& shard);

/// The tables of `btit status`.
void printStatus(const ResultsStatus& status, std::ostream& out);

}  // namespace btit::runner
