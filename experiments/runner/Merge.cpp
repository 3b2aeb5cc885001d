#include "experiments/runner/Merge.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <list>
#include <map>

#include "common/Error.h"
#include "common/Files.h"
#include "common/JsonFile.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Machine.h"
#include "experiments/runner/ResultsDirectory.h"
#include "experiments/runner/Version.h"

namespace btit::runner {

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

// A folder beside out that becomes out in one rename once it is complete, so that a merge that
// fails (a full disk, a bad record) leaves no half-made results directory behind.
class StagingDirectory {
 public:
  explicit StagingDirectory(const std::string& out)
      : path_(parentFolder(out) + "/." + out.substr(out.find_last_of('/') + 1) + ".merging-" +
              std::to_string(::getpid())) {
    if (::mkdir(path_.c_str(), 0777) != 0) {
      throw InputError(describeInput(
          out, "",
          "cannot create the merged directory beside it (" + path_ + "): " + osReason(errno)));
    }
  }
  ~StagingDirectory() {
    if (!path_.empty()) {
      for (const char* name : {"descriptor.json", "version.json", "machine.json", "trials.jsonl"}) {
        ::unlink((path_ + "/" + name).c_str());
      }
      ::rmdir(path_.c_str());
    }
  }
  StagingDirectory(const StagingDirectory&) = delete;
  StagingDirectory& operator=(const StagingDirectory&) = delete;

  const std::string& path() const { return path_; }

  // Renames the staged folder to out (absent, or an empty directory it replaces).
  void commit(const std::string& out) {
    if (std::rename(path_.c_str(), out.c_str()) != 0) {
      throw InputError(
          describeInput(out, "", "cannot put the merged directory in place: " + osReason(errno)));
    }
    path_.clear();
  }

 private:
  std::string path_;
};

}  // namespace

void mergeResults(const std::vector<std::string>& directories, const std::string& out,
                  std::ostream& log, bool allowMixed) {
  if (directories.empty()) {
    throw InputError("merge: needs at least one results directory");
  }
  struct stat status {};
  if (::stat(out.c_str(), &status) == 0) {
    if (!S_ISDIR(status.st_mode)) {
      throw InputError(describeInput(out, "", "exists and is not an empty directory"));
    }
    for (const auto& directory : directories) {
      if (fileIdentity(directory) == fileIdentity(out)) {
        throw InputError(describeInput(out, "", "is one of the directories to merge"));
      }
    }
    if (DIR* listing = ::opendir(out.c_str())) {
      int names = 0;
      while (::readdir(listing) != nullptr) ++names;
      ::closedir(listing);
      if (names > 2) {
        throw InputError(describeInput(out, "", "exists and is not an empty directory"));
      }
    } else {
      throw InputError(describeInput(out, "", osReason(errno)));
    }
  } else if (errno != ENOENT) {
    throw InputError(describeInput(out, "", osReason(errno)));
  }
  // Each directory once, locked for the whole merge: no run appends to a shard being merged.
  std::list<DirectoryLock> locks;
  std::vector<std::pair<FileIdentity, std::string>> given;
  for (const auto& directory : directories) {
    refuseOutputOverInput(out, "--out", directory, {});
    if (const auto identity = fileIdentity(directory)) {
      for (const auto& [other, name] : given) {
        if (other == *identity) {
          throw InputError(describeInput(directory, "", "is given twice (also as " + name + ")"));
        }
      }
      given.emplace_back(*identity, directory);
    }
    locks.emplace_back(directory, "btit merge", true);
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
      throw InputError(describeInput(directory + "/descriptor.json", "",
                                     "holds a different experiment than " + directories.front() +
                                         " (" + firstDifference(other, descriptor) + ")"));
    }
    const Experiment experiment = readExperiment(directory);
    const std::string trialsPath = directory + "/trials.jsonl";
    const TrialsScan scan =
        scanTrials(trialsPath, experiment, [&](json&& record, const TrialKey& key) {
          const auto [where, inserted] = seen.emplace(key, directory);
          if (!inserted) {
            throw InputError(
                describeInput(trialsPath, "", trialText(key) + " is also in " + where->second));
          }
          records.push_back(std::move(record));
        });
    if (!scan.torn.empty()) {
      log << trialsPath << ": its last line (" << scan.torn.size()
          << " bytes) is not a whole record, left out (resuming the run there sets it aside)\n";
    }
    sources.push_back({{"directory", directory}, {"version", readVersion(directory)}});
  }
  std::stable_sort(records.begin(), records.end(), [](const json& a, const json& b) {
    return a.at("ordinal").get<long>() < b.at("ordinal").get<long>();
  });
  checkMachines(directories, machines, allowMixed, log);

  StagingDirectory staging(out);
  writeFileAtomically(staging.path() + "/descriptor.json", descriptor.dump(2) + "\n",
                      "merged descriptor");
  json version = versionInfo();
  version["merged_from"] = sources;
  writeFileAtomically(staging.path() + "/version.json", version.dump(2) + "\n",
                      "merged version file");
  std::string text;
  for (const auto& record : records) {
    text += record.dump() + "\n";
  }
  writeFileAtomically(staging.path() + "/machine.json",
                      mergedMachine(directories, machines, records).dump(1) + "\n",
                      "merged machine file");
  writeFileAtomically(staging.path() + "/trials.jsonl", text, "merged trial records");
  staging.commit(out);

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
