// `btit plan` exits without destroying the planner once its output is written (issue 13 item
// 6): nothing written may be lost on that path, and --teardown must give the same output.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "CliTestUtil.h"

namespace btit::testing {
namespace {

nlohmann::json readJson(const std::string& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

TEST(PlanCommand, ExitWithoutTeardownLosesNoOutputAndEqualsTheTeardownRun) {
  ScratchDirectory scratch;
  // A batch limit far inside the time limit: both runs make the same decisions.
  const std::string plan =
      "plan tests/algorithms/data/wall_gap_di_detour.problem.json --planner btitstar --time 30 "
      "--seed 5 --set max_batches=4 --set samples_per_batch=50 ";
  const std::string fast = scratch.path() + "/fast.json";
  const std::string slow = scratch.path() + "/slow.json";
  const CommandResult a = runBtit(plan + "--out '" + fast + "'");
  const CommandResult b = runBtit(plan + "--out '" + slow + "' --teardown");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  // The last line of stdout comes after the file is closed: it is there only if stdout was
  // flushed before the exit that skips the destructors (and the stdio buffers).
  EXPECT_NE(a.out.find("wrote " + fast + "\n"), std::string::npos) << a.out;
  EXPECT_NE(b.out.find("wrote " + slow + "\n"), std::string::npos) << b.out;
  const nlohmann::json x = readJson(fast);
  const nlohmann::json y = readJson(slow);
  EXPECT_EQ(x.at("cost"), y.at("cost"));
  ASSERT_FALSE(x.at("waypoints").empty());
  EXPECT_EQ(x.at("waypoints"), y.at("waypoints"));
  EXPECT_EQ(x.at("counters"), y.at("counters"));
}

}  // namespace
}  // namespace btit::testing
