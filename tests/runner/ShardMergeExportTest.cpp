// Shards run by GNU parallel and merged equal an unsharded run; merge refuses what does not
// belong together; export-ompl goes through OMPL's own ompl_benchmark_statistics.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "RunnerTestSupport.h"

namespace btit::runner {
namespace {

using nlohmann::json;
using testing::btit;
using testing::ScratchDirectory;
using testing::shell;

const std::string kTiny = testing::dataFile("tiny.json");

// What identifies a trial and its configuration, independent of how it was scheduled.
std::set<std::tuple<std::string, long, long, std::uint32_t, std::string>> trialSet(
    const std::vector<json>& records) {
  std::set<std::tuple<std::string, long, long, std::uint32_t, std::string>> set;
  for (const auto& record : records) {
    set.insert({record["label"].get<std::string>(), record["trial"].get<long>(),
                record["ordinal"].get<long>(), record["seed"].get<std::uint32_t>(),
                record["parameters"].dump()});
  }
  return set;
}

TEST(Shards, GnuParallelShardsMergeIntoTheUnshardedTrialSet) {
  ScratchDirectory scratch;
  const std::string whole = scratch / "whole";
  ASSERT_EQ(shell(btit("run '" + kTiny + "' --out '" + whole + "' --trials 3 --jobs 2")).status, 0);
  const auto sharded = shell("parallel --will-cite --halt now,fail=1 -j 2 " +
                             btit("run '" + kTiny + "' --out '" + (scratch / "shard-{}") +
                                  "' --trials 3 --jobs 1 --shard {}/2") +
                             " ::: 1 2");
  ASSERT_EQ(sharded.status, 0) << sharded.err;
  const auto first = testing::trialRecords(scratch / "shard-1");
  const auto second = testing::trialRecords(scratch / "shard-2");
  EXPECT_EQ(first.size(), 3u);
  EXPECT_EQ(second.size(), 3u);
  for (const auto& record : first) EXPECT_EQ(record["ordinal"].get<long>() % 2, 0);
  const auto merged = shell(btit("merge '" + (scratch / "shard-1") + "' '" + (scratch / "shard-2") +
                                 "' --out '" + (scratch / "merged") + "'"));
  ASSERT_EQ(merged.status, 0) << merged.err;
  const auto records = testing::trialRecords(scratch / "merged");
  EXPECT_EQ(trialSet(records), trialSet(testing::trialRecords(whole)));
  for (std::size_t k = 0; k < records.size(); ++k) {
    EXPECT_EQ(records[k]["ordinal"], static_cast<long>(k)) << "merged in ordinal order";
  }
  // Same seed, same trial: the first solution (found long before the time limit, so by the
  // same iterations) is the same whichever process and shard ran it.
  std::map<std::pair<std::string, long>, json> firstCosts;
  for (const auto& record : testing::trialRecords(whole)) {
    firstCosts[{record["label"].get<std::string>(), record["trial"].get<long>()}] =
        record["first_solution"]["cost"];
  }
  for (const auto& record : records) {
    EXPECT_EQ(record["first_solution"]["cost"],
              (firstCosts[{record["label"].get<std::string>(), record["trial"].get<long>()}]));
  }
  EXPECT_EQ(json::parse(testing::readText(scratch / "merged/descriptor.json")),
            json::parse(testing::readText(whole + "/descriptor.json")));
}

TEST(Merge, RefusesDuplicatedTrialsAndDifferentExperiments) {
  ScratchDirectory scratch;
  const std::string a = scratch / "a";
  const std::string b = scratch / "b";
  ASSERT_EQ(shell(btit("run '" + kTiny + "' --out '" + a + "' --trials 1 --time 0.1")).status, 0);
  ASSERT_EQ(shell(btit("run '" + kTiny + "' --out '" + b + "' --trials 1 --time 0.15")).status, 0);
  const auto duplicated =
      shell(btit("merge '" + a + "' '" + a + "' --out '" + (scratch / "m1") + "'"));
  EXPECT_EQ(duplicated.status, 2);
  EXPECT_NE(duplicated.err.find("is given twice"), std::string::npos) << duplicated.err;
  const auto different =
      shell(btit("merge '" + a + "' '" + b + "' --out '" + (scratch / "m2") + "'"));
  EXPECT_EQ(different.status, 2);
  EXPECT_NE(different.err.find("different experiment"), std::string::npos) << different.err;
  EXPECT_NE(different.err.find("/time"), std::string::npos) << different.err;
  const auto notEmpty = shell(btit("merge '" + a + "' --out '" + b + "'"));
  EXPECT_EQ(notEmpty.status, 2);
  EXPECT_FALSE(std::filesystem::exists(scratch / "m1"));
  EXPECT_FALSE(std::filesystem::exists(scratch / "m2"));
}

TEST(ExportOmpl, OmplBenchmarkStatisticsReadsTheLogIntoADatabase) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  ASSERT_EQ(shell(btit("run '" + kTiny + "' --out '" + out + "' --jobs 2")).status, 0);
  const std::string log = scratch / "results.log";
  const std::string db = scratch / "results.db";
  const auto exported = shell(btit("export-ompl '" + out + "' -o '" + log + "'"));
  ASSERT_EQ(exported.status, 0) << exported.err;
  const auto statistics =
      shell("cd '" + scratch.path() + "' && /usr/bin/ompl_benchmark_statistics '" + log + "' -d '" +
            db + "'");
  ASSERT_EQ(statistics.status, 0) << statistics.out << statistics.err;
  const auto query = [&](const std::string& sql) {
    const auto result = shell("sqlite3 '" + db + "' \"" + sql + "\"");
    EXPECT_EQ(result.status, 0) << sql << ": " << result.err;
    return result.out.substr(0, result.out.find_last_not_of('\n') + 1);
  };
  EXPECT_EQ(query("SELECT count(*) FROM runs"), "4");
  EXPECT_EQ(query("SELECT count(*) FROM plannerConfigs"), "2");
  EXPECT_EQ(
      query("SELECT group_concat(name, ',') FROM (SELECT name FROM plannerConfigs ORDER BY id)"),
      "BIT*,ABIT*");
  // 0.2 s at cost_resolution 0.05: four grid points per run.
  EXPECT_EQ(query("SELECT count(*) FROM progress"), "16");
  // Which runs are solved is what the trial records say (a 0.2 s budget on a loaded machine may
  // leave one unsolved): the database must agree with the records, run for run.
  long solved = 0;
  for (const auto& record : testing::trialRecords(out)) {
    if (record.contains("first_solution") && !record["first_solution"].is_null()) ++solved;
  }
  ASSERT_GE(solved, 1) << "no run solved: the solved rows below would not be exercised";
  const std::string solvedText = std::to_string(solved);
  EXPECT_EQ(query("SELECT count(*) FROM runs WHERE solved = 1 AND best_cost > 0"), solvedText);
  EXPECT_EQ(query("SELECT count(*) FROM runs WHERE solved = 0"), std::to_string(4 - solved));
  EXPECT_EQ(query("SELECT count(*) FROM progress WHERE time = 0.2 AND best_cost IS NOT NULL"),
            solvedText);
  EXPECT_EQ(query("SELECT DISTINCT timelimit FROM experiments"), "0.2");
  // Final grid cost equals the run's final cost.
  EXPECT_EQ(query("SELECT count(*) FROM runs r JOIN progress p ON p.runid = r.id WHERE p.time = "
                  "0.2 AND abs(p.best_cost - r.best_cost) < 1e-9"),
            solvedText);
}

}  // namespace
}  // namespace btit::runner
