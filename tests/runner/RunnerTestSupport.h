// Helpers of the runner tests: scratch directories, shell commands, results files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace btit::testing {

/// Output of one shell command.
struct Shell {
  int status = -1;  ///< Exit status (-1 if it did not exit normally).
  std::string out;  ///< Standard output.
  std::string err;  ///< Standard error.
};

/// Runs command with /bin/sh, capturing stdout and stderr.
Shell shell(const std::string& command);

/// `'BTIT_BINARY' ARGS` as a shell command prefix.
std::string btit(const std::string& args);

/// A test data file: BTIT_SOURCE_DIR/tests/runner/data/NAME.
std::string dataFile(const std::string& name);

/// A fresh empty directory under /tmp, removed when the object dies.
class ScratchDirectory {
 public:
  /// Creates the directory.
  ScratchDirectory();
  ~ScratchDirectory();
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  /// path/name.
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  /// The directory.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A whole file as text ("" when absent).
std::string readText(const std::string& path);

/// Writes text to path.
void writeText(const std::string& path, const std::string& text);

/// The records of DIR/trials.jsonl (whole lines only).
std::vector<nlohmann::json> trialRecords(const std::string& directory);

}  // namespace btit::testing
