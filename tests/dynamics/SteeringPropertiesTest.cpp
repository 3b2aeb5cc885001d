// Properties every optimal steering trajectory must have, on random pairs within the paper's
// bounds, for every built-in model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "SteeringTestUtil.h"
#include "dynamics/Steering.h"

namespace btit::dynamics {
namespace {

using btit::testing::randomState;
using btit::testing::TextbookCost;

class SteeringProperties : public ::testing::TestWithParam<std::string> {
 protected:
  Steering steering{makeSystem(GetParam())};
  TextbookCost textbookCost{steering.system()};
  const LtiSystem& system() const { return steering.system(); }
};

TEST_P(SteeringProperties, TrajectoryStartsAtX0AndEndsAtX1) {
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 5000; ++trial) {
    const Eigen::VectorXd x0 = randomState(system(), rng);
    const Eigen::VectorXd x1 = randomState(system(), rng);
    const Trajectory trajectory = steering.trajectory(x0, x1);
    EXPECT_LE((trajectory.state(0.0) - x0).cwiseAbs().maxCoeff(), 1e-9);
    const double error = (trajectory.state(trajectory.duration()) - x1).cwiseAbs().maxCoeff();
    EXPECT_LE(error, 1e-9) << "x0 " << x0.transpose() << " x1 " << x1.transpose();
    worst = std::max(worst, error);
  }
  RecordProperty("worst_endpoint_error", std::to_string(worst));
  std::printf("worst endpoint error %.3g\n", worst);
}

TEST_P(SteeringProperties, ReusedTrajectoryEqualsAFreshOneIncludingAfterAZeroLengthEdge) {
  // The in-place overload rewrites every coefficient: one Trajectory reused across edges
  // (including tau = 0, which writes only the constant terms) gives bit-identical states.
  std::mt19937_64 rng(12);
  Trajectory reused;
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::VectorXd x0 = randomState(system(), rng);
    const Eigen::VectorXd x1 = trial % 7 == 3 ? x0 : randomState(system(), rng);
    const SteerResult result = steering.solve(x0.data(), x1.data());
    steering.trajectory(x0.data(), x1.data(), result, reused);
    const Trajectory fresh = steering.trajectory(x0.data(), x1.data(), result);
    ASSERT_EQ(reused.duration(), fresh.duration());
    for (double fraction : {0.0, 0.25, 0.5, 0.9, 1.0}) {
      const double t = fraction * fresh.duration();
      ASSERT_EQ(reused.state(t), fresh.state(t)) << "trial " << trial << " t " << t;
      ASSERT_EQ(reused.control(t), fresh.control(t)) << "trial " << trial << " t " << t;
    }
  }
}

TEST_P(SteeringProperties, StateObeysDynamicsUnderControl) {
  std::mt19937_64 rng(12);
  const double h = 1e-5;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd x0 = randomState(system(), rng);
    const Eigen::VectorXd x1 = randomState(system(), rng);
    const Trajectory trajectory = steering.trajectory(x0, x1);
    const double tau = trajectory.duration();
    for (double fraction : {0.1, 0.37, 0.5, 0.81, 0.95}) {
      const double t = fraction * tau;
      const Eigen::VectorXd derivative =
          (trajectory.state(t + h) - trajectory.state(t - h)) / (2 * h);
      const Eigen::VectorXd model =
          system().A * trajectory.state(t) + system().B * trajectory.control(t) + system().c;
      EXPECT_LE((derivative - model).cwiseAbs().maxCoeff(),
                1e-5 * (1 + model.cwiseAbs().maxCoeff()))
          << "t " << t << " of " << tau;
    }
  }
}

TEST_P(SteeringProperties, IntegralOfRunningCostEqualsCost) {
  std::mt19937_64 rng(13);
  // Gauss-Legendre, 5 points per panel: exact for the polynomial integrand of every panel.
  const double nodes[] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                          0.9061798459386640};
  const double weightsGL[] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                              0.2369268850561891, 0.2369268850561891};
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd x0 = randomState(system(), rng);
    const Eigen::VectorXd x1 = randomState(system(), rng);
    const Trajectory trajectory = steering.trajectory(x0, x1);
    const double tau = trajectory.duration();
    const int panels = 16;
    double integral = 0.0;
    for (int p = 0; p < panels; ++p) {
      const double mid = (p + 0.5) * tau / panels;
      const double half = 0.5 * tau / panels;
      for (int q = 0; q < 5; ++q) {
        const Eigen::VectorXd u = trajectory.control(mid + half * nodes[q]);
        integral += half * weightsGL[q] * (1.0 + u.dot(system().R * u));
      }
    }
    EXPECT_NEAR(integral, trajectory.cost(), 1e-9 * trajectory.cost());
  }
}

TEST_P(SteeringProperties, CostObeysTriangleInequality) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::VectorXd a = randomState(system(), rng);
    const Eigen::VectorXd b = randomState(system(), rng);
    const Eigen::VectorXd c = randomState(system(), rng);
    const double direct = steering.solve(a, c).cost;
    const double via = steering.solve(a, b).cost + steering.solve(b, c).cost;
    EXPECT_LE(direct, via * (1 + 1e-12));
  }
}

TEST_P(SteeringProperties, ArrivalTimeIsTheGlobalMinimumOfADenseScan) {
  // 10,000 random pairs; the textbook cost on 200 log-spaced durations (0.01 s .. 100 s) never
  // beats the returned optimum, and it agrees with the closed form at tau*.
  std::mt19937_64 rng(15);
  const int pairs = 10000;
  const int samples = 200;
  int nonConvex = 0;
  for (int trial = 0; trial < pairs; ++trial) {
    const Eigen::VectorXd x0 = randomState(system(), rng);
    const Eigen::VectorXd x1 = randomState(system(), rng);
    const SteerResult result = steering.solve(x0, x1);
    ASSERT_NEAR(textbookCost(x0, x1, result.tau), result.cost, 1e-9 * result.cost);
    int localMinima = 0;
    double previous = std::numeric_limits<double>::infinity();
    bool falling = true;
    for (int k = 0; k < samples; ++k) {
      const double tau = 0.01 * std::pow(1e4, k / (samples - 1.0));
      const double cost = textbookCost(x0, x1, tau);
      ASSERT_GE(cost, result.cost * (1 - 1e-9))
          << "tau " << tau << " beats tau* " << result.tau << " for x0 " << x0.transpose() << " x1 "
          << x1.transpose();
      if (falling && cost > previous) ++localMinima;
      falling = cost <= previous;
      previous = cost;
    }
    if (localMinima > 1) ++nonConvex;
  }
  // Not an assertion on the method, a record of how often the first minimum is not the only one.
  RecordProperty("pairs_with_several_local_minima", nonConvex);
}

TEST_P(SteeringProperties, CostAtMatchesTextbookGramian) {
  std::mt19937_64 rng(16);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd x0 = randomState(system(), rng);
    const Eigen::VectorXd x1 = randomState(system(), rng);
    for (double tau : {0.05, 0.7, 3.0, 25.0}) {
      const double expected = textbookCost(x0, x1, tau);
      EXPECT_NEAR(steering.costAt(x0.data(), x1.data(), tau), expected, 1e-9 * expected);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, SteeringProperties,
                         ::testing::Values("double_integrator_2d", "double_integrator_3d",
                                           "linearized_quadrotor"));

// A graded system with a drift offset: p' = v, v' = u + c (e.g. gravity).
TEST(SteeringOffset, OffsetSystemMatchesTextbookAndEndsAtX1) {
  LtiSystem s = makeSystem("double_integrator_2d");
  s.name = "di_with_gravity";
  s.c = Eigen::Vector4d(0, 0, 0.3, -9.81);
  const Steering steering(s);
  const TextbookCost textbookCost(s);
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd x0 = randomState(s, rng);
    const Eigen::VectorXd x1 = randomState(s, rng);
    const SteerResult result = steering.solve(x0, x1);
    EXPECT_NEAR(textbookCost(x0, x1, result.tau), result.cost, 1e-9 * result.cost);
    for (int k = 0; k < 100; ++k) {
      const double tau = 0.01 * std::pow(1e4, k / 99.0);
      EXPECT_GE(textbookCost(x0, x1, tau), result.cost * (1 - 1e-9));
    }
    const Trajectory trajectory = steering.trajectory(x0.data(), x1.data(), result);
    EXPECT_LE((trajectory.state(result.tau) - x1).cwiseAbs().maxCoeff(), 1e-9);
    const double t = 0.4 * result.tau;
    const double h = 1e-5;
    const Eigen::VectorXd derivative =
        (trajectory.state(t + h) - trajectory.state(t - h)) / (2 * h);
    const Eigen::VectorXd model = s.A * trajectory.state(t) + s.B * trajectory.control(t) + s.c;
    EXPECT_LE((derivative - model).cwiseAbs().maxCoeff(), 1e-5 * (1 + model.cwiseAbs().maxCoeff()));
  }
}

}  // namespace
}  // namespace btit::dynamics

namespace btit::dynamics {
namespace {

TEST(SteeringQuarticPath, DoubleIntegratorSolverAgreesWithRootIsolation) {
  // The specialised quartic solver and the generic root isolation are two methods for the
  // same optimum; they must agree on random pairs, including ones with two local minima.
  for (const char* name : {"double_integrator_2d", "double_integrator_3d"}) {
    const Steering steering(makeSystem(name));
    std::mt19937_64 rng(18);
    for (int trial = 0; trial < 20000; ++trial) {
      const Eigen::VectorXd x0 = btit::testing::randomState(steering.system(), rng);
      const Eigen::VectorXd x1 = btit::testing::randomState(steering.system(), rng);
      const SteerResult fast = steering.solve(x0, x1);
      const SteerResult generic = steering.solveByRootIsolation(x0.data(), x1.data());
      ASSERT_NEAR(fast.cost, generic.cost, 1e-12 * generic.cost) << name << " pair " << trial;
      ASSERT_NEAR(fast.tau, generic.tau, 1e-7 * generic.tau) << name << " pair " << trial;
    }
  }
}

}  // namespace
}  // namespace btit::dynamics

namespace btit::dynamics {
namespace {

double hexDouble(const nlohmann::json& value) {
  return std::strtod(value.get<std::string>().c_str(), nullptr);
}

std::string hex(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

TEST(SteeringBits, TheResultsOfTheStudysBuildBitForBit) {
  // tests/dynamics/data/steering_bits.json holds tau* and cost of random pairs as btit v0.3.0
  // (the build of the committed study) computed them (make_steering_bits.py). Speed-ups of
  // steering since then skip only work whose outcome is known (derivatives proved to have no
  // root in risingRoots, a division by 1, Horner's step on the quartic's coefficients 1 and 0):
  // every result must stay the same double. Counted from the pairs' cost polynomials: how many
  // take risingRoots' shortcut, so that the comparison covers it (every DI pair takes the
  // quartic's).
  std::ifstream file(std::string(BTIT_SOURCE_DIR) + "/tests/dynamics/data/steering_bits.json");
  ASSERT_TRUE(file) << "steering_bits.json";
  const auto data = nlohmann::json::parse(file);
  int levelsSkipped = 0;
  int compared = 0;
  for (const auto& [name, pairs] : data.at("systems").items()) {
    const Steering steering(makeSystem(name));
    const int n = steering.system().stateDimension();
    for (const auto& pair : pairs) {
      std::vector<double> x0(n);
      std::vector<double> x1(n);
      for (int i = 0; i < n; ++i) {
        x0[i] = hexDouble(pair.at("from").at(i));
        x1[i] = hexDouble(pair.at("to").at(i));
      }
      const SteerResult result = steering.solve(x0.data(), x1.data());
      EXPECT_EQ(hex(result.tau), hex(hexDouble(pair.at("tau")))) << name << " pair " << compared;
      EXPECT_EQ(hex(result.cost), hex(hexDouble(pair.at("cost")))) << name << " pair " << compared;
      ++compared;
      double p[Steering::kMaxCostCoefficients];
      const int degree = steering.costPolynomial(x0.data(), x1.data(), p);
      if (degree > 4) {  // (the double integrators take the quartic solver)
        // No coefficient (k - 1) p_k negative from k = top on, with top <= degree - 2.
        int top = degree;
        while (top > 1 && (top - 2) * p[top - 1] >= 0.0) --top;
        levelsSkipped += top <= degree - 2;
      }
    }
  }
  std::printf("%d pairs; derivative levels skipped in %d\n", compared, levelsSkipped);
  EXPECT_GE(compared, 1000);
  EXPECT_GE(levelsSkipped, 50);
}

}  // namespace
}  // namespace btit::dynamics
