// Linear time-invariant control-affine systems x' = A x + B u + c with quadratic control cost.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace btit::dynamics {

/// A linear time-invariant system x' = A x + B u + c with trajectory cost
/// integral of (1 + u^T R u) dt (the paper, Eq. 3), state bounds and coordinate names.
struct LtiSystem {
  std::string name;                     ///< Registry name, e.g. "double_integrator_2d".
  Eigen::MatrixXd A;                    ///< n x n drift matrix.
  Eigen::MatrixXd B;                    ///< n x m input matrix.
  Eigen::VectorXd c;                    ///< n offset vector (zero for the built-in models).
  Eigen::MatrixXd R;                    ///< m x m symmetric positive-definite control weight.
  Eigen::VectorXd lower;                ///< n lower state bounds.
  Eigen::VectorXd upper;                ///< n upper state bounds.
  std::vector<std::string> stateNames;  ///< n coordinate names, e.g. "px", "vx".
  int positionDimension = 0;  ///< The first positionDimension coordinates are the position.

  /// Number of state coordinates n.
  int stateDimension() const { return static_cast<int>(A.rows()); }
  /// Number of inputs m.
  int inputDimension() const { return static_cast<int>(B.cols()); }

  /// Throws InputError naming the offending field when the shapes disagree, an entry is not
  /// finite, R is not symmetric positive definite, (A, B) is not controllable, A is not
  /// nilpotent, or a lower bound exceeds its upper bound.
  void validate() const;
};

/// The built-in models of docs/ARCHITECTURE.md, looked up by name: "double_integrator_2d",
/// "double_integrator_3d", "linearized_quadrotor". Throws InputError for an unknown name.
LtiSystem makeSystem(const std::string& name);

/// Names accepted by makeSystem, in a stable order.
std::vector<std::string> systemNames();

}  // namespace btit::dynamics
