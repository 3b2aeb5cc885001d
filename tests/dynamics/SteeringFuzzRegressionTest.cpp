// Findings of the steering fuzz target (tests/fuzz/README.md), one named test each; the
// crashing inputs themselves are replayed from tests/fuzz/regressions/steering/.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/Error.h"
#include "dynamics/CheckedSteering.h"
#include "dynamics/Steering.h"

namespace btit::dynamics {
namespace {

// The optimum from x0 to x1 must be (tau, cost) and no neighbouring duration cheaper.
void expectOptimum(const std::string& system, const Eigen::VectorXd& x0, const Eigen::VectorXd& x1,
                   double tau, double cost) {
  const Steering steering(makeSystem(system));
  const SteerResult result = steering.solve(x0, x1);
  EXPECT_NEAR(result.tau, tau, 1e-9 * tau);
  EXPECT_NEAR(result.cost, cost, 1e-9 * cost);
  for (const double factor : {0.5, 0.99, 1.01, 2.0}) {
    EXPECT_GE(steering.costAt(x0.data(), x1.data(), factor * result.tau),
              result.cost * (1.0 - 1e-12));
  }
}

// A double-integrator start that moves at speed v along y, a negligible distance from the goal
// at rest: cost(tau) = tau + 4 v^2 / tau + O(distance), so tau* = 2 |v| and c* = 4 |v|.
void expectClosedFormOptimum(const Eigen::VectorXd& x0, double v) {
  expectOptimum("double_integrator_2d", x0, Eigen::VectorXd::Zero(4), 2.0 * std::abs(v),
                4.0 * std::abs(v));
}

// crash-4467f7bb: 3.6e-217 m from the goal at 1.3e5 m/s. The position term of the cost
// polynomial underflows, root isolation gets the cubic stationarity polynomial on Cauchy's
// bracket [0, 1e150], and its root near 1e-75 was out of reach of 400 halvings from 0: tau* came
// out as 1e110 s (c* = 7.6e110). A bracket from 0 now starts at the lower root bound.
TEST(SteeringFuzzRegression, RootFarBelowABracketStartingAtZero) {
  Eigen::VectorXd x0(4);
  x0 << 3.6402095137593002e-217, 6.4758172331703867e-318, 129024.04711818695, 0.0;
  expectClosedFormOptimum(x0, 129024.04711818695);
}

// crash-4ee2ab55: 3e-300 m from the goal at 7.8e79 m/s. Newton on the (quadratic-dominated)
// stationarity polynomial halved x exactly at every step, which the slow-step test (shrinking by
// less than half) never caught, so 400 steps from 1 ended near 1e-120 instead of the root near
// 1e-153; and the critical points' discriminant (a coefficient of 1e306 squared) overflowed.
TEST(SteeringFuzzRegression, NewtonHalvingTowardsARootManyDecadesAway) {
  Eigen::VectorXd x0(4);
  x0 << 1.0864618449761463e-310, 2.9864976937018749e-300, 3.6758261477719788e-307,
      7.8274547145726169e+79;
  expectClosedFormOptimum(x0, 7.8274547145726169e+79);
}

// crash-c89cb7cd: quadrotor states a few 1e-300 apart. tau* and c* are finite, but the control
// at t = 0 (of order distance / tau*^5) is beyond double range; `btit steer --at 0` printed it.
// checkedTrajectoryAt refuses such a point as bad input (`btit steer` exits with status 2).
TEST(SteeringFuzzRegression, TrajectoryPointBeyondDoubleRangeIsRefused) {
  const Steering steering(makeSystem("linearized_quadrotor"));
  Eigen::VectorXd x0(10);
  Eigen::VectorXd x1(10);
  x0 << 0.0, 2.0755500155532431e-317, 2.9840565810449142e-315, 0.0, 1.791358289993493e-307,
      2.7516420536594796e-135, 0.0, 1.4754501984055409e-314, 0.0, 0.0;
  x1 << 0.0, 6.3659873728958169e-314, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  // checkedSolve refuses the pair now (its scale, 2.8e-135, is below kSmallestResolvedScale);
  // the trajectory point of the unchecked optimum is refused on its own.
  EXPECT_THROW(checkedSolve(steering, x0, x1, "pair"), InputError);
  const SteerResult result = steering.solve(x0, x1);
  EXPECT_THROW(checkedTrajectoryAt(steering, x0, x1, result, 0.0, "pair"), InputError);
  // An ordinary pair still answers.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(10);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(10);
  b(0) = 3.0;
  const SteerResult ordinary = checkedSolve(steering, a, b, "pair");
  const TrajectoryPoint point = checkedTrajectoryAt(steering, a, b, ordinary, 0.0, "pair");
  EXPECT_TRUE(point.state.isApprox(a));
}

// crash-62a757cf (found after the lower bracket bound of crash-4467f7bb): a velocity change
// of 9.8e-72 m/s with every other difference below 1e-154. The quartic's small roots lie where its
// terms are subnormal; the convex-side Newton iteration reached the real root, but a step below x's
// resolution was taken for a step out of the bracket and bisected geometrically with sqrt(lo * hi),
// which underflowed to 0 for [1e-323, 1e-71]: the search restarted at 0 and stopped on a subnormal
// "root" near 3e-91 (c* = 3.5e-52, 1e19 times the optimum 3.9e-71).
TEST(SteeringFuzzRegression, GeometricBisectionOfATinyBracketDoesNotUnderflow) {
  Eigen::VectorXd x0(4);
  Eigen::VectorXd x1(4);
  x0 << 6.0134700169990261e-154, 6.0134700169990685e-154, 1.4916682803029024e-154,
      6.0134700263763439e-154;
  x1 << 6.0134700282865153e-154, 6.0134700169990685e-154, 9.7941060349615721e-72,
      2.0522684006491498e-289;
  const double dv = 9.7941060349615721e-72 - 1.4916682803029024e-154;
  expectOptimum("double_integrator_2d", x0, x1, 2.0 * dv, 4.0 * dv);
}

// crash-cde956bc (found while fixing the above): a flat Newton step (f' = 0 at a point where
// the quadrotor's stationarity polynomial is -1) leaves x unchanged; it must bisect, not be
// taken for convergence. Subnormal offsets must not change the clean answer.
TEST(SteeringFuzzRegression, FlatNewtonStepIsNotConvergence) {
  const Steering steering(makeSystem("linearized_quadrotor"));
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(10);
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(10);
  x1(3) = 0.5;
  const SteerResult clean = steering.solve(x0, x1);
  x0(2) = 2.0722615146145237e-317;
  x0(9) = 1.1125369292536007e-308;
  x1(0) = -4.6289875477761014e-299;
  x1(1) = 5.9441037851160372e-320;
  expectOptimum("linearized_quadrotor", x0, x1, clean.tau, clean.cost);
}

// crash-77010b2f and crash-dc2942c1: differences and velocities below 1e-153 (all of them, or
// only a position difference of 1e-162 beside a velocity change of 8e-96): cost coefficients
// are subnormal and the optimum found is not the optimum. checkedSolve (what
// `btit steer` answers) refuses them as unresolvable.
TEST(SteeringFuzzRegression, StatesBelowTheResolvedScaleAreRefused) {
  const Steering steering(makeSystem("double_integrator_2d"));
  Eigen::VectorXd x0(4);
  Eigen::VectorXd x1(4);
  x0 << 6.013470016999026e-154, 6.013470016999068e-154, 1.4916682803029024e-154,
      6.013470026376344e-154;
  x1 << 6.013470028286515e-154, 6.013470016999068e-154, 6.013470016999068e-154,
      2.052268400649137e-289;
  EXPECT_THROW(checkedSolve(steering, x0, x1, "pair"), InputError);
  // One such term is enough; the same pair without it is answered.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(4);
  b(2) = 1.0;
  EXPECT_GT(checkedSolve(steering, a, b, "pair").cost, 0.0);
  b(0) = 1e-162;
  EXPECT_THROW(checkedSolve(steering, a, b, "pair"), InputError);
}

// crash-120ecdfe: quadrotor angles of -1.4e86 rad. c* (1e274) is near overflow, and a duration
// 1% longer was 3% cheaper: the scaled stationarity polynomial had lost its precision.
// checkedSolve refuses terms above kLargestResolvedScale.
TEST(SteeringFuzzRegression, StatesAboveTheResolvedScaleAreRefused) {
  const Steering steering(makeSystem("linearized_quadrotor"));
  Eigen::VectorXd x0(10);
  Eigen::VectorXd x1(10);
  x0 << 0.0, 1.2497855235478273e-221, 1.2497855238365512e-221, 2.2855476776616065e-320,
      3.7771722591607459e-312, 3.4821951026877377e-310, -1.3844554999063466e+86,
      -1.3847039131409743e+86, -1.3847039131409743e+86, 8.9190839063843227e-146;
  x1 << 2.8925962666695119e-135, 2.1729236963989599e-311, -1.8596328611804641e-35,
      -5.3623927283159493e-35, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  EXPECT_THROW(checkedSolve(steering, x0, x1, "pair"), InputError);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(10);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(10);
  b(0) = 1.0;
  a(6) = 1e51;  // a roll angle beyond kLargestResolvedScale
  EXPECT_THROW(checkedSolve(steering, a, b, "pair"), InputError);
  a(6) = 0.5;
  EXPECT_GT(checkedSolve(steering, a, b, "pair").cost, 0.0);
  // Equal states are answered at any scale: their optimum is exactly 0.
  EXPECT_EQ(checkedSolve(steering, x0, x0, "pair").cost, 0.0);
}

// crash-65b62c4f: states drifting at 2.26e6 m/s exactly into each other in tau = 1 s. The cost
// polynomial's terms (1e13) cancel to about 1 and came out as c* = 0.984 < tau* = 1, which no
// trajectory costs. checkedSolve refuses a cost below tau*.
TEST(SteeringFuzzRegression, CostBelowTauIsRefused) {
  const Steering steering(makeSystem("double_integrator_2d"));
  Eigen::VectorXd x0(4);
  Eigen::VectorXd x1(4);
  x0 << 2.3763653171290597e-212, -2.9769054565245296e-309, 2261634.5098038912, 2261634.5098039214;
  x1 << 2261634.5098039214, 2261634.5098039214, 2261634.5098039214, 2261634.5098039214;
  const SteerResult raw = steering.solve(x0, x1);
  if (raw.cost < raw.tau) {
    EXPECT_THROW(checkedSolve(steering, x0, x1, "pair"), InputError);
  } else {
    const SteerResult checked = checkedSolve(steering, x0, x1, "pair");
    EXPECT_GE(checked.cost, checked.tau);
  }
}

}  // namespace
}  // namespace btit::dynamics
