#include "experiments/runner/Merge.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/Error.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Machine.h"
#include "experiments/runner/ResultsDirectory.h"
#include "experiments/runner/Version.h"

namespace btit::runner {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Timings of different CPU models are not comparable: refused unless allowMixed.
void checkMachines(const std::vector<std::string>& directories, const std::vector<json>& machines,
                   bool allowMixed, std::ostream& log) {
  std::map<std::string, std::string> firstDirectory;  // CPU model -> the first directory with it
  for (std::size_t k = 0; k < directories.size(); ++k) {
    for (const std::string& model : cpuModels(machines[k]))
      firstDirectory.emplace(model, directories[k]);
  }
  if (firstDirectory.size() < 2) {
    return;
  }
  std::string listed;
  for (const auto& [model, directory] : firstDirectory) {
    listed += (listed.empty() ? "" : ", ") + ("'" + model + "' (" + directory + ")");
  }
  if (!allowMixed) {
    throw InputError(
        "merge: the directories ran on different CPU models, whose timings are not "
        "comparable: " +
        listed +
        " ('unknown': no machine.json); pass --allow-mixed "
        "to merge them anyway");
  }
  log << "merge: mixing CPU models (--allow-mixed): " << listed << "\n";
}

}  // namespace

void mergeResults(const std::vector<std::string>& directories, const std::string& out,
                  std::ostream& log, bool allowMixed) {
  if (directories.empty()) {
    throw InputError("merge: needs at least one results directory");
  }
  if (fs::exists(out) && (!fs::is_directory(out) || !fs::is_empty(out))) {
    throw InputError(describeInput(out, "", "exists and is not an empty directory"));
  }
  const json descriptor = readDescriptor(directories.front());
  std::map<TrialKey, std::string> seen;
  std::vector<json> records;
  std::vector<json> machines;
  json sources = json::array();
  for (const auto& directory : directories) {
    machines.push_back(readMachine(directory));
    const json other = readDescriptor(directory);
    if (!sameExperiment(other, descriptor)) {
      throw InputError(describeInput((fs::path(directory) / "descriptor.json").string(), "",
                                     "holds a different experiment than " + directories.front() +
                                         " (" + firstDifference(other, descriptor) + ")"));
    }
    const std::string trialsPath = (fs::path(directory) / "trials.jsonl").string();
    for (auto& record : readTrials(trialsPath)) {
      const TrialKey key = trialKey(record, trialsPath);
      const auto [where, inserted] = seen.emplace(key, directory);
      if (!inserted) {
        throw InputError(describeInput(trialsPath, "",
                                       "trial " + std::to_string(key.second) + " of '" + key.first +
                                           "' is also in " + where->second));
      }
      records.push_back(std::move(record));
    }
    json version;
    try {
      std::ifstream file((fs::path(directory) / "version.json").string());
      version = json::parse(file);
    } catch (const json::exception&) {
      version = nullptr;
    }
    sources.push_back({{"directory", directory}, {"version", version}});
  }
  std::stable_sort(records.begin(), records.end(), [](const json& a, const json& b) {
    return a.value("ordinal", 0L) < b.value("ordinal", 0L);
  });
  checkMachines(directories, machines, allowMixed, log);

  fs::create_directories(out);
  writeFileAtomically((fs::path(out) / "descriptor.json").string(), descriptor.dump(2) + "\n");
  json version = versionInfo();
  version["merged_from"] = sources;
  writeFileAtomically((fs::path(out) / "version.json").string(), version.dump(2) + "\n");
  std::string text;
  for (const auto& record : records) {
    text += record.dump() + "\n";
  }
  writeFileAtomically((fs::path(out) / "machine.json").string(),
                      mergedMachine(directories, machines, records).dump(1) + "\n");
  writeFileAtomically((fs::path(out) / "trials.jsonl").string(), text);

  const Experiment experiment = experimentFromResolved(descriptor, directories.front());
  const long expected =
      experiment.trialsPerConfiguration() * static_cast<long>(experiment.configs.size());
  log << "merged " << records.size() << " trials from " << directories.size()
      << " directories into " << out << " (" << expected << " in the experiment";
  if (static_cast<long>(records.size()) < expected) {
    log << ", " << expected - static_cast<long>(records.size()) << " still missing";
  }
  log << ")\n";
}

}  // namespace btit::runner
