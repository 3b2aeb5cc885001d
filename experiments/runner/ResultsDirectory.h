// A results directory: descriptor.json (the resolved experiment), version.json (what built
// it), and trials.jsonl (one JSON record per finished trial, appended whole and synced), with
// one writer at a time: run, merge and export-ompl hold an advisory lock on it while they work.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "experiments/runner/Descriptor.h"
#include "experiments/runner/TrialRecord.h"

namespace btit::runner {

/// The lock file of a results directory (it holds the PID and command of its holder).
inline constexpr const char* kLockFile = ".btit-lock";
/// Where resume sets aside a torn last line of trials.jsonl (a write cut short by a kill).
inline constexpr const char* kTornFile = "trials.jsonl.torn";

/// True for the name of a file a results directory keeps (descriptor.json, version.json,
/// trials.jsonl, its lock, its torn lines...): no output of btit may be written over one.
bool isResultsFileName(const std::string& name);

/// Refuses (InputError naming the option and the path) an output path that would replace an
/// input: the same file as one of inputs, or a file of the results directory directory.
void refuseOutputOverInput(const std::string& output, const std::string& option,
                           const std::string& directory, const std::vector<std::string>& inputs);

/// DIR/descriptor.json parsed (strict JSON, a regular file); throws InputError when it is
/// missing or malformed.
nlohmann::json readDescriptor(const std::string& directory);

/// DIR/version.json parsed (strict JSON, a regular file), or null when the directory has none;
/// throws InputError when it is there but unreadable or malformed.
nlohmann::json readVersion(const std::string& directory);

/// The experiment DIR/descriptor.json holds.
Experiment readExperiment(const std::string& directory);

/// A description of the first difference between two resolved descriptors, for messages.
std::string firstDifference(const nlohmann::json& here, const nlohmann::json& there);

/// Creates directory and its missing parents; InputError naming the path and the reason.
void createDirectories(const std::string& directory);

/// An exclusive advisory lock (flock(2)) on DIR/.btit-lock for as long as the object lives. The
/// kernel releases it when its holder dies, so the lock of a killed process never blocks.
class DirectoryLock {
 public:
  /// Locks directory (which exists) for command ("btit run"), writing this process's PID and
  /// command into the lock file; throws InputError naming the directory and the holder's PID
  /// when another process holds it. readOnly: on a file system that is mounted read-only, or a
  /// directory this process may not write, nothing is locked (no writer can be there either).
  DirectoryLock(const std::string& directory, const std::string& command, bool readOnly);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// An open results directory of one experiment, locked, ready to append trial records.
class ResultsDirectory {
 public:
  /// Opens directory for experiment, creating it when absent, and locks it (DirectoryLock).
  /// Refuses (InputError, nothing written) a directory holding a different experiment, an
  /// unrelated non-empty directory, a directory another process writes, or a trials.jsonl
  /// with a record that is not a trial of the experiment (TrialRecord.h). A torn last line is
  /// moved to DIR/trials.jsonl.torn and reported in notes().
  ResultsDirectory(const std::string& directory, const Experiment& experiment);
  ~ResultsDirectory();
  ResultsDirectory(const ResultsDirectory&) = delete;
  ResultsDirectory& operator=(const ResultsDirectory&) = delete;

  /// Trials already recorded.
  const std::set<TrialKey>& finished() const { return finished_; }
  /// Appends record (a record of the experiment, TrialRecord.h) as one line and fsyncs it.
  /// When the file system refuses (full, read-only, an I/O error), the file is cut back to its
  /// whole lines and InputError names it and the reason.
  void append(const nlohmann::json& record);
  /// The directory's path.
  const std::string& path() const { return directory_; }
  /// What opening did that a user should hear of (a torn line set aside), one line each.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  std::string directory_;
  Experiment experiment_;
  std::optional<DirectoryLock> lock_;
  int fd_ = -1;
  std::set<TrialKey> finished_;
  std::vector<std::string> notes_;
};

}  // namespace btit::runner
