// Under a batch limit a trial is a function of its descriptor and seed: the same records come
// out of repeated runs, of different --jobs and of shards merged (every registered planner with
// such a limit: BTIT* and EIT*, max_batches).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>

#include "RunnerTestSupport.h"

namespace btit::runner {
namespace {

using nlohmann::json;
using testing::btit;
using testing::ScratchDirectory;
using testing::shell;

const std::string kBatchLimited = testing::dataFile("batch_limited.json");

// What a trial computed, without what the clock measured.
json computed(const json& record) {
  json progress = record["progress"];
  progress.erase("termination seconds");
  json costs = json::array();
  for (const auto& improvement : record["improvements"]) costs.push_back(improvement["cost"]);
  return {{"status", record["status"]},
          {"seed", record["seed"]},
          {"parameters", record["parameters"]},
          {"first_solution_cost", record["first_solution"].value("cost", json())},
          {"final_cost", record["final_cost"]},
          {"improvement_costs", costs},
          {"counters", record["counters"]},
          {"progress", progress}};
}

std::map<std::pair<std::string, long>, json> byTrial(const std::vector<json>& records) {
  std::map<std::pair<std::string, long>, json> trials;
  for (const auto& record : records) {
    trials[{record["label"].get<std::string>(), record["trial"].get<long>()}] = computed(record);
  }
  return trials;
}

TEST(Determinism, BatchLimitedTrialsRepeatAcrossRunsJobsAndShards) {
  const ScratchDirectory scratch;
  const auto run = [&](const std::string& out, const std::string& options) {
    const auto result =
        shell(btit("run '" + kBatchLimited + "' --out '" + (scratch / out) + "' " + options));
    EXPECT_EQ(result.status, 0) << out << ": " << result.err;
    return byTrial(testing::trialRecords(scratch / out));
  };
  const auto reference = run("one", "--jobs 1");
  ASSERT_EQ(reference.size(), 9u);
  // Not vacuous: every trial solved and stopped at its batch limit, long before the clock.
  std::size_t improving = 0;
  for (const auto& [trial, record] : reference) {
    EXPECT_EQ(record["status"], "solved") << trial.first << " " << trial.second;
    EXPECT_EQ(record["progress"]["batches"], 4) << trial.first << " " << trial.second;
    improving += record["improvement_costs"].size() >= 2 ? 1 : 0;
  }
  EXPECT_GE(improving, 3u) << "too few trials improve their solution to compare anything";
  for (const auto& record : testing::trialRecords(scratch / "one")) {
    EXPECT_LT(record["planning_time"].get<double>(), 30.0) << "stopped by the clock";
  }

  EXPECT_EQ(run("again", "--jobs 1"), reference) << "a repeated run";
  EXPECT_EQ(run("two", "--jobs 2"), reference) << "--jobs 2";
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    run(std::string("shard") + shard[0], std::string("--jobs 2 --shard ") + shard);
  }
  const auto merged =
      shell(btit("merge '" + (scratch / "shard1") + "' '" + (scratch / "shard2") + "' '" +
                 (scratch / "shard3") + "' --out '" + (scratch / "merged") + "'"));
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_EQ(byTrial(testing::trialRecords(scratch / "merged")), reference) << "shards merged";
}

}  // namespace
}  // namespace btit::runner
