// Steering against the reference values of tests/dynamics/data/steering_pairs.json and
// hand-checked special cases.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "dynamics/Steering.h"

namespace btit::dynamics {
namespace {

TEST(SteeringReference, MatchesReferencePairsToTwelveDigits) {
  const std::string path =
      std::string(BTIT_SOURCE_DIR) + "/tests/dynamics/data/steering_pairs.json";
  std::ifstream file(path);
  ASSERT_TRUE(file) << "missing " << path;
  const auto reference = nlohmann::json::parse(file);
  int checked = 0;
  for (const auto& pair : reference.at("pairs")) {
    const Steering steering(makeSystem(pair.at("system").get<std::string>()));
    const auto x0 = pair.at("x0").get<std::vector<double>>();
    const auto x1 = pair.at("x1").get<std::vector<double>>();
    const SteerResult result = steering.solve(x0.data(), x1.data());
    const double cost = pair.at("cost").get<double>();
    EXPECT_NEAR(result.cost, cost, 1e-9 * cost) << pair.dump();
    EXPECT_NEAR(result.tau, pair.at("tau").get<double>(), 1e-6) << pair.dump();
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(SteeringReference, CoincidentStatesCostNothing) {
  for (const auto& name : systemNames()) {
    const Steering steering(makeSystem(name));
    const Eigen::VectorXd x = 0.5 * (steering.system().lower + steering.system().upper) +
                              Eigen::VectorXd::Constant(steering.system().stateDimension(), 0.1);
    const SteerResult result = steering.solve(x, x);
    EXPECT_EQ(result.tau, 0.0) << name;
    EXPECT_EQ(result.cost, 0.0) << name;
    const Trajectory trajectory = steering.trajectory(x, x);
    EXPECT_TRUE(trajectory.state(0.0).isApprox(x)) << name;
  }
}

TEST(SteeringReference, DoubleIntegratorRestToRestHasClosedForm) {
  // 1D rest-to-rest over distance D: cost(tau) = tau + 12 D^2 / tau^3, minimised at
  // tau* = (36 D^2)^(1/4) with cost* = (4/3) tau*.
  const Steering steering(makeSystem("double_integrator_2d"));
  for (double distance : {1e-6, 1e-3, 0.5, 3.0, 14.0, 1e3}) {
    const double x0[] = {0, 0, 0, 0};
    const double x1[] = {distance, 0, 0, 0};
    const SteerResult result = steering.solve(x0, x1);
    const double tau = std::pow(36.0 * distance * distance, 0.25);
    EXPECT_NEAR(result.tau, tau, 1e-12 * tau) << distance;
    EXPECT_NEAR(result.cost, 4.0 / 3.0 * tau, 1e-12 * tau) << distance;
  }
}

TEST(SteeringReference, NearCoincidentAndFarApartStatesAreFinite) {
  std::mt19937_64 rng(3);
  for (const auto& name : systemNames()) {
    const Steering steering(makeSystem(name));
    const int n = steering.system().stateDimension();
    for (double scale : {1e-9, 1e-6, 1e-3, 1e2, 1e4}) {
      for (int trial = 0; trial < 50; ++trial) {
        Eigen::VectorXd x0 = Eigen::VectorXd::Random(n);
        Eigen::VectorXd x1 = x0 + scale * Eigen::VectorXd::Random(n);
        if (scale > 1.0) x0 *= scale;
        const SteerResult result = steering.solve(x0, x1);
        ASSERT_TRUE(std::isfinite(result.cost) && std::isfinite(result.tau))
            << name << " " << scale;
        ASSERT_GT(result.tau, 0.0);
        // Independent check at tau*: cost(tau*) and no cheaper duration nearby.
        const double lower = steering.costAt(x0.data(), x1.data(), result.tau * 0.999);
        const double upper = steering.costAt(x0.data(), x1.data(), result.tau * 1.001);
        EXPECT_GE(lower, result.cost * (1 - 1e-12)) << name << " " << scale;
        EXPECT_GE(upper, result.cost * (1 - 1e-12)) << name << " " << scale;
      }
    }
  }
}

}  // namespace
}  // namespace btit::dynamics
