#include "experiments/runner/Status.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "common/Error.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Machine.h"
#include "experiments/runner/ResultsDirectory.h"
#include "experiments/runner/Runner.h"

namespace btit::runner {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string shardText(const std::vector<Shard>& shards) {
  std::ostringstream text;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    text << (k == 0 ? "" : ",") << shards[k].index << "/" << shards[k].count;
  }
  return text.str();
}

std::string trialsPathOf(const std::string& directory) {
  const fs::path plain = fs::path(directory) / "trials.jsonl";
  std::error_code error;  // a path the file system refuses is not packed: the read names it
  if (!fs::exists(plain, error) && fs::exists(plain.string() + ".gz", error)) {
    throw InputError(describeInput(plain.string() + ".gz", "",
                                   "packed: unpack it first (gzip -dk), btit reads trials.jsonl"));
  }
  return plain.string();
}

}  // namespace

ResultsStatus resultsStatus(const std::vector<std::string>& directories,
                            const std::optional<Shard>& shard) {
  if (directories.empty()) {
    throw InputError("status: needs at least one results directory");
  }
  if (shard && directories.size() > 1) {
    throw InputError(describeInput(
        "--shard", "", "applies to one directory only, got " + std::to_string(directories.size())));
  }
  json descriptor = readDescriptor(directories.front());
  for (const auto& directory : directories) {
    const json other = readDescriptor(directory);
    if (!sameExperimentButTrials(other, descriptor)) {
      throw InputError(describeInput(
          (fs::path(directory) / "descriptor.json").string(), "",
          "holds a different experiment than " + directories.front() + " (" +
              firstDifference(withoutTrials(other), withoutTrials(descriptor)) + ")"));
    }
    if (other.value("trials", 0L) > descriptor.value("trials", 0L)) {
      descriptor["trials"] = other.at("trials");
    }
  }
  const Experiment experiment = experimentFromResolved(descriptor, directories.front());
  ResultsStatus status;
  status.name = experiment.name;
  status.trials = experiment.trials;
  status.time = experiment.time;
  status.total = experiment.trialsPerConfiguration() * static_cast<long>(experiment.configs.size());

  std::map<TrialKey, std::string> where;  // recorded trial -> the first directory holding it
  std::map<TrialKey, std::string> outcome;
  std::set<TrialKey> expected;
  for (const auto& directory : directories) {
    DirectoryStatus entry;
    entry.directory = directory;
    if (shard) {
      entry.shards = {*shard};
    } else {
      const std::string source = (fs::path(directory) / "machine.json").string();
      entry.shards = recordedShards(readMachine(directory), source);
      std::sort(entry.shards.begin(), entry.shards.end(), [](const Shard& a, const Shard& b) {
        return std::pair(a.count, a.index) < std::pair(b.count, b.index);
      });
      entry.shards.erase(std::unique(entry.shards.begin(), entry.shards.end(),
                                     [](const Shard& a, const Shard& b) {
                                       return a.index == b.index && a.count == b.count;
                                     }),
                         entry.shards.end());
      if (entry.shards.empty()) {
        entry.shards = {Shard{}};
      }
    }
    const std::string trialsPath = trialsPathOf(directory);
    std::set<TrialKey> own;
    // Every record checked (TrialRecord.h); no lock: a status is often asked of a running run,
    // whose torn last line (a write in progress) is left out.
    scanTrials(trialsPath, experiment, [&](json&& record, const TrialKey& key) {
      const auto [at, inserted] = where.emplace(key, directory);
      if (!inserted) {
        status.duplicates.push_back(trialText(key) + " in " + at->second + " and " + directory);
        return;
      }
      own.insert(key);
      outcome[key] = record.at("status").get<std::string>();
    });
    entry.recorded = static_cast<long>(own.size());
    for (long trial = 0; trial < experiment.trialsPerConfiguration(); ++trial) {
      for (std::size_t c = 0; c < experiment.configs.size(); ++c) {
        const long ordinal = trialOrdinal(trial, c, experiment.configs.size());
        if (std::none_of(entry.shards.begin(), entry.shards.end(),
                         [&](const Shard& s) { return s.contains(ordinal); })) {
          continue;
        }
        ++entry.expected;
        expected.insert({experiment.configs[c].label, trial});
      }
    }
    status.directories.push_back(std::move(entry));
  }
  // Missing per directory: trials of its shards that no directory records.
  for (auto& entry : status.directories) {
    for (long trial = 0; trial < experiment.trialsPerConfiguration(); ++trial) {
      for (std::size_t c = 0; c < experiment.configs.size(); ++c) {
        const long ordinal = trialOrdinal(trial, c, experiment.configs.size());
        const bool mine = std::any_of(entry.shards.begin(), entry.shards.end(),
                                      [&](const Shard& s) { return s.contains(ordinal); });
        if (mine && !where.count({experiment.configs[c].label, trial})) {
          ++entry.missing;
        }
      }
    }
  }
  status.expected = static_cast<long>(expected.size());
  for (const auto& config : experiment.configs) {
    ConfigurationStatus row;
    row.label = config.label;
    for (long trial = 0; trial < experiment.trialsPerConfiguration(); ++trial) {
      const TrialKey key{config.label, trial};
      row.expected += expected.count(key) ? 1 : 0;
      const auto found = outcome.find(key);
      if (found == outcome.end()) {
        continue;
      }
      ++row.recorded;
      row.crashed += found->second == "crashed" ? 1 : 0;
      row.overran += found->second == "overran" ? 1 : 0;
      status.recorded += expected.count(key) ? 1 : 0;
    }
    status.configurations.push_back(row);
  }
  return status;
}

void printStatus(const ResultsStatus& status, std::ostream& out) {
  out << status.name << ": " << status.configurations.size() << " configurations x "
      << status.trials << " trials of " << status.time << " s = " << status.total << " trials\n\n";
  std::size_t width = std::string("configuration").size();
  for (const auto& row : status.configurations) width = std::max(width, row.label.size());
  out << std::left << std::setw(static_cast<int>(width)) << "configuration"
      << "  recorded   crashed  overran\n";
  for (const auto& row : status.configurations) {
    const std::string counts = std::to_string(row.recorded) + "/" + std::to_string(row.expected);
    out << std::setw(static_cast<int>(width)) << row.label << "  " << std::setw(9) << counts << "  "
        << std::setw(7) << row.crashed << "  " << row.overran << "\n";
  }
  width = std::string("directory").size();
  for (const auto& entry : status.directories) width = std::max(width, entry.directory.size());
  out << "\n"
      << std::setw(static_cast<int>(width)) << "directory"
      << "  shard      recorded   missing\n";
  for (const auto& entry : status.directories) {
    const std::string counts =
        std::to_string(entry.recorded) + "/" + std::to_string(entry.expected);
    out << std::setw(static_cast<int>(width)) << entry.directory << "  " << std::setw(9)
        << shardText(entry.shards) << "  " << std::setw(9) << counts << "  " << entry.missing
        << "\n";
  }
  for (const auto& duplicate : status.duplicates) out << "recorded twice: " << duplicate << "\n";
  out << "\n" << status.recorded << "/" << status.expected << " trials recorded";
  if (status.expected < status.total) {
    out << " (the directories' shards hold " << status.expected << " of the experiment's "
        << status.total << ")";
  }
  if (status.complete()) {
    out << ": complete\n";
  } else {
    out << ": " << status.expected - status.recorded << " missing";
    if (!status.duplicates.empty()) {
      out << ", " << status.duplicates.size() << " recorded twice";
    }
    out << "\n";
  }
}

}  // namespace btit::runner
