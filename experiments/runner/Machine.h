// Where and by which binary a results directory's trials ran: DIR/machine.json, one entry per
// `btit run` (a shard resumed on another cluster node adds its own), so that timings are only
// compared between like machines (`btit merge` refuses different CPU models unless told).
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "experiments/runner/Shard.h"

namespace btit::runner {

/// This machine now: {"host", "cpu" (model name), "cores" (online CPUs), "cpus_allowed" (CPUs
/// this process may run on: a cluster task's allocation), "memory" ("23.5 GiB"), "system"
/// (kernel and architecture), "load" ([1, 5, 15] minute load averages)}.
nlohmann::json machineInfo();

/// The running program: {"path" (its executable), "version", "git" (git describe at build)}.
nlohmann::json binaryInfo();

/// The Slurm job this process runs in ({"job", "array_job", "array_task", "node", "partition"},
/// the variables that are set), or null outside Slurm.
nlohmann::json slurmInfo();

/// DIR/machine.json kept up to date over one run: the constructor appends an entry to "runs"
/// (machine, binary, Slurm job, shard, jobs, start time and load) and describes the machine at
/// the top level when the file is new; finish() adds the end time, the end load and the number
/// of trials recorded. Keys already in the file (a hand-written note) are kept.
class MachineRecord {
 public:
  MachineRecord(const std::string& directory, const Shard& shard, long jobs);
  /// Completes this run's entry.
  void finish(long ran, bool interrupted);

 private:
  std::string path_;
  nlohmann::json document_;
};

/// The CPU models a machine.json names: those of its runs, or its top-level "cpu" when it
/// has no runs (hand-written or older files); "unknown" when document is null or names none.
std::set<std::string> cpuModels(const nlohmann::json& document);

/// The shards its runs ran ("I/N"); empty when it records none or is a merge's. Throws
/// InputError naming source when one is malformed.
std::vector<Shard> recordedShards(const nlohmann::json& document, const std::string& source);

/// DIR/machine.json parsed, or null when absent; throws InputError when it is malformed.
nlohmann::json readMachine(const std::string& directory);

/// The machine.json of a merge of directories (their machine.json documents, null when absent)
/// holding records: "merged": true, "cpu" (the one model, or the models joined by " + " and
/// "mixed": true),
/// "machines" ([{host, cpu, cores, memory, trials}], trials counted from the records' host),
/// and "runs" (every source's runs, each with its "directory").
nlohmann::json mergedMachine(const std::vector<std::string>& directories,
                             const std::vector<nlohmann::json>& documents,
                             const std::vector<nlohmann::json>& records);

}  // namespace btit::runner
