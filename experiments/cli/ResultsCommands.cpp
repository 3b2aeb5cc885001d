// `btit merge` and `btit export-ompl`: operations on results directories.
#include <fstream>
#include <iostream>

#include "common/Error.h"
#include "experiments/cli/Commands.h"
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

bool wantsHelp(const Args& args) {
  for (const auto& arg : args) {
    if (arg == "--help" || arg == "-h") {
      return true;
    }
  }
  return false;
}

}  // namespace

int runMerge(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kMergeUsage;
    return 0;
  }
  std::vector<std::string> directories;
  std::string out;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--out" || args[k] == "-o") {
      out = requireValue(args, k, args[k]);
    } else if (!args[k].empty() && args[k][0] == '-') {
      throw InputError("unknown option '" + args[k] + "' (see btit merge --help)");
    } else {
      directories.push_back(args[k]);
    }
  }
  if (out.empty()) {
    throw InputError("--out: required (the merged results directory)");
  }
  if (directories.empty()) {
    throw InputError("DIR: at least one results directory required");
  }
  runner::mergeResults(directories, out, std::cerr);
  return 0;
}

int runExportOmpl(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kExportUsage;
    return 0;
  }
  std::string directory;
  std::string out;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "-o" || args[k] == "--out") {
      out = requireValue(args, k, args[k]);
    } else if (!args[k].empty() && args[k][0] == '-') {
      throw InputError("unknown option '" + args[k] + "' (see btit export-ompl --help)");
    } else if (directory.empty()) {
      directory = args[k];
    } else {
      throw InputError("unexpected argument '" + args[k] + "': one results directory only");
    }
  }
  if (directory.empty()) {
    throw InputError("DIR: required (a results directory)");
  }
  if (out.empty()) {
    throw InputError("-o: required (the OMPL log file to write)");
  }
  std::ofstream file(out);
  if (!file) {
    throw InputError(describeInput(out, "", "cannot write the log file"));
  }
  runner::exportOmplLog(directory, file);
  file.close();
  if (!file) {
    throw InputError(describeInput(out, "", "writing the log file failed"));
  }
  std::cerr << "wrote " << out << "\n";
  return 0;
}

}  // namespace btit::cli
