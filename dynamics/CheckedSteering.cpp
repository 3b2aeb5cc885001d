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
  // The cost polynomial's coefficients are quadratic forms in x1 - x0 and in the coordinates of
  // x0 that drive others (velocities, angles, rates). When all of these are below
  // kSmallestResolvedScale their products lose precision to underflow (1e-154 squared is
  // subnormal) and the optimum found is no longer the optimum.
  double scale = (x1 - x0).cwiseAbs().maxCoeff();
  const Eigen::MatrixXd& A = steering.system().A;
  for (int j = 0; j < static_cast<int>(A.cols()); ++j) {
    if (A.col(j).cwiseAbs().maxCoeff() > 0.0) scale = std::max(scale, std::abs(x0(j)));
  }
  if (x0 != x1 && scale < kSmallestResolvedScale) {
    throw InputError(describeInput(source, "",
                                   "the states differ by less than steering resolves (largest "
                                   "difference or drift term " +
                                       text(scale) + ", below " + text(kSmallestResolvedScale) +
                                       ")"));
  }
  // Far apart or very fast states can take tau* or c* beyond double range; states that differ
  // below double resolution of the Gramian can come out as cost 0. Neither is an answer.
  if (!std::isfinite(result.tau) || !std::isfinite(result.cost)) {
    throw InputError(describeInput(source, "",
                                   "the optimal cost is beyond double precision (tau = " +
                                       text(result.tau) + ", cost = " + text(result.cost) + ")"));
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
