// `btit world`: the same arguments write the same bytes, the files load as a problem, bad
// arguments are refused by name with exit status 2 and nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/experiments/CliTestUtil.h"

namespace btit::testing {
namespace {

using nlohmann::json;

TEST(WorldCommand, WritesTheSameWorldAndProblemEveryTime) {
  ScratchDirectory scratch;
  const std::string first = scratch / "a.json";
  const std::string second = scratch / "b.json";
  for (const std::string& out : {first, second}) {
    const auto made = runBtit("world --family doors --parameter 0.8 --seed 3 -o '" + out + "'");
    ASSERT_EQ(made.status, 0) << made.err;
    const json line = json::parse(made.out);
    EXPECT_EQ(line["family"], "doors");
    EXPECT_EQ(line["parameter"], 0.8);
    EXPECT_EQ(line["seed"], 3);
    EXPECT_EQ(line["dimension"], 2);
    EXPECT_EQ(line["discarded"], 0);
    EXPECT_EQ(line["world"], out);
  }
  EXPECT_EQ(readText(first), readText(second));
  const json problem = json::parse(readText(scratch / "a.problem.json"));
  EXPECT_EQ(problem["system"], "double_integrator_2d");
  EXPECT_EQ(problem["world"], "a.json");
  EXPECT_EQ(problem["start"].size(), 4u);
  // The problem plans: a short plan on it either solves or reports no solution (exit 0 or 1),
  // never a bad input.
  const auto plan =
      runBtit("plan '" + (scratch / "a.problem.json") + "' --planner btitstar --time 0.2 --seed 1");
  EXPECT_TRUE(plan.status == 0 || plan.status == 1) << plan.err;
}

TEST(WorldCommand, ThreeDimensionalWorldsGetTheQuadrotor) {
  ScratchDirectory scratch;
  const auto made = runBtit("world --family passages --parameter 1.2 --seed 1 --dimension 3 -o '" +
                            (scratch / "q.json") + "'");
  ASSERT_EQ(made.status, 0) << made.err;
  const json problem = json::parse(readText(scratch / "q.problem.json"));
  EXPECT_EQ(problem["system"], "linearized_quadrotor");
  EXPECT_EQ(problem["goal"].size(), 10u);
  EXPECT_EQ(json::parse(readText(scratch / "q.json"))["dimension"], 3);
}

TEST(WorldCommand, ListsTheFamilies) {
  const auto listed = runBtit("world --list");
  ASSERT_EQ(listed.status, 0);
  for (const char* family : {"doors:", "clutter:", "passages:"}) {
    EXPECT_NE(listed.out.find(family), std::string::npos) << listed.out;
  }
}

TEST(WorldCommand, BadArgumentsAreRefusedByNameAndWriteNothing) {
  ScratchDirectory scratch;
  const std::string out = scratch / "w.json";
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"--parameter 1 --seed 1 -o '" + out + "'", "--family: required"},
      {"--family maze --parameter 1 --seed 1 -o '" + out + "'", "--family: unknown family 'maze'"},
      {"--family doors --seed 1 -o '" + out + "'", "--parameter: required"},
      {"--family doors --parameter 1 -o '" + out + "'", "--seed: required"},
      {"--family doors --parameter 1 --seed 1", "-o: required"},
      {"--family doors --parameter wide --seed 1 -o '" + out + "'", "--parameter"},
      {"--family doors --parameter 3 --seed 1 -o '" + out + "'",
       "--parameter: doors in 2D takes a door width (m) in [0.4, 2], got 3"},
      {"--family doors --parameter 0.4 --seed 1 -o '" + out + "'", "100 draws"},
      {"--family doors --parameter 1 --seed -2 -o '" + out + "'", "--seed"},
      {"--family doors --parameter 1 --seed 4294967296 -o '" + out + "'", "--seed"},
      {"--family doors --parameter 1 --seed 1 --dimension 4 -o '" + out + "'", "--dimension"},
      {"--family doors --parameter 1 --seed 1 --system linearized_quadrotor -o '" + out + "'",
       "--system: linearized_quadrotor moves in 3D, the world is 2D"},
      {"--family doors --parameter 1 --seed 1 --system unicycle -o '" + out + "'", "--system"},
      {"--family doors --parameter 1 --seed 1 -o '" + (scratch / "no/such/w.json") + "'",
       "its directory does not exist"},
      {"--family doors --parameter 1 --seed 1 --colour red -o '" + out + "'",
       "unknown option '--colour'"},
  };
  for (const auto& c : cases) {
    const auto result = runBtit("world " + c.args);
    EXPECT_EQ(result.status, 2) << c.args << "\n" << result.err;
    EXPECT_NE(result.err.find(c.message), std::string::npos) << c.args << "\n" << result.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace btit::testing
