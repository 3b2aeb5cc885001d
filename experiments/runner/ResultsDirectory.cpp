#include "experiments/runner/ResultsDirectory.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>

#include "common/Error.h"
#include "common/Files.h"
#include "common/JsonFile.h"
#include "experiments/runner/Version.h"

namespace btit::runner {

using nlohmann::json;

namespace {

std::string inside(const std::string& directory, const std::string& name) {
  return directory + "/" + name;
}

// The names in directory other than "." and ".."; InputError when it cannot be listed.
std::vector<std::string> entries(const std::string& directory) {
  DIR* listing = ::opendir(directory.c_str());
  if (listing == nullptr) {
    throw InputError(describeInput(directory, "", "cannot list the directory: " + osReason(errno)));
  }
  std::vector<std::string> names;
  while (const dirent* entry = ::readdir(listing)) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") {
      names.push_back(name);
    }
  }
  ::closedir(listing);
  return names;
}

bool exists(const std::string& path) {
  struct stat status {};
  return ::lstat(path.c_str(), &status) == 0;
}

// True when the directory holds nothing but a lock file (left by a run that stopped before it
// wrote the descriptor).
bool emptyButLock(const std::string& directory) {
  const auto names = entries(directory);
  return std::all_of(names.begin(), names.end(),
                     [](const std::string& name) { return name == kLockFile; });
}

// DIR/descriptor.json, refused (InputError naming the first difference) unless it is
// experiment up to its number of trials.
json refuseOtherExperiment(const std::string& directory, const Experiment& experiment) {
  const json recorded = readDescriptor(directory);
  if (!sameExperimentButTrials(experiment.resolved, recorded)) {
    throw InputError(describeInput(
        inside(directory, "descriptor.json"), "",
        "holds a different experiment (" +
            firstDifference(withoutTrials(experiment.resolved), withoutTrials(recorded)) +
            "); choose another --out directory"));
  }
  return recorded;
}

}  // namespace

bool isResultsFileName(const std::string& name) {
  static const char* const kNames[] = {"descriptor.json", "version.json", "trials.jsonl",
                                       "trials.jsonl.gz", "machine.json", kLockFile,
                                       kTornFile};
  return std::any_of(std::begin(kNames), std::end(kNames),
                     [&](const char* known) { return name == known; });
}

void refuseOutputOverInput(const std::string& output, const std::string& option,
                           const std::string& directory, const std::vector<std::string>& inputs) {
  const auto target = fileIdentity(output);
  for (const auto& input : inputs) {
    const auto identity = fileIdentity(input);
    if (target && identity && *target == *identity) {
      throw InputError(describeInput(
          option, "", "'" + output + "' is the input '" + input + "': refusing to write over it"));
    }
  }
  if (directory.empty()) {
    return;
  }
  const std::string name = output.substr(output.find_last_of('/') + 1);
  const auto folder = fileIdentity(parentFolder(output));
  const auto results = fileIdentity(directory);
  if (folder && results && *folder == *results && isResultsFileName(name)) {
    throw InputError(describeInput(option, "",
                                   "'" + output + "' is a file of the results directory '" +
                                       directory + "': refusing to write over it"));
  }
  if (target && results && *target == *results) {
    throw InputError(describeInput(option, "", "'" + output + "' is the results directory"));
  }
}

json readDescriptor(const std::string& directory) {
  const std::string path = inside(directory, "descriptor.json");
  if (!exists(path) && errno == ENOENT) {
    throw InputError(describeInput(path, "", "missing: not a btit results directory"));
  }
  return readJsonFile(path, "cannot read the results directory's descriptor", "malformed JSON");
}

json readVersion(const std::string& directory) {
  const std::string path = inside(directory, "version.json");
  if (!exists(path) && errno == ENOENT) {
    return nullptr;  // made by a btit that did not write one
  }
  return readJsonFile(path, "cannot read the results directory's version file", "malformed JSON");
}

Experiment readExperiment(const std::string& directory) {
  return experimentFromResolved(readDescriptor(directory), inside(directory, "descriptor.json"));
}

std::string firstDifference(const json& here, const json& there) {
  const json patch = json::diff(there, here);
  if (patch.empty()) {
    return "no difference";
  }
  const json& op = patch.front();
  std::string text = "at " + op.value("path", std::string("/"));
  const json::json_pointer pointer(op.value("path", std::string("")));
  const auto shownAt = [](const json& document, const json::json_pointer& where) {
    if (!document.contains(where)) {
      return std::string("(absent)");
    }
    return shown(document.at(where), 60);
  };
  return text + ": " + shownAt(here, pointer) + " requested, " + shownAt(there, pointer) +
         " recorded";
}

void createDirectories(const std::string& directory) {
  struct stat status {};
  if (::stat(directory.c_str(), &status) == 0) {
    if (!S_ISDIR(status.st_mode)) {
      throw InputError(describeInput(
          directory, "", "exists and is " + fileKind(status.st_mode) + ", not a directory"));
    }
    return;
  }
  if (errno != ENOENT) {
    throw InputError(describeInput(directory, "", osReason(errno)));
  }
  const std::string parent = parentFolder(directory);
  if (parent != directory) {
    createDirectories(parent);
  }
  if (::mkdir(directory.c_str(), 0777) != 0 && errno != EEXIST) {
    throw InputError(
        describeInput(directory, "", "cannot create the directory: " + osReason(errno)));
  }
}

DirectoryLock::DirectoryLock(const std::string& directory, const std::string& command,
                             bool readOnly) {
  const std::string path = inside(directory, kLockFile);
  // O_NONBLOCK: a FIFO in its place must not hang the open; O_NOFOLLOW: nor a link elsewhere.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  bool writable = fd_ >= 0;
  if (fd_ < 0 && readOnly && (errno == EROFS || errno == EACCES)) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd_ < 0) {
      return;  // a lock file cannot exist where nobody can write: there is no writer to wait for
    }
  }
  if (fd_ < 0) {
    throw InputError(
        describeInput(directory, "", "cannot lock (" + path + "): " + osReason(errno)));
  }
  struct stat status {};
  if (::fstat(fd_, &status) != 0 || !S_ISREG(status.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(describeInput(path, "", "the lock file is not a regular file"));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char text[256] = {};
    const ssize_t count = ::pread(fd_, text, sizeof text - 1, 0);
    std::string holder = count > 0 ? std::string(text, static_cast<std::size_t>(count)) : "";
    holder.erase(std::find(holder.begin(), holder.end(), '\n'), holder.end());
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw InputError(describeInput(
          directory, "",
          "in use by " + (holder.empty() ? std::string("another process") : holder) +
              ": a results directory has one writer at a time; wait until it ends, or choose "
              "another directory"));
    }
    throw InputError(
        describeInput(directory, "", "cannot lock (" + path + "): " + osReason(error)));
  }
  if (writable) {
    // For the message a second writer gets; the lock itself is the flock, not this text.
    const std::string text = command + " (PID " + std::to_string(::getpid()) + ")\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) < 0) {
      // A lock file that cannot say who holds it still locks.
    }
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

ResultsDirectory::ResultsDirectory(const std::string& directory, const Experiment& experiment)
    : directory_(directory), experiment_(experiment) {
  const std::string descriptorPath = inside(directory, "descriptor.json");
  const std::string trialsPath = inside(directory, "trials.jsonl");
  // Every check comes before the first write: a refused directory is left as it was (but for
  // the lock file of a results directory).
  struct stat status {};
  const bool existed = ::stat(directory.c_str(), &status) == 0;
  if (!existed && errno != ENOENT) {
    throw InputError(describeInput(directory, "", osReason(errno)));
  }
  const std::string unrelated =
      "is not empty and has no descriptor.json: not a btit results directory, refusing to "
      "write into it";
  if (existed) {
    if (!S_ISDIR(status.st_mode)) {
      throw InputError(describeInput(
          directory, "", "exists and is " + fileKind(status.st_mode) + ", not a directory"));
    }
    if (!exists(descriptorPath) && !emptyButLock(directory)) {
      throw InputError(describeInput(directory, "", unrelated));
    }
    if (exists(descriptorPath)) {
      refuseOtherExperiment(directory, experiment);  // before the lock file is made
    }
  } else {
    createDirectories(directory);
  }
  lock_.emplace(directory, "btit run", false);

  // Under the lock, again: a writer may have come and gone since the look above.
  const bool fresh = !exists(descriptorPath);
  if (fresh && !emptyButLock(directory)) {
    throw InputError(describeInput(directory, "", unrelated));
  }
  json grown;  // the recorded descriptor with the larger trial count of this run, if it grows
  Experiment checked = experiment;  // what the records must be trials of
  if (!fresh) {
    const json recorded = refuseOtherExperiment(directory, experiment);
    // More trials of the same experiment: the directory grows and its descriptor says so
    // (fewer: the run does the first ones, which are there, and the descriptor keeps its count).
    const long recordedTrials = readExperiment(directory).trials;
    if (experiment.trials > recordedTrials) {
      grown = recorded;
      grown["trials"] = experiment.trials;
    }
    checked.trials = std::max(experiment.trials, recordedTrials);
  }
  const TrialsScan scan = scanTrials(
      trialsPath, checked, [this](json&&, const TrialKey& key) { finished_.insert(key); });

  if (fresh) {
    writeFileAtomically(descriptorPath, experiment.resolved.dump(2) + "\n", "descriptor");
  } else if (!grown.is_null()) {
    writeFileAtomically(descriptorPath, grown.dump(2) + "\n", "descriptor");
  }
  experiment_.trials = checked.trials;
  if (!exists(inside(directory, "version.json"))) {
    writeFileAtomically(inside(directory, "version.json"), versionInfo().dump(2) + "\n",
                        "version file");
  }
  fd_ = ::open(trialsPath.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NONBLOCK, 0644);
  if (fd_ < 0) {
    throw InputError(
        describeInput(trialsPath, "", "cannot open for appending: " + osReason(errno)));
  }
  if (!scan.torn.empty()) {
    // A record cut short by a kill: kept aside, whole, so that nothing written is lost, and
    // cut from trials.jsonl, so that the next record starts on its own line.
    const std::string tornPath = inside(directory, kTornFile);
    const int torn = ::open(tornPath.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const std::string line = scan.torn + "\n";
    if (torn < 0 || !writeAll(torn, line.data(), line.size()) || ::fsync(torn) != 0) {
      const int error = errno;
      if (torn >= 0) ::close(torn);
      throw InputError(
          describeInput(tornPath, "", "cannot set aside a torn last line: " + osReason(error)));
    }
    ::close(torn);
    if (::ftruncate(fd_, static_cast<off_t>(scan.wholeBytes)) != 0 || ::fsync(fd_) != 0) {
      throw InputError(
          describeInput(trialsPath, "", "cannot cut a torn last line: " + osReason(errno)));
    }
    notes_.push_back(trialsPath + ": its last line (" + std::to_string(scan.torn.size()) +
                     " bytes, a write cut short) was not a whole record; set aside in " + tornPath);
  }
}

ResultsDirectory::~ResultsDirectory() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

void ResultsDirectory::append(const json& record) {
  const std::string trialsPath = inside(directory_, "trials.jsonl");
  // The runner writes only records its readers take: a record the schema refuses is a bug here.
  TrialKey key;
  try {
    key = checkTrialRecord(record, experiment_, "the record to append");
  } catch (const InputError& error) {
    throw std::logic_error(std::string("the runner made a bad record: ") + error.what());
  }
  // A child's stderr may hold any bytes: invalid UTF-8 is replaced, never a reason to fail.
  const std::string line = record.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
  struct stat status {};
  if (::fstat(fd_, &status) != 0) {
    throw InputError(describeInput(trialsPath, "", osReason(errno)));
  }
  if (!writeAll(fd_, line.data(), line.size()) || ::fsync(fd_) != 0) {
    const int error = errno;
    // Whatever part of the line landed is cut away: the file keeps whole records only.
    [[maybe_unused]] const int cut = ::ftruncate(fd_, status.st_size);
    throw InputError(
        describeInput(trialsPath, "", "cannot append a trial record: " + osReason(error)));
  }
  finished_.insert(key);
}

}  // namespace btit::runner
