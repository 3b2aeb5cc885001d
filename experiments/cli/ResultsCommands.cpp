// `btit merge` and `btit export-ompl`: operations on results directories.
#include <fstream>
#include <iostream>

#include "common/Error.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/cli/Parse.h"
#include "experiments/runner/Merge.h"
#include "experiments/runner/OmplExport.h"

namespace btit::cli {

namespace {

constexpr const char* kMergeUsage =
    "usage: btit merge DIR... --out OUT\n"
    "  Joins results directories of the same experiment (e.g. shards) into OUT, which must be\n"
    "  absent or empty. Refuses directories of different experiments and trials recorded twice\n"
    "  (exit status 2).\n";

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
  runner::mergeResults(parsed.directories, parsed.out, std::cerr);
  return 0;
}

int runExportOmpl(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kExportUsage;
    return 0;
  }
  const ExportArgs parsed = parseExportArgs(args);
  const std::string& out = parsed.out;
  std::ofstream file(out);
  if (!file) {
    throw InputError(describeInput(out, "", "cannot write the log file"));
  }
  runner::exportOmplLog(parsed.directory, file);
  file.close();
  if (!file) {
    throw InputError(describeInput(out, "", "writing the log file failed"));
  }
  std::cerr << "wrote " << out << "\n";
  return 0;
}

}  // namespace btit::cli
