// Trial records (the lines of trials.jsonl) as every reader takes them: each checked against
// the schema of experiments/trial_record.schema.json and against the experiment it belongs to
// (a label of its descriptor with that configuration's planner, a trial in range, the
// experiment's time limit), and no trial recorded twice. Resume, merge and export-ompl read records
// only through here; analysis/trial_records.py applies the same schema and rules with the same
// messages.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "experiments/runner/Descriptor.h"

namespace btit::runner {

/// The identity of a trial within an experiment: its configuration's label and its index. A
/// trial of a world-family sweep has its world in its index (Experiment::unitOf), and its
/// record's "world" object must be that world.
struct TrialKey {
  std::string label;
  long trial = 0;
  auto operator<=>(const TrialKey&) const = default;
};

/// "trial 3 of 'BIT*'", for messages.
std::string trialText(const TrialKey& key);

/// The text of experiments/trial_record.schema.json, compiled into the binary.
const char* trialRecordSchemaText();

/// Longest line of trials.jsonl read (bytes): a record is a few kB, or a few MB for a planner
/// that improved its solution tens of thousands of times.
inline constexpr std::size_t kMaxRecordBytes = std::size_t{64} << 20;

/// Where trial `trial` of configuration `config` stands: trials interleave configurations
/// (ordinal = trial x configurations + config), so that any prefix or shard of a run covers
/// every configuration alike; and its seed (Seeds.h). checkTrialRecord refuses a record whose
/// ordinal or seed is not its trial's. (analysis/trial_records.py does not check them: the
/// analysis tests' hand-made studies place their trials otherwise, and what it reads was
/// written and merged by btit.)
struct TrialPlace {
  long ordinal = 0;
  std::uint32_t seed = 0;
};
TrialPlace trialPlace(const Experiment& experiment, std::size_t config, long trial);

/// Checks record against the schema and experiment (source, "FILE:LINE", names it) and returns
/// its key. Throws InputError "SOURCE: FIELD: what is wrong".
TrialKey checkTrialRecord(const nlohmann::json& record, const Experiment& experiment,
                          const std::string& source);

/// What a scan of a trials file found besides its records.
struct TrialsScan {
  /// Bytes of the whole lines (up to and including the last newline).
  std::size_t wholeBytes = 0;
  /// The bytes after the last newline: a record whose write was cut short ("" when none).
  std::string torn;
  /// Whole lines read.
  long lines = 0;
};

/// Reads the trials file at path line by line (absent: no records), each whole line parsed as
/// strict JSON (common/JsonFile.h) and checked (checkTrialRecord), refusing a trial recorded
/// twice (naming both lines), and calls each(record, key) in file order. A non-empty torn tail
/// is returned, not read. Throws InputError naming the file, the line and the field.
TrialsScan scanTrials(const std::string& path, const Experiment& experiment,
                      const std::function<void(nlohmann::json&&, const TrialKey&)>& each);

/// Every record of the trials file at path (scanTrials), in file order; the torn tail is left
/// out.
std::vector<nlohmann::json> readTrials(const std::string& path, const Experiment& experiment);

}  // namespace btit::runner
