// Systems from problem files through the command line: `btit plan` solves every example of
// environments/systems (batch-limited, fixed seed) and worldcheck.py accepts the solution
// file; `btit steer` answers for any system (--system FILE, --problem FILE) with costs that a
// brute-force reference confirms; `btit list systems` and its JSON, which the Python
// tools read as dynamics/builtin_systems.json, come from the one table of models.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "CliTestUtil.h"
#include "algorithms/Problem.h"
#include "algorithms/SystemJson.h"
#include "dynamics/Steering.h"
#include "tests/dynamics/SteeringTestUtil.h"

namespace btit::testing {
namespace {

using nlohmann::json;

std::vector<std::string> examples() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(BTIT_SOURCE_DIR) +
                                                               "/environments/systems")) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = ".problem.json";
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      names.push_back(name.substr(0, name.size() - suffix.size()));
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string problemPath(const std::string& name) {
  return "environments/systems/" + name + ".problem.json";
}

std::string csv(const Eigen::VectorXd& x) {
  std::ostringstream out;
  out.precision(17);
  for (Eigen::Index i = 0; i < x.size(); ++i) out << (i ? "," : "") << x(i);
  return out.str();
}

class ExampleProblem : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleProblem, PlanSolvesItAndWorldcheckAcceptsTheSolutionFile) {
  ScratchDirectory scratch;
  const std::string out = scratch.path() + "/solution.json";
  const CommandResult plan = runBtit("plan " + problemPath(GetParam()) +
                                     " --planner btitstar --seed 3 --set max_batches=30 --time 120"
                                     " --out '" +
                                     out + "'");
  ASSERT_EQ(plan.status, 0) << plan.out << plan.err;
  std::ifstream file(out);
  const json solution = json::parse(file);
  const algorithms::Problem problem =
      algorithms::loadProblem(std::string(BTIT_SOURCE_DIR) + "/" + problemPath(GetParam()));
  EXPECT_EQ(solution.at("system"), problem.system.name);
  EXPECT_EQ(solution.at("system_definition"), algorithms::systemToJson(problem.system));
  EXPECT_EQ(solution.at("state_bounds").at("upper").get<std::vector<double>>(),
            std::vector<double>(problem.system.upper.data(),
                                problem.system.upper.data() + problem.system.upper.size()));
  EXPECT_GE(solution.at("waypoints").size(), 2u);
  const CommandResult check = shell(std::string("cd '") + BTIT_SOURCE_DIR +
                                    "' && /usr/bin/python3 analysis/worldcheck.py " +
                                    problemPath(GetParam()) + " --solution '" + out + "'");
  EXPECT_EQ(check.status, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("OK"), std::string::npos) << check.out;
}

TEST_P(ExampleProblem, SteerCostsMatchABruteForceReference) {
  const algorithms::Problem problem =
      algorithms::loadProblem(std::string(BTIT_SOURCE_DIR) + "/" + problemPath(GetParam()));
  const TextbookCost textbook(problem.system);
  std::mt19937_64 rng(71);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd x0 = randomState(problem.system, rng);
    const Eigen::VectorXd x1 = randomState(problem.system, rng);
    const CommandResult run = runBtit("steer --problem " + problemPath(GetParam()) + " --from " +
                                      csv(x0) + " --to " + csv(x1));
    ASSERT_EQ(run.status, 0) << run.err;
    const json answer = json::parse(run.out);
    const double cost = answer.at("cost").get<double>();
    const auto reference = bruteForceOptimum(textbook, x0, x1, 1e-3, cost);
    EXPECT_NEAR(cost, reference.cost, 1e-6 * reference.cost)
        << "pair " << trial << ": tau " << answer.at("tau") << ", reference tau " << reference.tau;
    EXPECT_LE(cost, reference.cost * (1 + 1e-9)) << "pair " << trial;
  }
  // Without --from and --to: the problem's start to its goal.
  const CommandResult direct = runBtit("steer --problem " + problemPath(GetParam()));
  ASSERT_EQ(direct.status, 0) << direct.err;
  const auto expected = dynamics::Steering(problem.system).solve(problem.start, problem.goal);
  EXPECT_EQ(json::parse(direct.out).at("cost").get<double>(), expected.cost);
}

INSTANTIATE_TEST_SUITE_P(EnvironmentsSystems, ExampleProblem, ::testing::ValuesIn(examples()));

TEST(SystemsCommand, SteerTakesASystemFile) {
  const CommandResult run = runBtit(
      "steer --system environments/systems/triple_integrator_2d.system.json --from "
      "1,1,0,0,0,0 --to 9,5,0,0,0,0 --at 2");
  ASSERT_EQ(run.status, 0) << run.err;
  const json answer = json::parse(run.out);
  EXPECT_EQ(answer.at("state").size(), 6u);
  EXPECT_EQ(answer.at("control").size(), 2u);
  const auto system = algorithms::loadSystemFile(
      std::string(BTIT_SOURCE_DIR) + "/environments/systems/triple_integrator_2d.system.json");
  Eigen::VectorXd x0(6), x1(6);
  x0 << 1, 1, 0, 0, 0, 0;
  x1 << 9, 5, 0, 0, 0, 0;
  EXPECT_EQ(answer.at("cost").get<double>(), dynamics::Steering(system).solve(x0, x1).cost);
}

TEST(SystemsCommand, SteerRefusalsNameTheOption) {
  for (const auto& [args, needle] : std::vector<std::pair<std::string, std::string>>{
           {"steer --from 0,0,0,0 --to 1,0,0,0", "--system or --problem: required"},
           {"steer --system double_integrator_2d --problem environments/systems/"
            "drag_2d.problem.json",
            "give one of them"},
           {"steer --system nope.json --from 0 --to 1", "--system: system: system file"},
           {"steer --system tests/algorithms/data/good.problem.json --from 0 --to 1",
            "unknown key"},
           {"steer --problem environments/systems/drag_2d.problem.json --from 1,2", "--from"}}) {
    const CommandResult run = runBtit(args);
    EXPECT_EQ(run.status, 2) << args << "\n" << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\n" << run.err;
  }
}

TEST(SystemsCommand, ListSystemsComesFromTheTableAndItsJsonIsTheCommittedFile) {
  const CommandResult text = runBtit("list systems");
  ASSERT_EQ(text.status, 0) << text.err;
  for (const auto& entry : dynamics::systems().entries()) {
    const auto line = text.out.find("  " + std::string(entry.name) + " ");
    ASSERT_NE(line, std::string::npos) << entry.name << " not listed:\n" << text.out;
    const std::string rest = text.out.substr(line, text.out.find('\n', line) - line);
    EXPECT_NE(rest.find(entry.summary), std::string::npos) << rest;
  }
  const CommandResult listed = runBtit("list systems --json");
  ASSERT_EQ(listed.status, 0) << listed.err;
  std::ifstream file(std::string(BTIT_SOURCE_DIR) + "/dynamics/builtin_systems.json");
  const json committed = json::parse(file);
  EXPECT_EQ(json::parse(listed.out), committed)
      << "dynamics/builtin_systems.json is stale: regenerate it with "
         "`build/bin/btit list systems --json > dynamics/builtin_systems.json`";
  ASSERT_EQ(committed.at("systems").size(), dynamics::systems().entries().size());
  for (const auto& entry : committed.at("systems")) {
    const auto system = algorithms::parseSystemObject(entry.at("system"), "builtin_systems.json");
    EXPECT_EQ(system.A, dynamics::makeSystem(entry.at("name")).A);
  }
}

}  // namespace
}  // namespace btit::testing
