// machine.json (where and by which binary each run ran), `btit merge` refusing different CPU
// models unless --allow-mixed, and `btit status` over one directory and over shards.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "RunnerTestSupport.h"

namespace btit::runner {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::btit;
using testing::ScratchDirectory;
using testing::shell;

const std::string kTiny = testing::dataFile("tiny.json");

// tiny.json (2 configurations x 2 trials) at a short budget into dir, as shard (I/N).
void runShard(const std::string& dir, const std::string& shard, const std::string& env = "") {
  const auto run = shell(
      env + btit("run '" + kTiny + "' --out '" + dir + "' --time 0.05 --jobs 2 --shard " + shard));
  ASSERT_EQ(run.status, 0) << run.err;
}

json readJson(const std::string& path) {
  return json::parse(testing::readText(path));
}

void writeJson(const std::string& path, const json& value) {
  testing::writeText(path, value.dump(1) + "\n");
}

std::string cpuModelOfThisMachine() {
  std::ifstream file("/proc/cpuinfo");
  std::string line;
  while (std::getline(file, line)) {
    if (line.rfind("model name", 0) == 0) {
      return line.substr(line.find_first_not_of(" \t", line.find(':') + 1));
    }
  }
  return "";
}

TEST(Machine, EachRunRecordsItsMachineBinaryShardAndSlurmJob) {
  ScratchDirectory scratch;
  const std::string dir = scratch / "shard-2";
  runShard(dir, "2/2");
  json machine = readJson(dir + "/machine.json");
  ASSERT_EQ(machine["runs"].size(), 1u) << machine.dump(1);
  const json& run = machine["runs"][0];
  EXPECT_EQ(run["shard"], "2/2");
  EXPECT_EQ(run["jobs"], 2);
  EXPECT_EQ(run["ran"], 2);
  EXPECT_EQ(run["interrupted"], false);
  EXPECT_TRUE(run["slurm"].is_null()) << "not in a Slurm job";
  EXPECT_EQ(run["binary"]["path"], fs::canonical(BTIT_BINARY).string());
  EXPECT_FALSE(run["binary"]["git"].get<std::string>().empty());
  EXPECT_EQ(run["load_start"].size(), 3u);
  EXPECT_EQ(run["load_end"].size(), 3u);
  EXPECT_GE(run["cores"].get<int>(), 1);
  EXPECT_GE(run["cpus_allowed"].get<int>(), 1);
  const std::string model = cpuModelOfThisMachine();
  if (!model.empty()) {
    EXPECT_EQ(run["cpu"], model);
    EXPECT_EQ(machine["cpu"], model);
  }

  // A second run (here: inside a Slurm array task) adds its entry and keeps what was there.
  machine["note"] = "hand-written";
  writeJson(dir + "/machine.json", machine);
  runShard(dir, "2/2",
           "SLURM_JOB_ID=47 SLURM_ARRAY_JOB_ID=44 SLURM_ARRAY_TASK_ID=2 SLURMD_NODENAME=n7 ");
  machine = readJson(dir + "/machine.json");
  ASSERT_EQ(machine["runs"].size(), 2u);
  EXPECT_EQ(machine["note"], "hand-written");
  EXPECT_EQ(machine["runs"][1]["ran"], 0) << "the shard was complete";
  EXPECT_EQ(machine["runs"][1]["slurm"],
            (json{{"job", "47"}, {"array_job", "44"}, {"array_task", "2"}, {"node", "n7"}}));
}

TEST(Merge, RefusesDifferentCpuModelsUnlessAllowedAndNamesTheMachines) {
  ScratchDirectory scratch;
  const std::string one = scratch / "shard-1";
  const std::string two = scratch / "shard-2";
  runShard(one, "1/2");
  runShard(two, "2/2");
  const auto same =
      shell(btit("merge '" + one + "' '" + two + "' --out '" + (scratch / "same") + "'"));
  ASSERT_EQ(same.status, 0) << same.err;
  json merged = readJson(scratch / "same/machine.json");
  EXPECT_EQ(merged["merged"], true);
  EXPECT_FALSE(merged.contains("mixed"));
  ASSERT_EQ(merged["machines"].size(), 1u) << merged.dump(1);
  EXPECT_EQ(merged["machines"][0]["trials"], 4);
  EXPECT_EQ(merged["runs"].size(), 2u);
  EXPECT_EQ(merged["runs"][1]["directory"], two);

  // Shard 2 as if it had run on another node with another CPU.
  json machine = readJson(two + "/machine.json");
  machine["runs"][0]["cpu"] = "Other CPU 9000";
  machine["runs"][0]["host"] = "node2";
  writeJson(two + "/machine.json", machine);
  std::string trials = testing::readText(two + "/trials.jsonl");
  const std::string host = testing::trialRecords(two)[0]["host"].get<std::string>();
  for (std::size_t at = 0;
       (at = trials.find("\"host\":\"" + host + "\"", at)) != std::string::npos;) {
    trials.replace(at, host.size() + 9, "\"host\":\"node2\"");
  }
  testing::writeText(two + "/trials.jsonl", trials);

  const auto refused =
      shell(btit("merge '" + one + "' '" + two + "' --out '" + (scratch / "refused") + "'"));
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("different CPU models"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("'Other CPU 9000' (" + two + ")"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--allow-mixed"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(scratch / "refused"));

  const auto mixed = shell(
      btit("merge '" + one + "' '" + two + "' --out '" + (scratch / "mixed") + "' --allow-mixed"));
  ASSERT_EQ(mixed.status, 0) << mixed.err;
  EXPECT_NE(mixed.err.find("mixing CPU models"), std::string::npos) << mixed.err;
  merged = readJson(scratch / "mixed/machine.json");
  EXPECT_EQ(merged["mixed"], true);
  ASSERT_EQ(merged["machines"].size(), 2u) << merged.dump(1);
  for (const auto& entry : merged["machines"]) {
    EXPECT_EQ(entry["trials"], 2) << entry.dump();
    EXPECT_EQ(entry["cpu"] == "Other CPU 9000", entry["host"] == "node2") << entry.dump();
  }

  // A directory without machine.json is of an unknown machine: not mixed with a known one.
  fs::remove(two + "/machine.json");
  const auto unknown =
      shell(btit("merge '" + one + "' '" + two + "' --out '" + (scratch / "unknown") + "'"));
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("'unknown' (" + two + ")"), std::string::npos) << unknown.err;
}

TEST(Status, CountsRecordedMissingAndDuplicatedTrialsPerConfigurationAndShard) {
  ScratchDirectory scratch;
  const std::string one = scratch / "shard-1";
  const std::string two = scratch / "shard-2";
  runShard(one, "1/2");
  // Shard 1 alone: its own part is complete (ordinals 0 and 2: both trials of BIT*).
  auto status = shell(btit("status '" + one + "'"));
  EXPECT_EQ(status.status, 0) << status.out << status.err;
  EXPECT_NE(status.out.find("2/2 trials recorded (the directories' shards hold 2 of the "
                            "experiment's 4): complete"),
            std::string::npos)
      << status.out;
  // Told it is shard 2 of 2, the same directory misses both of that shard's trials.
  status = shell(btit("status '" + one + "' --shard 2/2"));
  EXPECT_EQ(status.status, 1) << status.out;
  EXPECT_NE(status.out.find("0/2 trials recorded"), std::string::npos) << status.out;

  runShard(two, "2/2");
  status = shell(btit("status '" + one + "' '" + two + "'"));
  EXPECT_EQ(status.status, 0) << status.out << status.err;
  EXPECT_NE(status.out.find("4/4 trials recorded: complete"), std::string::npos) << status.out;

  // One trial of shard 2 lost: missing in that shard and for ABIT*.
  std::string trials = testing::readText(two + "/trials.jsonl");
  testing::writeText(two + "/trials.jsonl", trials.substr(trials.find('\n') + 1));
  status = shell(btit("status '" + one + "' '" + two + "'"));
  EXPECT_EQ(status.status, 1) << status.out;
  EXPECT_NE(status.out.find("3/4 trials recorded: 1 missing"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("ABIT*          1/2"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find(two + "  2/2        1/2        1"), std::string::npos) << status.out;

  // The same trials in two directories.
  fs::copy(one, scratch / "copy", fs::copy_options::recursive);
  status = shell(btit("status '" + one + "' '" + (scratch / "copy") + "'"));
  EXPECT_EQ(status.status, 1) << status.out;
  EXPECT_NE(
      status.out.find("recorded twice: trial 0 of 'BIT*' in " + one + " and " + (scratch / "copy")),
      std::string::npos)
      << status.out;

  // Bad input: exit status 2 naming what is wrong.
  status = shell(btit("status '" + (scratch / "absent") + "'"));
  EXPECT_EQ(status.status, 2);
  EXPECT_NE(status.err.find("descriptor.json"), std::string::npos) << status.err;
  status = shell(btit("status '" + one + "' '" + two + "' --shard 1/2"));
  EXPECT_EQ(status.status, 2);
  EXPECT_NE(status.err.find("--shard"), std::string::npos) << status.err;
}

}  // namespace
}  // namespace btit::runner
