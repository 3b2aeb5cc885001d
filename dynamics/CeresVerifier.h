// An independent numerical solution of the steering problem, used to verify the closed form.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "dynamics/LtiSystem.h"

namespace btit::dynamics {

/// Settings of the direct transcription.
struct VerifierOptions {
  int intervals = 40;  ///< Control knots - 1; controls are piecewise linear between knots.
  /// Durations the multi-start tries first (s); the best local optimum wins.
  std::vector<double> initialDurations = {0.3, 1.0, 3.0, 8.0, 20.0};
  double minimumDuration = 1e-3;  ///< Bounds on the duration (s) that Ceres may explore.
  double maximumDuration = 1e3;
};

/// The best trajectory Ceres found.
struct VerifierResult {
  double tau = 0.0;            ///< Duration (s).
  double cost = 0.0;           ///< tau + integral of u^T R u, integrated exactly.
  double terminalError = 0.0;  ///< max |x(tau) - x1| of the transcribed trajectory.
  Eigen::MatrixXd controls;    ///< m x (intervals + 1) control knots.
};

/// Solves min tau + integral(u^T R u) s.t. x' = A x + B u + c, x(0) = x0, x(tau) = x1 by
/// direct transcription: piecewise-linear controls at N + 1 knots, the dynamics integrated
/// exactly per interval (Eigen's matrix exponential of the augmented system, for any A) and
/// imposed as equality constraints, free duration. Ceres minimises over the
/// log-duration from several starts; for each duration the knots are the exact minimiser of
/// the transcribed quadratic program (variable projection). A joint (duration, knots) problem
/// with a penalised terminal constraint stalled in Levenberg-Marquardt on the quadrotor.
/// Knows nothing of the closed-form steering: it is the independent check.
VerifierResult solveSteeringNumerically(const LtiSystem& system, const Eigen::VectorXd& x0,
                                        const Eigen::VectorXd& x1,
                                        const VerifierOptions& options = {});

}  // namespace btit::dynamics
