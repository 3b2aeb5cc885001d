#include "experiments/runner/ResultsDirectory.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/Error.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Version.h"

namespace btit::runner {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

TrialKey trialKey(const json& record, const std::string& source) {
  if (!record.is_object() || !record.contains("label") || !record.at("label").is_string() ||
      !record.contains("trial") || !record.at("trial").is_number_integer()) {
    throw InputError(describeInput(source, "", "not a trial record (needs label and trial)"));
  }
  return {record.at("label").get<std::string>(), record.at("trial").get<long>()};
}

std::vector<json> readTrials(const std::string& path) {
  std::vector<json> records;
  if (!fs::exists(path)) {
    return records;
  }
  const std::string text = slurp(path);
  std::size_t begin = 0;
  long line = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      break;  // a partial last line: the write never finished
    }
    ++line;
    const std::string source = path + ":" + std::to_string(line);
    try {
      records.push_back(json::parse(text.substr(begin, end - begin)));
    } catch (const json::parse_error& error) {
      throw InputError(describeInput(source, "", std::string("malformed record: ") + error.what()));
    }
    trialKey(records.back(), source);
    begin = end + 1;
  }
  return records;
}

json readDescriptor(const std::string& directory) {
  const std::string path = (fs::path(directory) / "descriptor.json").string();
  std::ifstream file(path);
  if (!file) {
    throw InputError(describeInput(path, "", "missing: not a btit results directory"));
  }
  try {
    return json::parse(file);
  } catch (const json::parse_error& error) {
    throw InputError(describeInput(path, "", std::string("malformed JSON: ") + error.what()));
  }
}

std::string firstDifference(const json& here, const json& there) {
  const json patch = json::diff(there, here);
  if (patch.empty()) {
    return "no difference";
  }
  const json& op = patch.front();
  std::string text = "at " + op.value("path", std::string("/"));
  const json::json_pointer pointer(op.value("path", std::string("")));
  const auto shown = [](const json& document, const json::json_pointer& where) {
    if (!document.contains(where)) {
      return std::string("(absent)");
    }
    std::string value = document.at(where).dump();
    return value.size() > 60 ? value.substr(0, 57) + "..." : value;
  };
  return text + ": " + shown(here, pointer) + " requested, " + shown(there, pointer) + " recorded";
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  }
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!written || !synced || std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  }
}

ResultsDirectory::ResultsDirectory(const std::string& directory, const json& resolved)
    : directory_(directory) {
  const fs::path root(directory);
  const fs::path descriptorPath = root / "descriptor.json";
  const fs::path trialsPath = root / "trials.jsonl";
  bool fresh = true;
  json grown;  // the recorded descriptor with the larger trial count of this run, if it grows
  // Every check comes before the first write: a refused directory is left exactly as it was.
  if (fs::exists(root)) {
    if (!fs::is_directory(root)) {
      throw InputError(describeInput(directory, "", "exists and is not a directory"));
    }
    if (fs::exists(descriptorPath)) {
      const json recorded = readDescriptor(directory);
      if (!sameExperimentButTrials(resolved, recorded)) {
        throw InputError(
            describeInput(descriptorPath.string(), "",
                          "holds a different experiment (" +
                              firstDifference(withoutTrials(resolved), withoutTrials(recorded)) +
                              "); choose another --out directory"));
      }
      // More trials of the same experiment: the directory grows and its descriptor says so
      // (fewer: the run does the first ones, which are there, and the descriptor keeps its count).
      if (resolved.value("trials", 0L) > recorded.value("trials", 0L)) {
        grown = recorded;
        grown["trials"] = resolved.at("trials");
      }
      fresh = false;
    } else if (!fs::is_empty(root)) {
      throw InputError(describeInput(directory, "",
                                     "is not empty and has no descriptor.json: not a btit results "
                                     "directory, refusing to write into it"));
    }
  }
  std::vector<json> records = readTrials(trialsPath.string());
  for (const auto& record : records) {
    if (!finished_.insert(trialKey(record, trialsPath.string())).second) {
      throw InputError(describeInput(trialsPath.string(), "",
                                     "records trial " + record.at("trial").dump() + " of '" +
                                         record.at("label").get<std::string>() + "' twice"));
    }
  }

  fs::create_directories(root);
  if (fresh) {
    writeFileAtomically(descriptorPath.string(), resolved.dump(2) + "\n");
    writeFileAtomically((root / "version.json").string(), versionInfo().dump(2) + "\n");
  } else if (!grown.is_null()) {
    writeFileAtomically(descriptorPath.string(), grown.dump(2) + "\n");
  }
  fd_ = ::open(trialsPath.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(trialsPath.string() + ": cannot open: " + std::strerror(errno));
  }
  // Cut a partial last line left by a killed run, so the next record starts on its own line.
  const std::string text = slurp(trialsPath.string());
  if (!text.empty() && text.back() != '\n') {
    const std::size_t keep = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (::ftruncate(fd_, static_cast<off_t>(keep)) != 0 || ::fsync(fd_) != 0) {
      throw std::runtime_error(trialsPath.string() +
                               ": cannot truncate a partial line: " + std::strerror(errno));
    }
  }
}

ResultsDirectory::~ResultsDirectory() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

void ResultsDirectory::append(const json& record) {
  const std::string line = record.dump() + "\n";
  // One write(2) on an O_APPEND descriptor: the line lands whole at the end or not at all.
  const ssize_t written = ::write(fd_, line.data(), line.size());
  if (written != static_cast<ssize_t>(line.size())) {
    throw std::runtime_error(directory_ + "/trials.jsonl: short write: " + std::strerror(errno));
  }
  if (::fsync(fd_) != 0) {
    throw std::runtime_error(directory_ + "/trials.jsonl: fsync failed: " + std::strerror(errno));
  }
  finished_.insert(trialKey(record, directory_));
}

}  // namespace btit::runner
