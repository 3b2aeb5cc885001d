// The environment refuses and btit says so: a read-only and a full file system (a tmpfs this
// test mounts, when the machine lets it: else skipped, saying why), FIFOs and devices where
// files belong, too few file descriptors, too little memory, two runs on one directory, a run
// stopped and continued, exports onto their own input. Each command exits 2 naming the path
// and the reason (never "internal error"), or finishes; no trial is lost, recorded twice, or
// recorded for the environment's fault.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "RunnerTestSupport.h"

namespace btit::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kTiny = dataFile("tiny.json");

std::string inQuotes(const std::string& text) {
  return "'" + text + "'";
}

// `btit run tiny.json --out OUT` with trials of 0.05 s, one at a time, plain progress lines.
std::string runTiny(const std::string& out, const std::string& extra = "") {
  return btit("run " + inQuotes(kTiny) + " --out " + inQuotes(out) +
              " --time 0.05 --jobs 1 --progress lines " + extra);
}

// The records of DIR: each (label, trial) at most once, none crashed or overran for the
// environment's fault; returns how many.
std::size_t checkedRecords(const std::string& directory) {
  std::set<std::pair<std::string, long>> keys;
  for (const json& record : trialRecords(directory)) {
    const std::pair<std::string, long> key(record["label"].get<std::string>(),
                                           record["trial"].get<long>());
    EXPECT_TRUE(keys.insert(key).second) << "recorded twice: " << record.dump().substr(0, 200);
    EXPECT_TRUE(record["status"] == "solved" || record["status"] == "unsolved")
        << record.dump().substr(0, 400);
  }
  return keys.size();
}

void expectRefused(const Shell& run, const std::vector<std::string>& named,
                   const std::string& what) {
  EXPECT_EQ(run.status, 2) << what << ": " << run.err;
  EXPECT_EQ(run.err.find("internal error"), std::string::npos) << what << ": " << run.err;
  EXPECT_EQ(run.err.find("Traceback"), std::string::npos) << what << ": " << run.err;
  for (const auto& part : named) {
    EXPECT_NE(run.err.find(part), std::string::npos)
        << what << ": no '" << part << "' in " << run.err;
  }
}

// A tmpfs mounted for one test at path (removed with it); reason() says why not when the
// machine refuses (not root, no mount permission in a container).
class Tmpfs {
 public:
  Tmpfs(const std::string& path, const std::string& size) : path_(path) {
    fs::create_directories(path);
    const Shell mount = shell("mount -t tmpfs -o size=" + size + " tmpfs " + inQuotes(path));
    if (mount.status != 0) {
      reason_ = "cannot mount a tmpfs here (" + mount.err + "): skipped";
    }
  }
  ~Tmpfs() {
    if (reason_.empty()) {
      shell("umount -l " + inQuotes(path_));
    }
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  const std::string& reason() const { return reason_; }
  bool remountReadOnly() const {
    return shell("mount -o remount,ro " + inQuotes(path_)).status == 0;
  }

 private:
  std::string path_;
  std::string reason_;
};

TEST(FaultInjection, AReadOnlyFileSystemIsNamedAndNothingIsLost) {
  ScratchDirectory scratch;
  const Tmpfs tmpfs(scratch / "fs", "8m");
  if (!tmpfs.reason().empty()) GTEST_SKIP() << tmpfs.reason();
  const std::string results = scratch / "fs/r";
  ASSERT_EQ(shell(runTiny(results, "--trials 1")).status, 0);
  ASSERT_TRUE(tmpfs.remountReadOnly());
  const std::string before = readText(results + "/trials.jsonl");
  expectRefused(shell(runTiny(results, "--trials 2")), {results, "Read-only file system"},
                "run into it");
  expectRefused(shell(runTiny(scratch / "fs/new", "--trials 1")),
                {scratch / "fs/new", "Read-only file system"}, "run into a new directory");
  expectRefused(
      shell(btit("export-ompl " + inQuotes(results) + " -o " + inQuotes(scratch / "fs/x.log"))),
      {"fs/x.log", "Read-only file system"}, "export onto it");
  expectRefused(shell(btit("merge " + inQuotes(results) + " --out " + inQuotes(scratch / "fs/m"))),
                {"fs/m", "Read-only file system"}, "merge onto it");
  expectRefused(
      shell(btit("plan " + dataFile("../../algorithms/data/wall_gap_di_detour.problem.json") +
                 " --planner bitstar --time 0.05 --out " + inQuotes(scratch / "fs/s.json"))),
      {"--out", "fs/s.json"}, "plan onto it");
  // Reading is fine: nobody can write there, so export and merge need no lock.
  EXPECT_EQ(
      shell(btit("export-ompl " + inQuotes(results) + " -o " + inQuotes(scratch / "x.log"))).status,
      0);
  EXPECT_EQ(shell(btit("merge " + inQuotes(results) + " --out " + inQuotes(scratch / "m"))).status,
            0);
  EXPECT_EQ(readText(results + "/trials.jsonl"), before);
  EXPECT_EQ(checkedRecords(results), 2u);
}

TEST(FaultInjection, AFullFileSystemStopsTheRunWithWholeRecordsAndItResumes) {
  ScratchDirectory scratch;
  const Tmpfs tmpfs(scratch / "fs", "512k");
  if (!tmpfs.reason().empty()) GTEST_SKIP() << tmpfs.reason();
  const std::string results = scratch / "fs/r";
  ASSERT_EQ(shell(runTiny(results, "--trials 1")).status, 0);
  writeText(scratch / "fs/old.log", "an earlier export\n");
  // Fill the file system to its last block.
  shell("dd if=/dev/zero of=" + inQuotes(scratch / "fs/fill") + " bs=4k 2>/dev/null");
  const std::string before = readText(results + "/trials.jsonl");
  expectRefused(shell(runTiny(results, "--trials 3")), {"No space left on device"},
                "run on a full disk");
  EXPECT_EQ(readText(results + "/trials.jsonl").substr(0, before.size()), before);
  EXPECT_EQ(checkedRecords(results), 2u) << "only whole records, none lost";
  expectRefused(
      shell(btit("export-ompl " + inQuotes(results) + " -o " + inQuotes(scratch / "fs/old.log"))),
      {"fs/old.log", "No space left on device"}, "export onto a full disk");
  EXPECT_EQ(readText(scratch / "fs/old.log"), "an earlier export\n") << "the old file stays";
  fs::remove(scratch / "fs/fill");
  const Shell resumed = shell(runTiny(results, "--trials 3"));
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(checkedRecords(results), 6u);
  for (const auto& entry : fs::directory_iterator(scratch / "fs")) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
        << "a temporary file was left: " << entry.path();
  }
}

TEST(FaultInjection, FifosAndDevicesAreRefusedWithoutBeingOpened) {
  ScratchDirectory scratch;
  ASSERT_EQ(::mkfifo((scratch / "fifo").c_str(), 0644), 0);
  const std::string fifo = scratch / "fifo";
  const std::string problem =
      R"({"system": "double_integrator_2d", "world": "fifo", "start": [1, 1, 0, 0], )"
      R"("goal": [9, 9, 0, 0]})";
  writeText(scratch / "p.json", problem);
  const std::string results = scratch / "r";
  ASSERT_EQ(shell(runTiny(results, "--trials 1")).status, 0);
  // A hang would be a finding: each command has 20 s.
  const auto bounded = [](const std::string& command) { return shell("timeout 20 " + command); };
  expectRefused(bounded(btit("plan " + inQuotes(fifo) + " --planner bitstar")), {fifo, "FIFO"},
                "problem");
  expectRefused(bounded(btit("plan /dev/zero --planner bitstar")),
                {"/dev/zero", "character device"}, "problem /dev/zero");
  expectRefused(bounded(btit("plan " + inQuotes(scratch / "p.json") + " --planner bitstar")),
                {fifo, "FIFO"}, "world");
  expectRefused(bounded(btit("validate " + inQuotes(fifo))), {fifo, "FIFO"}, "descriptor");
  expectRefused(
      bounded(btit("plan " + dataFile("../../algorithms/data/wall_gap_di_detour.problem.json") +
                   " --planner bitstar --time 0.05 --out " + inQuotes(fifo))),
      {"--out", "FIFO"}, "solution file");
  expectRefused(bounded(btit("export-ompl " + inQuotes(results) + " -o " + inQuotes(fifo))),
                {fifo, "FIFO"}, "OMPL log");
  for (const std::string name :
       {"trials.jsonl", "descriptor.json", "version.json", "machine.json"}) {
    const std::string copy = scratch / ("copy-" + name);
    fs::copy(results, copy, fs::copy_options::recursive);
    fs::remove(copy + "/" + name);
    ASSERT_EQ(::mkfifo((copy + "/" + name).c_str(), 0644), 0);
    if (name != "machine.json") {  // export-ompl reads no machine.json
      expectRefused(
          bounded(btit("export-ompl " + inQuotes(copy) + " -o " + inQuotes(scratch / "x.log"))),
          {copy + "/" + name, "FIFO"}, "export with a FIFO " + name);
    }
    if (name != "version.json") {
      expectRefused(bounded(runTiny(copy, "--trials 2")), {copy + "/" + name, "FIFO"},
                    "resume with a FIFO " + name);
    }
    if (name == "trials.jsonl" || name == "descriptor.json") {
      expectRefused(bounded("/usr/bin/python3 " +
                            inQuotes(std::string(BTIT_SOURCE_DIR) + "/analysis/summarize.py") +
                            " " + inQuotes(copy)),
                    {copy + "/" + name, "FIFO"}, "summarize.py with a FIFO " + name);
    }
  }
}

TEST(FaultInjection, TooFewFileDescriptorsNeverBecomeAResult) {
#if defined(__SANITIZE_ADDRESS__)
  // The sanitize build (ASan + UBSan) cannot run this: UBSan's vptr check probes memory through a
  // pipe, and with no descriptor free it reports a false "invalid vptr" (measured: ulimit -n 8
  // with one inherited descriptor). The plain build runs it.
  GTEST_SKIP() << "UBSan's vptr check needs free file descriptors of its own (a pipe)";
#endif
  ScratchDirectory scratch;
  std::size_t stopped = 0;
  for (int limit = 8; limit <= 16; limit += 2) {
    const std::string results = scratch / ("r" + std::to_string(limit));
    const Shell run = shell("ulimit -n " + std::to_string(limit) + " && " +
                            btit("run " + inQuotes(kTiny) + " --out " + inQuotes(results) +
                                 " --trials 2 --time 0.05 --jobs 4 --progress lines"));
    if (run.status == 2) {
      ++stopped;
      EXPECT_NE(run.err.find("ulimit -n"), std::string::npos) << run.err;
    } else {
      EXPECT_EQ(run.status, 0) << "ulimit -n " << limit << ": " << run.err;
    }
    EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
    if (fs::exists(results + "/trials.jsonl")) {
      checkedRecords(results);  // nothing crashed for want of a descriptor
    }
    // The same command without the limit finishes the experiment, each trial once.
    ASSERT_EQ(shell(btit("run " + inQuotes(kTiny) + " --out " + inQuotes(results) +
                         " --trials 2 --time 0.05 --jobs 4 --progress lines"))
                  .status,
              0);
    EXPECT_EQ(checkedRecords(results), 4u);
  }
  EXPECT_GE(stopped, 1u) << "no limit was tight enough to matter: the test checked nothing";
}

TEST(FaultInjection, TooLittleMemoryStopsTheRunAndRecordsNothing) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: ulimit -v cannot apply";
#else
  ScratchDirectory scratch;
  // A steering cache of 2^22 slots: a 512 MiB table in each trial's (and the check's) setup.
  writeText(scratch / "d.json",
            R"({"problem": ")" + dataFile("../../algorithms/data/wall_gap_di_detour.problem.json") +
                R"(", "planners": [{"planner": "bitstar"}], "trials": 1, "time": 0.05,)"
                R"( "adapter": {"steering_cache_size": 4194304}})");
  const std::string results = scratch / "r";
  const Shell run =
      shell("ulimit -v 400000 && " + btit("run " + inQuotes(scratch / "d.json") + " --out " +
                                          inQuotes(results) + " --jobs 1 --progress lines"));
  expectRefused(run, {"out of memory", "ulimit -v"}, "run under ulimit -v");
  EXPECT_EQ(readText(results + "/trials.jsonl"), "") << "nothing recorded";
#endif
}

// Waits (at most 20 s) until path holds text containing needle.
bool waitFor(const std::string& path, const std::string& needle) {
  for (int k = 0; k < 2000; ++k) {
    if (readText(path).find(needle) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(FaultInjection, TwoRunsOnOneDirectoryHaveOneWriter) {
  ScratchDirectory scratch;
  const std::string results = scratch / "r";
  const std::string first = btit("run " + inQuotes(kTiny) + " --out " + inQuotes(results) +
                                 " --trials 2 --time 0.3 --jobs 1 --progress lines");
  // The first in the background (its PID in a file), the second once the first holds the lock.
  shell("(" + first + " > /dev/null 2>&1 & echo $! > " + inQuotes(scratch / "pid") + ")");
  ASSERT_TRUE(waitFor(results + "/.btit-lock", "PID")) << readText(results + "/.btit-lock");
  const std::string pid = readText(scratch / "pid").substr(0, readText(scratch / "pid").find('\n'));
  const Shell second = shell(first);
  expectRefused(second, {results, "PID " + pid}, "a second run while the first runs");
  shell("while kill -0 " + pid + " 2>/dev/null; do sleep 0.05; done");
  EXPECT_EQ(checkedRecords(results), 4u);
  // Two started at once: one runs, the other is refused; each trial is recorded once.
  const std::string again = scratch / "again";
  const std::string both = btit("run " + inQuotes(kTiny) + " --out " + inQuotes(again) +
                                " --trials 2 --time 0.2 --jobs 1 --progress lines");
  const Shell pair =
      shell("(" + both + " 2>" + inQuotes(scratch / "a.err") + "; echo $? > " +
            inQuotes(scratch / "a.status") + ") & (" + both + " 2>" + inQuotes(scratch / "b.err") +
            "; echo $? > " + inQuotes(scratch / "b.status") + ") & wait");
  const std::string statuses = readText(scratch / "a.status") + readText(scratch / "b.status");
  EXPECT_TRUE(statuses == "0\n2\n" || statuses == "2\n0\n") << statuses;
  EXPECT_EQ(checkedRecords(again), 4u);
  // The lock of a killed holder blocks nothing: kill -9 a run, the next resumes at once.
  const std::string killed = scratch / "killed";
  shell("(" +
        btit("run " + inQuotes(kTiny) + " --out " + inQuotes(killed) +
             " --trials 2 --time 0.3 --jobs 1 --progress lines") +
        " > /dev/null 2>&1 & echo $! > " + inQuotes(scratch / "pid2") + ")");
  ASSERT_TRUE(waitFor(killed + "/.btit-lock", "PID"));
  shell("kill -9 $(cat " + inQuotes(scratch / "pid2") + "); sleep 0.2");
  const Shell resumed = shell(btit("run " + inQuotes(kTiny) + " --out " + inQuotes(killed) +
                                   " --trials 2 --time 0.3 --jobs 1 --progress lines"));
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(checkedRecords(killed), 4u);
}

TEST(FaultInjection, AStoppedTrialIsRunAgainNotRecordedAsOverrun) {
  ScratchDirectory scratch;
  // Stopped 2.5 s, longer than a trial's 0.3 s budget and the 1 s grace together: recorded as
  // "overran" before. Once the whole process group (Ctrl-Z), once a trial's child alone.
  for (const std::string target : {"group", "child"}) {
    const std::string results = scratch / target;
    shell("(setsid " +
          btit("run " + inQuotes(kTiny) + " --out " + inQuotes(results) +
               " --trials 2 --time 0.3 --jobs 1 --progress lines") +
          " > /dev/null 2>&1 & echo $! > " + inQuotes(scratch / "pid") + ")");
    const std::string pid =
        readText(scratch / "pid").substr(0, readText(scratch / "pid").find('\n'));
    ASSERT_TRUE(waitFor(results + "/trials.jsonl", "\"trial\"")) << "no first trial";
    const std::string stop =
        target == "group" ? "-STOP -- -" + pid : "-STOP $(pgrep -P " + pid + " | head -1)";
    const std::string resume =
        target == "group" ? "-CONT -- -" + pid : "-CONT $(pgrep -P " + pid + " | head -1)";
    shell("kill " + stop + "; sleep 2.5; kill " + resume);
    shell("while kill -0 " + pid + " 2>/dev/null; do sleep 0.05; done");
    EXPECT_EQ(checkedRecords(results), 4u) << target;
  }
}

TEST(FaultInjection, ExportsAndPlansDoNotWriteOverTheirInputs) {
  ScratchDirectory scratch;
  const std::string results = scratch / "r";
  ASSERT_EQ(shell(runTiny(results, "--trials 1")).status, 0);
  std::map<std::string, std::string> before;
  for (const auto& entry : fs::directory_iterator(results)) {
    before[entry.path().string()] = readText(entry.path().string());
  }
  ASSERT_EQ(::link((results + "/trials.jsonl").c_str(), (scratch / "hard.log").c_str()), 0);
  fs::create_symlink(results + "/descriptor.json", scratch / "soft.log");
  for (const std::string& out :
       {results + "/trials.jsonl", results + "/descriptor.json", results + "/version.json",
        results + "/machine.json", results + "/.btit-lock", results, scratch / "hard.log",
        scratch / "soft.log"}) {
    expectRefused(shell(btit("export-ompl " + inQuotes(results) + " -o " + inQuotes(out))), {"-o"},
                  "export -o " + out);
  }
  expectRefused(shell(btit("merge " + inQuotes(results) + " --out " +
                           inQuotes(results + "/trials.jsonl.torn"))),
                {"--out"}, "merge into a file of the directory");
  expectRefused(shell("/usr/bin/python3 " +
                      inQuotes(std::string(BTIT_SOURCE_DIR) + "/analysis/plot_results.py") + " " +
                      inQuotes(results) + " -o " + inQuotes(scratch / "f.png") + " --csv " +
                      inQuotes(results + "/trials.jsonl")),
                {"--csv", "trials.jsonl", "refusing"}, "plot_results.py --csv its input");
  // A refused export (a bad record) leaves an earlier log as it was.
  const std::string log = scratch / "earlier.log";
  writeText(log, "earlier\n");
  const std::string bad = scratch / "bad";
  fs::copy(results, bad, fs::copy_options::recursive);
  writeText(bad + "/trials.jsonl", readText(bad + "/trials.jsonl") + "{\"label\": \"BIT*\"}\n");
  expectRefused(shell(btit("export-ompl " + inQuotes(bad) + " -o " + inQuotes(log))),
                {"trials.jsonl:3"}, "export of a bad record");
  EXPECT_EQ(readText(log), "earlier\n");
  for (const auto& [path, text] : before) {
    EXPECT_EQ(readText(path), text) << path << " changed";
  }
  // btit plan refuses its problem and its world as --out.
  const std::string problem = scratch / "p.json";
  writeText(scratch / "w.json",
            R"({"name": "w", "dimension": 2, "bounds": {"lower": [0, 0], "upper": [10, 10]},)"
            R"( "robot": {"radius": 0.1}, "obstacles": []})");
  writeText(problem, R"({"system": "double_integrator_2d", "world": "w.json",)"
                     R"( "start": [1, 1, 0, 0], "goal": [9, 9, 0, 0]})");
  for (const std::string& out : {problem, scratch / "w.json"}) {
    const std::string kept = readText(out);
    expectRefused(shell(btit("plan " + inQuotes(problem) + " --planner bitstar --time 0.05 --out " +
                             inQuotes(out))),
                  {"--out", "refusing"}, "plan --out " + out);
    EXPECT_EQ(readText(out), kept);
  }
}

TEST(FaultInjection, AHugeTrialCountStartsItsFirstTrialAtOnce) {
  ScratchDirectory scratch;
  const std::string results = scratch / "r";
  shell("(" + runTiny(results, "--trials 100000000") + " > /dev/null 2>&1 & echo $! > " +
        inQuotes(scratch / "pid") + ")");
  const std::string pid = readText(scratch / "pid").substr(0, readText(scratch / "pid").find('\n'));
  EXPECT_TRUE(waitFor(results + "/trials.jsonl", "\"trial\"")) << "no trial recorded";
  // Resident memory of the runner: a few MiB, not 4.4 GB of pending trials.
  const std::string status = readText("/proc/" + pid + "/status");
  const auto at = status.find("VmRSS:");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stol(status.substr(at + 6)), 200 * 1024L) << status.substr(at, 40);
  shell("kill -INT " + pid + "; while kill -0 " + pid + " 2>/dev/null; do sleep 0.05; done");
  checkedRecords(results);
}

}  // namespace
}  // namespace btit::testing
