// A fixed-seed `btit plan` under a batch limit is a function of its arguments: these plans must
// give the solution files committed in tests/experiments/data/pinned/, written by the btit of
// commit 0ac60a4 (before issue 15's refactoring) with the same arguments and --out. A change
// that alters any decision of a planner (a sample, an edge, a check, the order of expansions)
// changes the cost, the waypoints or the counters and fails here. The files leave out what the
// clock measured (planning_time, the improvements' times) and the re-steered trajectory (a
// function of the waypoints, 2,600 states; scripts/same_plans.sh compares it between two
// binaries). To pin a new plan: run it with --out, drop those fields, commit the file. A
// parameter added later goes into the files with its default (BTIT*'s `radius`: prm-star); a
// default changed later is given with its old value (the batch size of 100, since btit's
// default became the paper's 200, issue 28); a field added later is copied from a run (issue
// 27's `system_definition` and `state_bounds`).
// The two BTIT* files' steering counters were updated once since, with no decision changed:
// BTIT*'s arc costs stopped going through the graph's edge records (RandomGeometricGraph::
// edgeCost), so an edge costed by two arc lists asks the steering model twice (its cache
// answers most: steering_calls +0.1% and +43%, steering_solves +0.02% and +2.7%); the cost,
// the waypoints, the improvements and every check counter stayed equal.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "CliTestUtil.h"

namespace btit::testing {
namespace {

using nlohmann::json;

json readJson(const std::string& path) {
  std::ifstream file(path);
  return json::parse(file);
}

// The solution file without what the clock measured and without the trajectory.
json computed(json solution) {
  solution.erase("planning_time");
  solution.erase("trajectory");
  for (json& improvement : solution.at("improvements")) improvement.erase("t");
  return solution;
}

struct PinnedPlan {
  const char* name;  // the reference file tests/experiments/data/pinned/NAME.json
  const char* args;  // after `btit plan`
};

class Pinned : public ::testing::TestWithParam<PinnedPlan> {};

TEST_P(Pinned, PlanGivesTheCommittedSolutionFile) {
  const PinnedPlan& plan = GetParam();
  ScratchDirectory scratch;
  const std::string out = scratch.path() + "/solution.json";
  const CommandResult result =
      runBtit(std::string("plan ") + plan.args + " --time 60 --out '" + out + "'");
  ASSERT_EQ(result.status, 0) << result.err;
  const json got = computed(readJson(out));
  const json want = readJson(std::string(BTIT_SOURCE_DIR) + "/tests/experiments/data/pinned/" +
                             plan.name + ".json");
  // Not vacuous: a solution through several waypoints.
  ASSERT_GE(want.at("waypoints").size(), 3u);
  ASSERT_GE(want.at("improvements").size(), 1u);
  for (const auto& [field, value] : want.items()) {
    EXPECT_EQ(got.value(field, json()), value) << plan.name << ": " << field;
  }
  EXPECT_EQ(got.size(), want.size()) << plan.name << ": fields added or missing";
}

INSTANTIATE_TEST_SUITE_P(
    BatchLimited, Pinned,
    ::testing::Values(
        PinnedPlan{"lab_dir_btitstar",
                   "environments/worlds/lab_dir.problem.json --planner btitstar --seed 7 "
                   "--set max_batches=10 --set samples_per_batch=100"},
        PinnedPlan{"lab_dir_btitstar_lazy",
                   "environments/worlds/lab_dir.problem.json --planner btitstar --seed 7 "
                   "--set max_batches=10 --set samples_per_batch=100 "
                   "--set edge_evaluation=lazy --set tree_reuse=restart "
                   "--set connection=k-nearest --set termination=mm"},
        // The README's first figure (analysis/figures/lab_dir_btitstar.png) is this plan drawn
        // by analysis/render.py: the README gives exactly these arguments.
        PinnedPlan{"readme_lab_dir_btitstar",
                   "environments/worlds/lab_dir.problem.json --planner btitstar --seed 7 "
                   "--set max_batches=25"},
        PinnedPlan{"lab_dir_eitstar",
                   "environments/worlds/lab_dir.problem.json --planner eitstar --seed 7 "
                   "--set max_batches=10 --set batch_size=100"}),
    [](const ::testing::TestParamInfo<PinnedPlan>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace btit::testing
