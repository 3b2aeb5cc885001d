// The steering answer a user is shown: solve() with the checks that make its result an answer
// (finite, and positive for different states). `btit steer` and the steering fuzz target use it.
#pragma once

#include <Eigen/Core>
#include <string>

#include "dynamics/Steering.h"

namespace btit::dynamics {

/// Range of the terms of a steering problem that checkedSolve answers: each difference x1 - x0
/// and each coordinate of x0 that drives others (velocities, angles, rates) must be 0 or of a
/// magnitude in [kSmallestResolvedScale, kLargestResolvedScale]. Below, the cost polynomial's
/// coefficients (quadratic forms in those terms: 1e-200 at 1e-100) approach the subnormal range
/// (below 2.2e-308) and lose precision; above, the root isolation's scaled polynomial (powers
/// of the terms up to the 10th for the quadrotor) approaches overflow. The bounds are the fuzz
/// target's findings (tests/fuzz/README.md) made safe with a margin; real problems have terms
/// between 1e-9 and 1e3.
inline constexpr double kSmallestResolvedScale = 1e-100;
inline constexpr double kLargestResolvedScale = 1e50;

/// Solves the steering problem from x0 to x1 and checks the result. Throws InputError (source
/// names the input, e.g. "--from 0,0,0,0 --to 1,0,0,0") when a state has the wrong length or a
/// non-finite entry, when a term of the problem is outside [kSmallestResolvedScale,
/// kLargestResolvedScale] (and not 0), when c* < tau* (its terms cancelled beyond double
/// precision), when tau* or c* is beyond double range, or when two different states got cost 0.
/// Otherwise tau* and c* are finite, and c* >= tau* > 0 unless x0 == x1, where both are 0.
SteerResult checkedSolve(const Steering& steering, const Eigen::VectorXd& x0,
                         const Eigen::VectorXd& x1, const std::string& source);

/// The state and control at time t of the optimal trajectory of a checked result.
struct TrajectoryPoint {
  Eigen::VectorXd state;    ///< x(t), n values.
  Eigen::VectorXd control;  ///< u(t), m values.
};

/// x(t) and u(t) on the optimal trajectory from x0 to x1 (result from checkedSolve). Throws
/// InputError naming source when t is outside [0, tau*] or when x(t) or u(t) is beyond double
/// range (states far apart on a very short duration: the control scales as 1 / tau*^w).
TrajectoryPoint checkedTrajectoryAt(const Steering& steering, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& x1, const SteerResult& result, double t,
                                    const std::string& source);

}  // namespace btit::dynamics
