// The closed-form steering optimum against an independent direct transcription solved by Ceres.
#include <gtest/gtest.h>

#include <random>

#include "SteeringTestUtil.h"
#include "dynamics/CeresVerifier.h"
#include "dynamics/Steering.h"

namespace btit::dynamics {
namespace {

// The closed form (or the general method) against Ceres on random pairs of one system.
void expectCeresAgrees(const LtiSystem& system, int pairs, const VerifierOptions& options = {}) {
  const Steering steering(system);
  std::mt19937_64 rng(21);
  double worst = 0.0;
  for (int trial = 0; trial < pairs; ++trial) {
    const Eigen::VectorXd x0 = btit::testing::randomState(system, rng);
    const Eigen::VectorXd x1 = btit::testing::randomState(system, rng);
    const SteerResult exact = steering.solve(x0, x1);
    const VerifierResult numeric = solveSteeringNumerically(system, x0, x1, options);
    ASSERT_LE(numeric.terminalError, 1e-6 * (1 + x1.cwiseAbs().maxCoeff()))
        << system.name << ": Ceres did not reach x1 for pair " << trial;
    const double gap = (numeric.cost - exact.cost) / exact.cost;
    worst = std::max(worst, std::abs(gap));
    EXPECT_LE(std::abs(gap), 1e-4)
        << system.name << " pair " << trial << ": closed form " << exact.cost << " (tau "
        << exact.tau << "), Ceres " << numeric.cost << " (tau " << numeric.tau << ")";
    EXPECT_GE(numeric.cost, exact.cost * (1 - 1e-4))
        << system.name << ": Ceres found a cheaper trajectory";
  }
  ::testing::Test::RecordProperty("worst_relative_gap_" + system.name, std::to_string(worst));
}

class CeresAgreement : public ::testing::TestWithParam<std::string> {};

TEST_P(CeresAgreement, ClosedFormCostEqualsCeresOptimumAndCeresFindsNothingCheaper) {
  expectCeresAgrees(makeSystem(GetParam()), 50);
}

INSTANTIATE_TEST_SUITE_P(AllModels, CeresAgreement, ::testing::ValuesIn(systemNames()));

TEST(CeresAgreement, GeneralMethodEqualsCeresOptimumOnSystemsThatAreNotGraded) {
  // Oscillators have a local minimum of cost(tau) near every half period: Ceres, a local
  // method, starts from durations 1.5 times apart to reach the global one.
  VerifierOptions options;
  options.initialDurations.clear();
  for (double tau = 0.2; tau < 30.0; tau *= 1.5) options.initialDurations.push_back(tau);
  for (const LtiSystem& system : btit::testing::ungradedSystems()) {
    expectCeresAgrees(system, 8, options);
  }
}

}  // namespace
}  // namespace btit::dynamics
