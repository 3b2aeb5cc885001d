// Where ompl::tools::Benchmark's console messages go: beside the benchmark log, not into the
// working directory.
#pragma once

#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Time.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace btit::algorithms {

/// Moves the file in which benchmark (after benchmark()) saved the console messages of its runs
/// (Request::saveConsoleOutput): OMPL 1.5.2 writes "ompl_<host>_<start time>.console" into the
/// working directory, where runs from several folders pile up. It goes beside log instead, named
/// like log with ".console" for ".log" (r4.log -> r4.console). Returns the new path, or "" when
/// there was no such file (saveConsoleOutput off) or it could not be moved.
inline std::string moveBenchmarkConsole(const ompl::tools::Benchmark& benchmark,
                                        const std::string& log) {
  namespace fs = std::filesystem;
  const auto& experiment = benchmark.getRecordedExperimentData();
  const fs::path written =
      "ompl_" + experiment.host + "_" + ompl::time::as_string(experiment.startTime) + ".console";
  fs::path target(log);
  target.replace_extension(".console");
  std::error_code error;
  if (!fs::exists(written, error)) return "";
  fs::rename(written, target, error);
  if (error) {  // another file system: copy, then remove
    error.clear();
    fs::copy_file(written, target, fs::copy_options::overwrite_existing, error);
    if (error) return "";
    fs::remove(written, error);
  }
  return target.string();
}

}  // namespace btit::algorithms
