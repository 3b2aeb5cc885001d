// `btit steer`: its JSON against the library, and its refusals of bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "CliTestUtil.h"
#include "dynamics/Steering.h"
#include "experiments/runner/Version.h"

namespace btit::testing {
namespace {

TEST(SteerCommand, PrintsTauAndCostWithFullPrecision) {
  const CommandResult run =
      runBtit("steer --system double_integrator_2d --from 0,0,0,0 --to 1,2,0.5,-0.5");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  const dynamics::Steering steering(dynamics::makeSystem("double_integrator_2d"));
  const double x0[] = {0, 0, 0, 0};
  const double x1[] = {1, 2, 0.5, -0.5};
  const auto expected = steering.solve(x0, x1);
  // Full precision: the printed text reads back as exactly the same doubles.
  EXPECT_EQ(json.at("tau").get<double>(), expected.tau);
  EXPECT_EQ(json.at("cost").get<double>(), expected.cost);
  EXPECT_NEAR(expected.cost, 5.812364382517, 1e-11);
}

TEST(SteerCommand, AtPrintsStateAndControlOnTheTrajectory) {
  const CommandResult run = runBtit(
      "steer --system linearized_quadrotor --from 0,0,0,0,0,0,0,0,0,0 --to "
      "1,2,1,0,0,0,0,0,0,0 --at 1.25");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  const dynamics::Steering steering(dynamics::makeSystem("linearized_quadrotor"));
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(10);
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(10);
  x1.head(3) << 1, 2, 1;
  const auto trajectory = steering.trajectory(x0, x1);
  const auto state = json.at("state").get<std::vector<double>>();
  const auto control = json.at("control").get<std::vector<double>>();
  ASSERT_EQ(state.size(), 10u);
  ASSERT_EQ(control.size(), 3u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(state[i], trajectory.state(1.25)(i));
  for (int l = 0; l < 3; ++l) EXPECT_EQ(control[l], trajectory.control(1.25)(l));
  EXPECT_EQ(json.at("t").get<double>(), 1.25);
}

TEST(Version, PrintsTheStringTrialRecordsCarry) {
  const CommandResult run = runBtit("--version");
  ASSERT_EQ(run.status, 0) << run.err;
  // The same text a trial record's btit_version holds ("0.3.0 (git v0.3.0-4-gabc)").
  EXPECT_EQ(run.out, "btit " + runner::versionString() + "\n");
  EXPECT_NE(run.out.find(" (git "), std::string::npos) << run.out;
  EXPECT_TRUE(run.err.empty()) << run.err;
  const CommandResult extra = runBtit("--version now");
  EXPECT_EQ(extra.status, 2);
  EXPECT_NE(extra.err.find("takes no arguments, got 'now'"), std::string::npos) << extra.err;
}

struct BadInput {
  const char* args;
  const char* fragment;
};

void PrintTo(const BadInput& input, std::ostream* out) {
  *out << "btit " << input.args;
}

class SteerCommandBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(SteerCommandBadInput, ExitsTwoNamingTheProblem) {
  const CommandResult run = runBtit(GetParam().args);
  EXPECT_EQ(run.status, 2) << run.out << run.err;
  EXPECT_NE(run.err.find(GetParam().fragment), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SteerCommandBadInput,
    ::testing::Values(
        BadInput{"steer --system double_integrator_4d --from 0,0,0,0 --to 1,1,1,1",
                 "unknown system 'double_integrator_4d'"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0 --to 1,1,1,1",
                 "--from: expected 4 comma-separated values, got 3"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0,x --to 1,1,1,1",
                 "--from[3]: not a number: 'x'"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0,nan --to 1,1,1,1",
                 "--from[3]: must be finite"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0,0 --to 1,1,1,inf",
                 "--to[3]: must be finite"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0,0 --to 1,1,1,1 --at 99",
                 "--at: must be in [0, tau]"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0,0 --to 1,1,1,1 --at -1",
                 "--at: must be in [0, tau]"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0,0", "--to: required"},
        BadInput{"steer --system double_integrator_2d --from 0,0,0,0 --to", "--to: missing value"},
        BadInput{"steer --sytem double_integrator_2d", "unknown option '--sytem'"},
        BadInput{"stear", "unknown command 'stear'"}));

}  // namespace
}  // namespace btit::testing
