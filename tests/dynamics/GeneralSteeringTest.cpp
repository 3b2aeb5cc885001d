// The general steering method (any controllable A): against the exact graded method on the
// built-in models, against a brute-force reference on systems that are not graded, and the
// properties of its trajectories.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "SteeringTestUtil.h"
#include "dynamics/GeneralSteering.h"
#include "dynamics/Steering.h"

namespace btit::dynamics {
namespace {

using btit::testing::bruteForceOptimum;
using btit::testing::randomState;
using btit::testing::TextbookCost;
using btit::testing::ungradedSystems;

TEST(GeneralSteering, SystemsThatAreNotGradedGoToTheGeneralMethod) {
  for (const LtiSystem& system : ungradedSystems()) {
    EXPECT_FALSE(Steering(system).graded()) << system.name;
  }
  for (const auto& name : systemNames()) EXPECT_TRUE(Steering(makeSystem(name)).graded()) << name;
}

// The general method on the built-in (graded) models gives the exact method's optimum,
// including the pairs whose global minimum is not the first local minimum of cost(tau).
TEST(GeneralSteering, EqualsTheExactMethodOnTheBuiltInModels) {
  int laterMinimumPairs = 0;
  for (const auto& name : systemNames()) {
    const LtiSystem system = makeSystem(name);
    const Steering exact(system);
    const GeneralSteering general(system);
    std::mt19937_64 rng(31);
    const int pairs = system.stateDimension() > 6 ? 2000 : 5000;
    double worst = 0.0;
    for (int trial = 0; trial < pairs; ++trial) {
      const Eigen::VectorXd x0 = randomState(system, rng);
      const Eigen::VectorXd x1 = randomState(system, rng);
      const SteerResult e = exact.solve(x0, x1);
      const SteerResult g = general.solve(x0.data(), x1.data());
      const double gap = std::abs(g.cost - e.cost) / e.cost;
      worst = std::max(worst, gap);
      ASSERT_LE(gap, 1e-9) << name << " pair " << trial << ": exact " << e.cost << " (tau " << e.tau
                           << "), general " << g.cost << " (tau " << g.tau << ")";
      // Is there a local minimum of cost(tau) before tau*? (Sampled on the exact cost.)
      double previous = exact.costAt(x0.data(), x1.data(), 0.02 * e.tau);
      double current = exact.costAt(x0.data(), x1.data(), 0.02 * e.tau * 1.02);
      for (double t = 0.02 * e.tau * 1.02 * 1.02; t < 0.95 * e.tau; t *= 1.02) {
        const double next = exact.costAt(x0.data(), x1.data(), t);
        if (current < previous && current < next) {
          ++laterMinimumPairs;
          break;
        }
        previous = current;
        current = next;
      }
    }
    std::printf("%s: worst relative difference %.3g over %d pairs\n", name.c_str(), worst, pairs);
  }
  std::printf("pairs whose optimum is not the first local minimum: %d\n", laterMinimumPairs);
  EXPECT_GE(laterMinimumPairs, 10) << "the comparison must include pairs with a later optimum";
}

TEST(GeneralSteering, MatchesABruteForceReferenceOnSystemsThatAreNotGraded) {
  for (const LtiSystem& system : ungradedSystems()) {
    const Steering steering(system);
    const TextbookCost textbook(system);
    std::mt19937_64 rng(41);
    double worst = 0.0;
    for (int trial = 0; trial < 12; ++trial) {
      const Eigen::VectorXd x0 = randomState(system, rng);
      const Eigen::VectorXd x1 = randomState(system, rng);
      const SteerResult ours = steering.solve(x0, x1);
      // cost(tau) >= tau: no duration above our cost can beat it.
      const auto reference = bruteForceOptimum(textbook, x0, x1, 1e-3, ours.cost);
      const double gap = (ours.cost - reference.cost) / reference.cost;
      worst = std::max(worst, std::abs(gap));
      EXPECT_LE(std::abs(gap), 1e-6)
          << system.name << " pair " << trial << ": ours " << ours.cost << " (tau " << ours.tau
          << "), reference " << reference.cost << " (tau " << reference.tau << ")";
      EXPECT_LE(ours.cost, reference.cost * (1 + 1e-9)) << system.name << " pair " << trial;
      // The cost reported is the cost of the duration reported.
      EXPECT_NEAR(ours.cost, textbook(x0, x1, ours.tau), 1e-9 * ours.cost) << system.name;
    }
    std::printf("%s: worst relative difference to the reference %.3g\n", system.name.c_str(),
                worst);
  }
}

TEST(GeneralSteering, CostDerivativeMatchesFiniteDifferences) {
  for (const LtiSystem& system : ungradedSystems()) {
    const GeneralSteering general(system);
    std::mt19937_64 rng(43);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd x0 = randomState(system, rng);
      const Eigen::VectorXd x1 = randomState(system, rng);
      for (double tau : {0.3, 1.7, 4.1}) {
        const double h = 1e-5 * tau;
        const double numeric = (general.costAt(x0.data(), x1.data(), tau + h) -
                                general.costAt(x0.data(), x1.data(), tau - h)) /
                               (2 * h);
        const double analytic = general.costDerivativeAt(x0.data(), x1.data(), tau);
        EXPECT_NEAR(analytic, numeric, 1e-5 * (1 + std::abs(numeric)))
            << system.name << " tau " << tau;
      }
    }
  }
}

TEST(GeneralSteering, TrajectoriesJoinTheStatesObeyTheDynamicsAndCostWhatSolveSays) {
  int multiPiece = 0;
  for (const LtiSystem& system : ungradedSystems()) {
    const Steering steering(system);
    std::mt19937_64 rng(47);
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::VectorXd x0 = randomState(system, rng);
      const Eigen::VectorXd x1 = randomState(system, rng);
      const SteerResult result = steering.solve(x0, x1);
      const Trajectory trajectory = steering.trajectory(x0.data(), x1.data(), result);
      multiPiece += trajectory.pieces() > 1 ? 1 : 0;
      const double scale = 1 + x1.cwiseAbs().maxCoeff();
      EXPECT_LE((trajectory.state(0.0) - x0).cwiseAbs().maxCoeff(), 1e-12 * scale);
      EXPECT_LE((trajectory.state(result.tau) - x1).cwiseAbs().maxCoeff(), 1e-9 * scale)
          << system.name << " pair " << trial << " tau " << result.tau;
      // x' = A x + B u + c (central differences), and the control's effort integrates to
      // cost - tau (composite Simpson over 2000 intervals).
      const int intervals = 2000;
      const double h = result.tau / intervals;
      double effort = 0.0;
      for (int k = 0; k <= intervals; ++k) {
        const double t = k * h;
        const Eigen::VectorXd u = trajectory.control(t);
        const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        effort += weight * u.dot(system.R * u);
        if (k % 97 == 13) {
          const double dt = 1e-6 * result.tau;
          const Eigen::VectorXd derivative =
              (trajectory.state(t + dt) - trajectory.state(t - dt)) / (2 * dt);
          const Eigen::VectorXd model = system.A * trajectory.state(t) + system.B * u + system.c;
          EXPECT_LE((derivative - model).cwiseAbs().maxCoeff(),
                    1e-5 * (1 + model.cwiseAbs().maxCoeff()))
              << system.name << " t " << t << " of " << result.tau;
        }
      }
      effort *= h / 3.0;
      EXPECT_NEAR(result.tau + effort, result.cost, 1e-7 * result.cost) << system.name;
    }
  }
  EXPECT_GT(multiPiece, 0) << "no trajectory long enough to need several pieces";
}

TEST(GeneralSteering, OneTrajectoryObjectServesBothMethodsAlike) {
  // The motion validator keeps one Trajectory per thread for every problem it checks.
  const Steering graded(makeSystem("double_integrator_2d"));
  const Steering general(ungradedSystems().front());
  std::mt19937_64 rng(53);
  Trajectory reused;
  for (int trial = 0; trial < 60; ++trial) {
    const Steering& steering = trial % 2 ? graded : general;
    const Eigen::VectorXd x0 = randomState(steering.system(), rng);
    const Eigen::VectorXd x1 = trial % 5 == 2 ? x0 : randomState(steering.system(), rng);
    const SteerResult result = steering.solve(x0.data(), x1.data());
    steering.trajectory(x0.data(), x1.data(), result, reused);
    const Trajectory fresh = steering.trajectory(x0.data(), x1.data(), result);
    ASSERT_EQ(reused.pieces(), fresh.pieces());
    for (double fraction : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const double t = fraction * fresh.duration();
      ASSERT_EQ(reused.state(t), fresh.state(t)) << "trial " << trial << " t " << t;
      ASSERT_EQ(reused.control(t), fresh.control(t)) << "trial " << trial << " t " << t;
    }
  }
}

TEST(GeneralSteering, BlockQueriesOfPiecewiseTrajectoriesAgreeWithState) {
  // The edge checks' block queries (Trajectory::states, staysWithin, bounds) on trajectories of
  // several pieces: states() gives state()'s values bit for bit, staysWithin() proves only
  // what holds at every sample, bounds() declines (the validator then checks the states).
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> slack(-0.05, 0.3);
  int multiPiece = 0;
  int proven = 0;
  int refused = 0;
  for (const LtiSystem& system : ungradedSystems()) {
    const Steering steering(system);
    const int n = system.stateDimension();
    std::vector<int> coordinates(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) coordinates[static_cast<std::size_t>(i)] = i;
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::VectorXd x0 = randomState(system, rng);
      const Eigen::VectorXd x1 = randomState(system, rng);
      const Trajectory trajectory = steering.trajectory(x0, x1);
      if (trajectory.pieces() < 2) continue;
      ++multiPiece;
      constexpr int kTimes = 301;
      std::vector<double> times(kTimes);
      for (int k = 0; k < kTimes; ++k) times[k] = trajectory.duration() * k / (kTimes - 1.0);
      times[7] = -1.0;  // clamped to 0, as state() clamps
      std::vector<double> block(static_cast<std::size_t>(n) * kTimes);
      trajectory.states(times.data(), kTimes, coordinates.data(), n, block.data(), kTimes);
      std::vector<double> x(static_cast<std::size_t>(n));
      std::vector<double> lowest(static_cast<std::size_t>(n), INFINITY);
      std::vector<double> highest(static_cast<std::size_t>(n), -INFINITY);
      for (int k = 0; k < kTimes; ++k) {
        trajectory.state(times[k], x.data());
        for (int i = 0; i < n; ++i) {
          ASSERT_EQ(block[static_cast<std::size_t>(i) * kTimes + k], x[i])
              << system.name << " trial " << trial << " coordinate " << i << " t " << times[k];
          lowest[i] = std::min(lowest[i], x[i]);
          highest[i] = std::max(highest[i], x[i]);
        }
      }
      std::vector<double> lower(kTimes), upper(kTimes);
      EXPECT_FALSE(trajectory.bounds(0, times.data() + 8, kTimes - 8, lower.data(), upper.data()));
      for (int i = 0; i < n; ++i) {
        const double width = highest[i] - lowest[i] + 1e-3;
        const double low = lowest[i] - slack(rng) * width;
        const double high = highest[i] + slack(rng) * width;
        if (!trajectory.staysWithin(i, low, high)) {
          ++refused;
          continue;
        }
        ++proven;
        EXPECT_GE(lowest[i], low) << system.name << " trial " << trial << " coordinate " << i;
        EXPECT_LE(highest[i], high) << system.name << " trial " << trial << " coordinate " << i;
      }
    }
  }
  EXPECT_GT(multiPiece, 10);
  EXPECT_GT(proven, 10);
  EXPECT_GT(refused, 10);
}

TEST(GeneralSteering, NaNTimeOnSeveralPiecesGivesNaNStates) {
  // Trajectory::pieceAt chose the piece of a NaN time by converting NaN to int (undefined
  // behaviour); state() and states() now answer NaN for every coordinate, as on one piece.
  std::mt19937_64 rng(67);
  int multiPiece = 0;
  for (const LtiSystem& system : ungradedSystems()) {
    const Steering steering(system);
    const int n = system.stateDimension();
    std::vector<int> coordinates(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) coordinates[static_cast<std::size_t>(i)] = i;
    for (int trial = 0; trial < 20; ++trial) {
      const Trajectory trajectory =
          steering.trajectory(randomState(system, rng), randomState(system, rng));
      if (trajectory.pieces() < 2) continue;
      ++multiPiece;
      const double times[2] = {std::nan(""), 0.5 * trajectory.duration()};
      std::vector<double> block(static_cast<std::size_t>(n) * 2);
      trajectory.states(times, 2, coordinates.data(), n, block.data(), 2);
      std::vector<double> x(static_cast<std::size_t>(n));
      trajectory.state(times[0], x.data());
      for (int i = 0; i < n; ++i) {
        EXPECT_TRUE(std::isnan(x[i])) << system.name << " coordinate " << i;
        EXPECT_TRUE(std::isnan(block[static_cast<std::size_t>(i) * 2])) << system.name;
        EXPECT_TRUE(std::isfinite(block[static_cast<std::size_t>(i) * 2 + 1])) << system.name;
      }
    }
  }
  EXPECT_GT(multiPiece, 5);
}

TEST(GeneralSteering, CoincidentStatesCostNothing) {
  const Steering steering(ungradedSystems().front());
  const Eigen::Vector4d x(3, 4, 1, -1);
  const SteerResult result = steering.solve(x, x);
  EXPECT_EQ(result.tau, 0.0);
  EXPECT_EQ(result.cost, 0.0);
  EXPECT_EQ(steering.trajectory(x, x).state(0.0), Eigen::VectorXd(x));
}

TEST(GeneralSteering, TheGridBecomesUniformOnlyWhereTheSystemOscillates) {
  const auto systems = ungradedSystems();
  const GeneralSteering drag(systems[0]);
  EXPECT_TRUE(std::isinf(drag.gridSpacing()));
  const GeneralSteering springs(systems[1]);
  // The faster oscillator: omega = sqrt(4 - 0.01), period 2 pi / omega, sampled 16 times.
  EXPECT_NEAR(springs.gridSpacing(), 2 * M_PI / std::sqrt(4.0 - 0.01) / 16.0, 1e-9);
  for (long k = -50; k < 50; ++k) {
    EXPECT_LT(springs.gridTime(k), springs.gridTime(k + 1));
    EXPECT_LE(springs.gridTime(k + 1) - springs.gridTime(k), springs.gridSpacing() * (1 + 1e-12));
    EXPECT_NEAR(drag.gridTime(k + 1) / drag.gridTime(k), drag.gridRatio(), 1e-12);
  }
}

}  // namespace
}  // namespace btit::dynamics
