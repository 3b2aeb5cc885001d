// The trial runner: every (configuration, trial) of an experiment in its own child process,
// several at a time, each finished trial appended to the results directory at once.
#pragma once

#include <ostream>
#include <string>

#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Shard.h"

namespace btit::runner {

/// How to run an experiment.
struct RunOptions {
  /// Results directory (created, or resumed when it holds the same experiment).
  std::string out;
  /// Trials running at once (worker processes).
  long jobs = 1;
  /// Which part of the trials to run.
  Shard shard;
  /// Draw a progress bar in place (a terminal) instead of one line per trial.
  bool progressBar = false;
};

/// Counts of one run.
struct RunSummary {
  long total = 0;            ///< Trials of the experiment in this shard.
  long skipped = 0;          ///< Already recorded before this run.
  long ran = 0;              ///< Recorded by this run.
  long failed = 0;           ///< Of those, crashed or overran.
  bool interrupted = false;  ///< Stopped by SIGINT/SIGTERM; unfinished trials not recorded.
};

/// The ordinal of trial `trial` of configuration `config`: trials interleave configurations,
/// so that any prefix or shard of a run covers every configuration alike.
inline long trialOrdinal(long trial, std::size_t config, std::size_t configs) {
  return trial * static_cast<long>(configs) + static_cast<long>(config);
}

/// Runs the experiment's trials that options.shard holds and out does not yet record. Progress
/// goes to progress. Throws InputError (nothing written) when out holds another experiment.
RunSummary runExperiment(const Experiment& experiment, const RunOptions& options,
                         std::ostream& progress);

/// validateExperiment in a forked child, so that this process (the runner) never touches OMPL
/// and its trials' seeds take effect; rethrows the child's InputError here.
void validateInChild(const Experiment& experiment, const std::string& source);

/// Budget overrun beyond which a trial is killed and recorded as "overran" (s).
constexpr double kOverrunGrace = 1.0;

}  // namespace btit::runner
