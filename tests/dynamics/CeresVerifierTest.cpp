// The closed-form steering optimum against an independent direct transcription solved by Ceres.
#include <gtest/gtest.h>

#include <random>

#include "SteeringTestUtil.h"
#include "dynamics/CeresVerifier.h"
#include "dynamics/Steering.h"

namespace btit::dynamics {
namespace {

class CeresAgreement : public ::testing::TestWithParam<std::string> {};

TEST_P(CeresAgreement, ClosedFormCostEqualsCeresOptimumAndCeresFindsNothingCheaper) {
  const LtiSystem system = makeSystem(GetParam());
  const Steering steering(system);
  std::mt19937_64 rng(21);
  const int pairs = 50;
  double worst = 0.0;
  for (int trial = 0; trial < pairs; ++trial) {
    const Eigen::VectorXd x0 = btit::testing::randomState(system, rng);
    const Eigen::VectorXd x1 = btit::testing::randomState(system, rng);
    const SteerResult exact = steering.solve(x0, x1);
    const VerifierResult numeric = solveSteeringNumerically(system, x0, x1);
    ASSERT_LE(numeric.terminalError, 1e-6 * (1 + x1.cwiseAbs().maxCoeff()))
        << "Ceres did not reach x1 for pair " << trial;
    const double gap = (numeric.cost - exact.cost) / exact.cost;
    worst = std::max(worst, std::abs(gap));
    EXPECT_LE(std::abs(gap), 1e-4)
        << "pair " << trial << ": closed form " << exact.cost << " (tau " << exact.tau
        << "), Ceres " << numeric.cost << " (tau " << numeric.tau << ")";
    EXPECT_GE(numeric.cost, exact.cost * (1 - 1e-4)) << "Ceres found a cheaper trajectory";
  }
  RecordProperty("worst_relative_gap", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(AllModels, CeresAgreement,
                         ::testing::Values("double_integrator_2d", "double_integrator_3d",
                                           "linearized_quadrotor"));

}  // namespace
}  // namespace btit::dynamics
