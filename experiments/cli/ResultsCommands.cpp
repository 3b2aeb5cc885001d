// `btit merge`, `btit status` and `btit export-ompl`: operations on results directories.
#include <iostream>
#include <sstream>

#include "common/Error.h"
#include "common/Files.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/cli/Parse.h"
#include "experiments/runner/Merge.h"
#include "experiments/runner/OmplExport.h"
#include "experiments/runner/ResultsDirectory.h"
#include "experiments/runner/Status.h"

namespace btit::cli {

namespace {

constexpr const char* kMergeUsage =
    "usage: btit merge DIR... --out OUT [--allow-mixed]\n"
    "  Joins results directories of the same experiment (e.g. shards) into OUT, which must be\n"
    "  absent or empty, with a machine.json naming the machines they ran on. Refuses\n"
    "  directories of different experiments, trials recorded twice, and directories whose\n"
    "  machine.json names different CPU models (timings not comparable) unless --allow-mixed\n"
    "  (exit status 2).\n";

constexpr const char* kStatusUsage =
    "usage: btit status DIR... [--shard I/N]\n"
    "  How far the results directories of one experiment (one directory, or the shards of a\n"
    "  run) are: trials recorded per configuration (crashed and overran among them), per\n"
    "  directory recorded and missing of its shard (--shard for one directory, else the shards\n"
    "  its machine.json records, else the whole experiment), and trials recorded twice.\n"
    "  Exit status: 0 when every trial of the directories' shards is recorded exactly once,\n"
    "  1 when some are missing or recorded twice, 2 on bad input.\n";

constexpr const char* kExportUsage =
    "usage: btit export-ompl DIR -o results.log\n"
    "  Writes the trials of a results directory as an OMPL benchmark log, which\n"
    "  `ompl_benchmark_statistics results.log -d results.db` turns into a Planner Arena\n"
    "  database (best cost over time on the descriptor's cost_resolution grid).\n";

}  // namespace

int runMerge(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kMergeUsage;
    return 0;
  }
  const MergeArgs parsed = parseMergeArgs(args);
  runner::mergeResults(parsed.directories, parsed.out, std::cerr, parsed.allowMixed);
  return 0;
}

int runStatus(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kStatusUsage;
    return 0;
  }
  const StatusArgs parsed = parseStatusArgs(args);
  const runner::ResultsStatus status = runner::resultsStatus(parsed.directories, parsed.shard);
  runner::printStatus(status, std::cout);
  return status.complete() ? 0 : 1;
}

int runExportOmpl(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kExportUsage;
    return 0;
  }
  const ExportArgs parsed = parseExportArgs(args);
  const std::string& out = parsed.out;
  // The log replaces no input: not a file of the directory, not any file it reads.
  runner::refuseOutputOverInput(
      out, "-o", parsed.directory,
      {parsed.directory + "/descriptor.json", parsed.directory + "/trials.jsonl",
       parsed.directory + "/version.json"});
  checkOutputPath(out, "OMPL log");
  std::ostringstream log;
  runner::exportOmplLog(parsed.directory, log, std::cerr);
  // Written whole or not at all: a refused export leaves an existing file as it was.
  writeFileAtomically(out, log.str(), "OMPL log");
  std::cerr << "wrote " << out << "\n";
  return 0;
}

}  // namespace btit::cli
