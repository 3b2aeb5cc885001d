// The example systems of environments/systems, read from their problem files: Ceres verifies
// their steering optima, the symmetric position bound (AIT*'s heuristic) stays admissible, and
// the informed sampler's set is the one the steering cost defines.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/kinodynamic/KinodynamicStateSpace.h"
#include "algorithms/kinodynamic/PositionLowerBound.h"
#include "dynamics/CeresVerifier.h"
#include "dynamics/Steering.h"
#include "tests/algorithms/TestSupport.h"

namespace btit::algorithms {
namespace {

std::vector<std::string> exampleProblems() {
  std::vector<std::string> paths;
  const auto folder = std::filesystem::path(testing::sourcePath("environments/systems"));
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 13 && name.compare(name.size() - 13, 13, ".problem.json") == 0) {
      paths.push_back(entry.path().string());
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

Eigen::VectorXd randomState(const dynamics::LtiSystem& system, std::mt19937_64& rng) {
  Eigen::VectorXd x(system.stateDimension());
  for (int i = 0; i < x.size(); ++i) {
    x(i) = std::uniform_real_distribution<double>(system.lower(i), system.upper(i))(rng);
  }
  return x;
}

std::string stem(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  return name.substr(0, name.find('.'));
}

class ExampleSystem : public ::testing::TestWithParam<std::string> {};

TEST(ExampleSystems, ThereAreTheThreeOfTheIssueOneOfThemNotGraded) {
  int graded = 0;
  for (const auto& path : exampleProblems()) {
    graded += dynamics::Steering(loadProblem(path).system).graded() ? 1 : 0;
  }
  EXPECT_EQ(exampleProblems().size(), 3u);
  EXPECT_EQ(graded, 2);  // the triple integrator and the DI with R = 0.1 I; drag is not
}

TEST(ExampleSystems, SamplingFollowsTheStructureNotTheName) {
  // The triple integrator is deeper than a double integrator: the quadrotor's rest-biased
  // mixture; the two double integrators sample uniformly, as the built-in one does.
  for (const auto& path : exampleProblems()) {
    const Problem problem = loadProblem(path);
    const bool deep = problem.system.name == "triple_integrator_2d";
    EXPECT_EQ(kinodynamic::defaultSampling(problem.system).uniform(), !deep) << path;
  }
}

TEST_P(ExampleSystem, CeresFindsTheSameOptimumAndNothingCheaper) {
  const Problem problem = loadProblem(GetParam());
  const dynamics::Steering steering(problem.system);
  dynamics::VerifierOptions options;
  options.initialDurations.clear();
  for (double tau = 0.2; tau < 30.0; tau *= 1.5) options.initialDurations.push_back(tau);
  std::mt19937_64 rng(61);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd x0 = randomState(problem.system, rng);
    const Eigen::VectorXd x1 = randomState(problem.system, rng);
    const dynamics::SteerResult exact = steering.solve(x0, x1);
    const dynamics::VerifierResult numeric =
        dynamics::solveSteeringNumerically(problem.system, x0, x1, options);
    ASSERT_LE(numeric.terminalError, 1e-6 * (1 + x1.cwiseAbs().maxCoeff())) << trial;
    EXPECT_NEAR(numeric.cost, exact.cost, 1e-4 * exact.cost)
        << "pair " << trial << ": tau " << exact.tau << " against Ceres' " << numeric.tau;
    EXPECT_GE(numeric.cost, exact.cost * (1 - 1e-4)) << "Ceres found a cheaper trajectory";
  }
}

TEST_P(ExampleSystem, PositionBoundIsAdmissibleAndSymmetric) {
  const Problem problem = loadProblem(GetParam());
  const dynamics::Steering steering(problem.system);
  const kinodynamic::PositionLowerBound bound(problem.system);
  std::mt19937_64 rng(67);
  int positive = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::VectorXd a = randomState(problem.system, rng);
    const Eigen::VectorXd b = randomState(problem.system, rng);
    const double h = bound(a.data(), b.data());
    positive += h > 0.0 ? 1 : 0;
    EXPECT_LE(h, steering.solve(a, b).cost * (1 + 1e-12));
    EXPECT_LE(h, steering.solve(b, a).cost * (1 + 1e-12));
    EXPECT_EQ(h, bound(b.data(), a.data()));
  }
  // The bound is informative where the system is a double integrator; else it is 0 (sound).
  EXPECT_EQ(positive > 0, bound.informative()) << GetParam();
}

TEST_P(ExampleSystem, InformedSamplesBeatTheCostBySteering) {
  const Problem problem = loadProblem(GetParam());
  kinodynamic::KinodynamicSetup setup(problem, {});
  const auto& steering = setup.model()->steering();
  const double direct = steering.solve(problem.start, problem.goal).cost;
  const auto sampler = setup.objective()->allocInformedStateSampler(setup.problemDefinition(), 50);
  ompl::base::ScopedState<> state(setup.spaceInformation()->getStateSpace());
  const ompl::base::Cost maxCost(1.5 * direct);
  int accepted = 0;
  const int n = problem.system.stateDimension();
  for (int i = 0; i < 200; ++i) {
    if (!sampler->sampleUniform(state.get(), maxCost)) continue;
    ++accepted;
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(
        state->as<ompl::base::RealVectorStateSpace::StateType>()->values, n);
    EXPECT_LT(steering.solve(problem.start, x).cost + steering.solve(x, problem.goal).cost,
              maxCost.value());
  }
  EXPECT_GT(accepted, 10) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(EnvironmentsSystems, ExampleSystem, ::testing::ValuesIn(exampleProblems()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return stem(info.param);
                         });

}  // namespace
}  // namespace btit::algorithms
