#include "experiments/runner/Machine.h"

#include <sched.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "common/Error.h"
#include "common/Files.h"
#include "common/JsonFile.h"
#include "experiments/runner/ResultsDirectory.h"
#include "experiments/runner/Version.h"

namespace btit::runner {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The value after "key<spaces>:" on the first line of a /proc file that starts with key.
std::string procField(const std::string& path, const std::string& key) {
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line)) {
    if (line.rfind(key, 0) != 0) {
      continue;
    }
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      continue;
    }
    const auto start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? "" : line.substr(start);
  }
  return "";
}

json loadAverages() {
  std::ifstream file("/proc/loadavg");
  std::array<double, 3> load{};
  if (!(file >> load[0] >> load[1] >> load[2])) {
    return nullptr;
  }
  return json(load);
}

std::string memoryText() {
  const std::string total = procField("/proc/meminfo", "MemTotal");  // "24683212 kB"
  if (total.empty()) {
    return "unknown";
  }
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.1f GiB", std::atof(total.c_str()) / 1048576.0);
  return text.data();
}

json environmentValue(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr || *value == '\0' ? json() : json(value);
}

}  // namespace

json machineInfo() {
  std::string cpu = procField("/proc/cpuinfo", "model name");
  struct utsname names {};
  const bool named = ::uname(&names) == 0;
  if (cpu.empty()) {
    cpu = std::string("unknown (") + (named ? names.machine : "?") + ")";
  }
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  const json cpusAllowed =
      ::sched_getaffinity(0, sizeof(allowed), &allowed) == 0 ? json(CPU_COUNT(&allowed)) : json();
  return {{"host", hostName()},
          {"cpu", cpu},
          {"cores", std::thread::hardware_concurrency()},
          {"cpus_allowed", cpusAllowed},
          {"memory", memoryText()},
          {"system", named ? std::string(names.sysname) + " " + names.release + " " + names.machine
                           : std::string("unknown")},
          {"load", loadAverages()}};
}

json binaryInfo() {
  std::error_code error;
  const fs::path path = fs::read_symlink("/proc/self/exe", error);
  json info = versionInfo();
  return {{"path", error ? json() : json(path.string())},
          {"version", info["btit"]},
          {"git", info["git_describe_build"]}};
}

json slurmInfo() {
  const json job = environmentValue("SLURM_JOB_ID");
  if (job.is_null()) {
    return nullptr;
  }
  json info = {{"job", job}};
  for (const auto& [key, variable] :
       {std::pair{"array_job", "SLURM_ARRAY_JOB_ID"},
        std::pair{"array_task", "SLURM_ARRAY_TASK_ID"}, std::pair{"node", "SLURMD_NODENAME"},
        std::pair{"partition", "SLURM_JOB_PARTITION"}}) {
    const json value = environmentValue(variable);
    if (!value.is_null()) {
      info[key] = value;
    }
  }
  return info;
}

json readMachine(const std::string& directory) {
  const std::string path = (fs::path(directory) / "machine.json").string();
  struct stat status {};
  if (::lstat(path.c_str(), &status) != 0 && errno == ENOENT) {
    return nullptr;
  }
  const json document =
      readJsonFile(path, "cannot read the results directory's machine file", "malformed JSON");
  if (!document.is_object() || (document.contains("runs") && !document.at("runs").is_array())) {
    throw InputError(describeInput(path, "", "expected an object whose \"runs\" is a list"));
  }
  return document;
}

MachineRecord::MachineRecord(const std::string& directory, const Shard& shard, long jobs)
    : path_((fs::path(directory) / "machine.json").string()), document_(readMachine(directory)) {
  json machine = machineInfo();
  if (document_.is_null()) {
    document_ = json::object();
    for (const char* key : {"host", "cpu", "cores", "memory", "system"}) {
      document_[key] = machine[key];
    }
  }
  json run = std::move(machine);
  run["load_start"] = run["load"];
  run.erase("load");
  run["started"] = utcNow();
  run["shard"] = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  run["jobs"] = jobs;
  run["binary"] = binaryInfo();
  run["slurm"] = slurmInfo();
  document_["runs"].push_back(std::move(run));
  writeFileAtomically(path_, document_.dump(1) + "\n", "machine file");
}

void MachineRecord::finish(long ran, bool interrupted) {
  json& run = document_["runs"].back();
  run["finished"] = utcNow();
  run["load_end"] = loadAverages();
  run["ran"] = ran;
  run["interrupted"] = interrupted;
  writeFileAtomically(path_, document_.dump(1) + "\n", "machine file");
}

std::set<std::string> cpuModels(const json& document) {
  std::set<std::string> models;
  if (document.is_object() && document.contains("runs")) {
    for (const auto& run : document.at("runs")) {
      if (run.is_object() && run.contains("cpu") && run.at("cpu").is_string()) {
        models.insert(run.at("cpu").get<std::string>());
      }
    }
  }
  if (models.empty() && document.is_object() && document.contains("cpu") &&
      document.at("cpu").is_string()) {
    models.insert(document.at("cpu").get<std::string>());
  }
  if (models.empty()) {
    models.insert("unknown");
  }
  return models;
}

std::vector<Shard> recordedShards(const json& document, const std::string& source) {
  std::vector<Shard> shards;
  // A merge holds whatever its sources' shards held: it is judged against the whole experiment.
  if (!document.is_object() || !document.contains("runs") || document.value("merged", false)) {
    return shards;
  }
  for (std::size_t k = 0; k < document.at("runs").size(); ++k) {
    const json& run = document.at("runs").at(k);
    if (!run.is_object() || !run.contains("shard")) {
      continue;
    }
    const std::string field = "runs[" + std::to_string(k) + "].shard";
    if (!run.at("shard").is_string()) {
      throw InputError(
          describeInput(source, field, "expected \"I/N\", got " + run.at("shard").dump()));
    }
    try {
      shards.push_back(parseShard(run.at("shard").get<std::string>()));
    } catch (const InputError&) {
      throw InputError(
          describeInput(source, field, "expected \"I/N\", got " + run.at("shard").dump()));
    }
  }
  return shards;
}

json mergedMachine(const std::vector<std::string>& directories, const std::vector<json>& documents,
                   const std::vector<json>& records) {
  std::map<std::string, json> machines;  // by host
  std::set<std::string> models;
  json runs = json::array();
  for (std::size_t k = 0; k < documents.size(); ++k) {
    const json& document = documents[k];
    for (const std::string& model : cpuModels(document)) models.insert(model);
    if (!document.is_object()) {
      continue;
    }
    json sourceRuns = document.value("runs", json::array());
    if (sourceRuns.empty()) {
      sourceRuns.push_back(document);  // a file without runs describes its one machine
    }
    for (json run : sourceRuns) {
      if (!run.is_object()) {
        continue;
      }
      const std::string host = run.value("host", std::string("unknown"));
      json& machine = machines[host];
      machine["host"] = host;
      for (const char* key : {"cpu", "cores", "memory"}) {
        if (run.contains(key)) {
          machine[key] = run.at(key);
        }
      }
      if (document.contains("runs")) {
        run["directory"] = directories[k];
        runs.push_back(std::move(run));
      }
    }
  }
  for (const auto& record : records) {
    const std::string host = record.contains("host") && record.at("host").is_string()
                                 ? record.at("host").get<std::string>()
                                 : std::string("unknown");
    json& machine = machines[host];
    machine["host"] = host;
    if (!machine.contains("cpu")) {
      machine["cpu"] = "unknown";
    }
    machine["trials"] = machine.value("trials", 0L) + 1;
  }
  std::string cpu;
  for (const auto& model : models) cpu += (cpu.empty() ? "" : " + ") + model;
  json merged = {{"cpu", cpu}, {"merged", true}};
  if (models.size() > 1) {
    merged["mixed"] = true;
  }
  // Cores and memory at the top level only when every machine agrees.
  for (const char* key : {"cores", "memory"}) {
    json common;
    bool agree = true;
    for (const auto& [host, machine] : machines) {
      const json value = machine.value(key, json());
      agree = agree && (common.is_null() || value == common);
      common = common.is_null() ? value : common;
    }
    if (agree && !common.is_null()) {
      merged[key] = common;
    }
  }
  merged["machines"] = json::array();
  for (auto& [host, machine] : machines) {
    if (!machine.contains("trials")) {
      machine["trials"] = 0;
    }
    merged["machines"].push_back(machine);
  }
  merged["runs"] = std::move(runs);
  return merged;
}

}  // namespace btit::runner
