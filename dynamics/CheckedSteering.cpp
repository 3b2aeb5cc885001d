#include "dynamics/CheckedSteering.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/Error.h"

namespace btit::dynamics {

namespace {

std::string text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

}  // namespace

SteerResult checkedSolve(const Steering& steering, const Eigen::VectorXd& x0,
                         const Eigen::VectorXd& x1, const std::string& source) {
  const SteerResult result = steering.solve(x0, x1);
  // The terms of the problem (CheckedSteering.h): x1 - x0 and the coordinates of x0 that drive
  // others enter the cost polynomial's coefficients as quadratic forms and products. Each that
  // is not 0 must lie in [kSmallestResolvedScale, kLargestResolvedScale]: one of 1e-162 has a
  // subnormal square, which breaks the balance of the cost's terms at short durations.
  if (x0 != x1) {
    const Eigen::MatrixXd& A = steering.system().A;
    const auto& names = steering.system().stateNames;
    for (int i = 0; i < static_cast<int>(x0.size()); ++i) {
      const bool drives = A.col(i).cwiseAbs().maxCoeff() > 0.0;
      for (const double term : {x1(i) - x0(i), drives ? x0(i) : 0.0}) {
        const double size = std::abs(term);
        if (size != 0.0 && (size < kSmallestResolvedScale || size > kLargestResolvedScale)) {
          throw InputError(describeInput(
              source, names[static_cast<std::size_t>(i)],
              std::string(term == x0(i) && drives ? "start value " : "difference ") + text(term) +
                  " is outside what steering resolves: |value| in [" +
                  text(kSmallestResolvedScale) + ", " + text(kLargestResolvedScale) + "] or 0"));
        }
      }
    }
  }
  // Far apart or very fast states can take tau* or c* beyond double range; states that differ
  // below double resolution of the Gramian can come out as cost 0. Neither is an answer.
  if (!std::isfinite(result.tau) || !std::isfinite(result.cost)) {
    throw InputError(describeInput(source, "",
                                   "the optimal cost is beyond double precision (tau = " +
                                       text(result.tau) + ", cost = " + text(result.cost) + ")"));
  }
  // c* = tau* + the control effort >= tau*. Less means that the cost polynomial's terms
  // cancelled beyond double precision (states drifting at 2e6 m/s exactly into each other: terms
  // of 1e13 summing to about 1 came out as 0.984 < tau* = 1).
  if (x0 != x1 && result.cost < result.tau) {
    throw InputError(describeInput(
        source, "",
        "the optimal cost cancels beyond double precision (tau = " + text(result.tau) +
            ", cost = " + text(result.cost) + " < tau)"));
  }
  if (x0 != x1 && !(result.cost > 0.0)) {
    throw InputError(describeInput(
        source, "",
        "the states differ by less than steering resolves (cost " + text(result.cost) + ")"));
  }
  return result;
}

TrajectoryPoint checkedTrajectoryAt(const Steering& steering, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& x1, const SteerResult& result, double t,
                                    const std::string& source) {
  if (!(t >= 0.0 && t <= result.tau)) {
    throw InputError(describeInput(
        source, "t", "must be in [0, tau] = [0, " + text(result.tau) + "], got " + text(t)));
  }
  const Trajectory trajectory = steering.trajectory(x0.data(), x1.data(), result);
  TrajectoryPoint point{trajectory.state(t), trajectory.control(t)};
  if (!point.state.allFinite() || !point.control.allFinite()) {
    throw InputError(describeInput(source, "",
                                   "the optimal trajectory at t = " + text(t) +
                                       " is beyond double precision (tau = " + text(result.tau) +
                                       ")"));
  }
  return point;
}

}  // namespace btit::dynamics
