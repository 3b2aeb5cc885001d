// `btit run` and `btit validate`: experiments from descriptors (experiments/README.md).
#include <unistd.h>

#include <iostream>
#include <thread>

#include "common/Error.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/cli/Parse.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Runner.h"

namespace btit::cli {

namespace {

constexpr const char* kRunUsage =
    "usage: btit run DESCRIPTOR.json --out DIR [--jobs N] [--trials K] [--time S]\n"
    "                [--shard I/N] [--progress auto|bar|lines]\n"
    "  Runs every (planner configuration, trial) of an experiment descriptor, each trial in a\n"
    "  fresh child process, N at a time (default: all cores), appending one JSON line per\n"
    "  finished trial to DIR/trials.jsonl. An existing DIR of the same experiment is resumed;\n"
    "  one holding a different experiment is refused. --trials and --time override the\n"
    "  descriptor (and are recorded in DIR/descriptor.json). --shard I/N runs the trials whose\n"
    "  ordinal mod N is I-1. Exit status: 0 done, 2 bad input, 130 interrupted.\n";

constexpr const char* kValidateUsage =
    "usage: btit validate DESCRIPTOR.json [--trials K] [--time S]\n"
    "  Resolves the descriptor over experiments/defaults.json, loads its problem, builds each\n"
    "  planner configuration once, and prints the resolved descriptor. Exit status 0 or 2.\n";

}  // namespace

int runValidate(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kValidateUsage;
    return 0;
  }
  const ExperimentArgs parsed = parseExperimentArgs(args, false);
  const runner::Experiment experiment =
      runner::resolveDescriptor(parsed.descriptor, parsed.overrides);
  runner::validateExperiment(experiment, parsed.descriptor);
  std::cout << experiment.resolved.dump(2) << "\n";
  std::cerr << parsed.descriptor << ": valid (" << experiment.configs.size()
            << " planner configurations x " << experiment.trials << " trials"
            << (experiment.units.empty() ? ""
                                         : " x " + std::to_string(experiment.units.size()) +
                                               " worlds of family " + experiment.family->family)
            << " of " << experiment.time << " s)\n";
  return 0;
}

int runRun(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kRunUsage;
    return 0;
  }
  ExperimentArgs parsed = parseExperimentArgs(args, true);
  if (!parsed.jobsGiven) {
    parsed.run.jobs = std::max(1U, std::thread::hardware_concurrency());
  }
  parsed.run.progressBar =
      parsed.progress == "bar" || (parsed.progress == "auto" && ::isatty(STDERR_FILENO) == 1);
  const runner::Experiment experiment =
      runner::resolveDescriptor(parsed.descriptor, parsed.overrides);
  runner::validateInChild(experiment, parsed.descriptor);
  const runner::RunSummary summary = runner::runExperiment(experiment, parsed.run, std::cerr);
  if (summary.interrupted) {
    std::cerr << "btit run: interrupted; run the same command again to resume\n";
    return 130;
  }
  return 0;
}

}  // namespace btit::cli
