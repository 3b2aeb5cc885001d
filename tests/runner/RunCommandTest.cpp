// `btit run` and `btit validate` end to end: records, resume, refusal, crashes, kill -9.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

#include "RunnerTestSupport.h"
#include "experiments/runner/Seeds.h"

extern char** environ;

namespace btit::runner {
namespace {

using nlohmann::json;
using testing::btit;
using testing::ScratchDirectory;
using testing::shell;

const std::string kTiny = testing::dataFile("tiny.json");

std::set<std::pair<std::string, long>> keys(const std::vector<json>& records) {
  std::set<std::pair<std::string, long>> result;
  for (const auto& record : records) {
    result.insert({record["label"].get<std::string>(), record["trial"].get<long>()});
  }
  return result;
}

TEST(RunCommand, RecordsEveryTrialWithItsConfigurationAndOutcome) {
  ScratchDirectory scratch;
  const auto run = shell(btit("run '" + kTiny + "' --out '" + (scratch / "out") + "' --jobs 2"));
  ASSERT_EQ(run.status, 0) << run.err;
  const auto records = testing::trialRecords(scratch / "out");
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(keys(records).size(), 4u);
  for (const auto& record : records) {
    EXPECT_EQ(record["status"], "solved") << record.dump();
    EXPECT_EQ(record["seed"].get<std::uint32_t>(),
              deriveSeed(7, record["label"].get<std::string>(), record["trial"].get<long>()));
    EXPECT_TRUE(record["parameters"].contains("rewire_factor")) << "every declared parameter";
    EXPECT_EQ(record["parameters"]["use_k_nearest"], "0");
    EXPECT_EQ(record["adapter"]["states_per_edge"], 200);
    EXPECT_FALSE(record["improvements"].empty());
    EXPECT_EQ(record["first_solution"], record["improvements"][0]);
    EXPECT_EQ(record["final_cost"], record["improvements"].back()["cost"]);
    EXPECT_GT(record["counters"]["steering_calls"].get<long>(), 0);
    EXPECT_TRUE(record["progress"].contains("best cost"));
    EXPECT_GT(record["peak_memory_kib"].get<long>(), 1000);
    EXPECT_GE(record["wall_time"].get<double>(), record["planning_time"].get<double>());
    // A hang guard, not a timing assertion: two trials share two cores with the rest of a
    // parallel ctest run, so a child can be preempted past the limit (a CI run measured 0.37 s).
    // How closely planners keep the limit is measured by the runner's overrun count instead.
    EXPECT_LE(record["planning_time"].get<double>(), 0.2 + 1.0);
  }
  const json descriptor = json::parse(testing::readText(scratch / "out/descriptor.json"));
  EXPECT_EQ(descriptor["trials"], 2);
  EXPECT_NE(testing::readText(scratch / "out/version.json").find("git_describe"),
            std::string::npos);
}

TEST(RunCommand, ResumeSkipsFinishedTrialsAndNeverDuplicates) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  ASSERT_EQ(shell(btit("run '" + kTiny + "' --out '" + out + "' --jobs 2")).status, 0);
  const std::string first = testing::readText(out + "/trials.jsonl");
  // Nothing left to do: the file stays byte for byte (and --jobs is not part of the experiment).
  const auto again = shell(btit("run '" + kTiny + "' --out '" + out + "' --jobs 1"));
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("ran 0 trials"), std::string::npos) << again.err;
  EXPECT_EQ(testing::readText(out + "/trials.jsonl"), first);
  // Drop the last record, leave a torn line: resume redoes exactly that trial.
  const std::size_t cut = first.rfind('\n', first.size() - 2) + 1;
  testing::writeText(out + "/trials.jsonl", first.substr(0, cut) + "{\"label\":\"AB");
  const auto resumed = shell(btit("run '" + kTiny + "' --out '" + out + "' --jobs 2"));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("ran 1 trials"), std::string::npos) << resumed.err;
  const auto records = testing::trialRecords(out);
  EXPECT_EQ(records.size(), 4u);
  EXPECT_EQ(keys(records).size(), 4u);
}

TEST(RunCommand, OverridesAreRecordedAndADifferentExperimentIsRefused) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  ASSERT_EQ(shell(btit("run '" + kTiny + "' --out '" + out + "' --trials 1 --time 0.1")).status, 0);
  const json descriptor = json::parse(testing::readText(out + "/descriptor.json"));
  EXPECT_EQ(descriptor["trials"], 1);
  EXPECT_EQ(descriptor["time"], 0.1);
  EXPECT_EQ(testing::trialRecords(out).size(), 2u);
  const std::string before = testing::readText(out + "/trials.jsonl");
  const std::string descriptorBefore = testing::readText(out + "/descriptor.json");
  const auto refused = shell(btit("run '" + kTiny + "' --out '" + out + "' --trials 2 --time 0.2"));
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("descriptor.json"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("different experiment"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("/time"), std::string::npos) << refused.err;
  EXPECT_EQ(testing::readText(out + "/trials.jsonl"), before);
  EXPECT_EQ(testing::readText(out + "/descriptor.json"), descriptorBefore);
  // More trials of the same experiment grow it: the first trials stay as they were.
  const auto grown = shell(btit("run '" + kTiny + "' --out '" + out + "' --trials 2 --time 0.1"));
  EXPECT_EQ(grown.status, 0) << grown.err;
  EXPECT_EQ(testing::readText(out + "/trials.jsonl").substr(0, before.size()), before);
  EXPECT_EQ(testing::trialRecords(out).size(), 4u);
  EXPECT_EQ(json::parse(testing::readText(out + "/descriptor.json"))["trials"], 2);
}

TEST(RunCommand, BadInputExitsTwoNamingTheProblem) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  struct Case {
    std::string args;
    std::string says;
  };
  // Named first: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  const std::string badKey = testing::dataFile("bad_key.json");
  const std::string badParameter = testing::dataFile("bad_parameter.json");
  const std::string missing = scratch / "missing.json";
  const std::vector<Case> cases = {
      {"'" + badKey + "' --out '" + out + "'", "trails: unknown key"},
      {"'" + badParameter + "' --out '" + out + "'", "samples_per_bach"},
      {"'" + kTiny + "' --out '" + out + "' --shard 3/2", "--shard"},
      {"'" + kTiny + "' --out '" + out + "' --shard 0/0", "--shard"},
      {"'" + kTiny + "' --out '" + out + "' --shard 1/0", "--shard"},
      {"'" + kTiny + "' --out '" + out + "' --shard abc", "'abc'"},
      {"'" + kTiny + "' --out '" + out + "' --trials 0", "--trials"},
      {"'" + kTiny + "' --out '" + out + "' --time 0", "--time"},
      {"'" + kTiny + "' --out '" + out + "' --time -1", "--time"},
      {"'" + kTiny + "' --out '" + out + "' --jobs 0", "--jobs"},
      {"'" + kTiny + "'", "--out: required"},
      {"'" + missing + "' --out '" + out + "'", "missing.json"},
  };
  for (const auto& [args, says] : cases) {
    const auto run = shell(btit("run " + args));
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_NE(run.err.find(says), std::string::npos) << args << "\n" << run.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << "refused runs create nothing";
}

TEST(ValidateCommand, PrintsTheResolvedDescriptorOrExitsTwo) {
  const auto good = shell(btit("validate '" + kTiny + "'"));
  ASSERT_EQ(good.status, 0) << good.err;
  const json resolved = json::parse(good.out);
  EXPECT_EQ(resolved["planners"][0]["parameters"]["use_k_nearest"], 0);
  EXPECT_EQ(resolved["planners"][1]["adapter"]["states_per_edge"], 200);
  const auto bad = shell(btit("validate '" + testing::dataFile("bad_parameter.json") + "'"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad_parameter.json: planners[0] (label 'BIT*')"), std::string::npos)
      << bad.err;
  EXPECT_NE(bad.err.find("samples_per_bach"), std::string::npos) << bad.err;
}

TEST(RunCommand, CrashedAndOverrunningTrialsAreRecordedAndTheRunGoesOn) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const auto run = shell("BTIT_RUNNER_FAULT='abort:BIT*:0,hang:ABIT*:0' " +
                         btit("run '" + kTiny + "' --out '" + out + "' --jobs 2"));
  ASSERT_EQ(run.status, 0) << run.err;
  const auto records = testing::trialRecords(out);
  ASSERT_EQ(records.size(), 4u);
  for (const auto& record : records) {
    const long trial = record["trial"];
    const std::string label = record["label"];
    if (trial == 1) {
      EXPECT_EQ(record["status"], "solved") << record.dump();
    } else if (label == "BIT*") {
      EXPECT_EQ(record["status"], "crashed") << record.dump();
      EXPECT_EQ(record["exit"]["signal"], SIGABRT);
      EXPECT_TRUE(record["parameters"].is_object()) << "known from the start event";
    } else {
      EXPECT_EQ(record["status"], "overran") << record.dump();
      EXPECT_GE(record["wall_time"].get<double>(), 0.2 + 1.0);
      EXPECT_LT(record["wall_time"].get<double>(), 0.2 + 3.0);
    }
  }
}

TEST(RunCommand, KillNineLeavesOnlyWholeLinesAndResumeCompletes) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const std::string binary = BTIT_BINARY;
  std::vector<std::string> words = {binary, "run",      kTiny, "--out",      out,    "--jobs",
                                    "2",    "--trials", "4",   "--progress", "lines"};
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // About half of the 8 trials of 0.2 s on 2 jobs.
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string text = testing::readText(out + "/trials.jsonl");
  EXPECT_TRUE(text.empty() || text.back() == '\n');
  const auto partial = testing::trialRecords(out);
  EXPECT_LT(partial.size(), 8u);
  const auto resumed = shell(btit("run '" + kTiny + "' --out '" + out + "' --trials 4"));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const auto records = testing::trialRecords(out);
  EXPECT_EQ(records.size(), 8u);
  EXPECT_EQ(keys(records).size(), 8u);
}

TEST(RunCommand, DrawsAProgressBarInPlaceOnATerminal) {
  ScratchDirectory scratch;
  // script(1) gives the run a pseudo-terminal, as an interactive shell would.
  const auto run = shell("script -qec \"" +
                         btit("run '" + kTiny + "' --out '" + (scratch / "out") + "' --jobs 2") +
                         "\" /dev/null");
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("\r["), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("4/4 trials"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("remaining ~"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\033[K"), std::string::npos) << "the line is cleared, not scrolled";
  const auto plain = shell(btit("run '" + kTiny + "' --out '" + (scratch / "plain") + "'"));
  EXPECT_EQ(plain.err.find('\r'), std::string::npos) << "plain lines when not a terminal";
  EXPECT_NE(plain.err.find("[4/4] "), std::string::npos) << plain.err;
}

TEST(RunCommand, InterruptRecordsNoUnfinishedTrialAndResumes) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  // The interrupt goes out once the first trial is recorded, so the runner's handler is in
  // place (a background job of sh starts with SIGINT ignored) however slow its start-up, e.g.
  // under the sanitizers; a fixed delay raced with it. 7 trials are then still to come.
  const auto run = shell(btit("run '" + kTiny + "' --out '" + out +
                              "' --trials 4 --jobs 2 & pid=$!; i=0; while [ ! -s '" + out +
                              "/trials.jsonl' ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); "
                              "done; kill -INT $pid; wait $pid"));
  EXPECT_EQ(run.status, 130) << run.err;
  EXPECT_NE(run.err.find("interrupted"), std::string::npos) << run.err;
  const auto partial = testing::trialRecords(out);
  EXPECT_LT(partial.size(), 8u);
  for (const auto& record : partial) EXPECT_EQ(record["status"], "solved") << record.dump();
  ASSERT_EQ(shell(btit("run '" + kTiny + "' --out '" + out + "' --trials 4")).status, 0);
  EXPECT_EQ(keys(testing::trialRecords(out)).size(), 8u);
}

TEST(RunCommand, ATrialEndedBySigtermStopsTheRunAndIsNotRecorded) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  // Trial 0 of BIT* (the first) hangs after its start; its 2 s budget leaves 3 s to signal it
  // alone, as Slurm's scancel may reach a trial before the runner. machine.json is written
  // once the descriptor is checked, so the runner's one child is then that trial.
  const auto run = shell("BTIT_RUNNER_FAULT='hang:BIT*:0' " +
                         btit("run '" + kTiny + "' --out '" + out +
                              "' --time 2 --jobs 1 --progress lines & pid=$!; i=0; "
                              "while [ -z \"$(pgrep -P $pid)\" ] || [ ! -s '" +
                              out +
                              "/machine.json' ]; do [ $i -lt 1200 ] || break; sleep 0.02; "
                              "i=$((i+1)); done; kill -TERM $(pgrep -P $pid); wait $pid"));
  EXPECT_EQ(run.status, 130) << run.err;
  EXPECT_NE(run.err.find("interrupted"), std::string::npos) << run.err;
  EXPECT_TRUE(testing::trialRecords(out).empty()) << testing::readText(out + "/trials.jsonl");
}

}  // namespace
}  // namespace btit::runner
