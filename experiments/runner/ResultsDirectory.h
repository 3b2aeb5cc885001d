// A results directory: descriptor.json (the resolved experiment), version.json (what built
// it), and trials.jsonl (one JSON record per finished trial, appended whole and synced).
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace btit::runner {

/// (configuration label, trial index): the identity of a trial within an experiment.
using TrialKey = std::pair<std::string, long>;

/// The whole lines of a trials.jsonl file, parsed; a trailing partial line (a run killed
/// mid-write) is left out. Throws InputError naming the file and line of a malformed record.
std::vector<nlohmann::json> readTrials(const std::string& path);

/// DIR/descriptor.json parsed; throws InputError when it is missing or malformed.
nlohmann::json readDescriptor(const std::string& directory);

/// A description of the first difference between two resolved descriptors, for messages.
std::string firstDifference(const nlohmann::json& here, const nlohmann::json& there);

/// An open results directory of one experiment, ready to append trial records.
class ResultsDirectory {
 public:
  /// Opens directory for the resolved experiment, creating it when absent. Refuses (InputError,
  /// nothing written) a directory holding a different experiment, an unrelated non-empty
  /// directory, or a malformed trials.jsonl. A trailing partial line is truncated away.
  ResultsDirectory(const std::string& directory, const nlohmann::json& resolved);
  ~ResultsDirectory();
  ResultsDirectory(const ResultsDirectory&) = delete;
  ResultsDirectory& operator=(const ResultsDirectory&) = delete;

  /// Trials already recorded.
  const std::set<TrialKey>& finished() const { return finished_; }
  /// Appends record as one line with a single write(2) and fsyncs, so that a kill leaves only
  /// whole lines. Throws std::runtime_error when the disk refuses.
  void append(const nlohmann::json& record);
  /// The directory's path.
  const std::string& path() const { return directory_; }

 private:
  std::string directory_;
  int fd_ = -1;
  std::set<TrialKey> finished_;
};

/// Writes text to path atomically (temporary file, fsync, rename).
void writeFileAtomically(const std::string& path, const std::string& text);

/// The key of a trial record; throws InputError naming source when it has none.
TrialKey trialKey(const nlohmann::json& record, const std::string& source);

}  // namespace btit::runner
