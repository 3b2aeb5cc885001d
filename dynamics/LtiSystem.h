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
  /// finite, R is not symmetric positive definite, (A, B) is not controllable (the
  /// Popov-Belevitch-Hautus test with kControllabilityTolerance), or a lower bound exceeds its
  /// upper bound.
  void validate() const;
};

/// The controllability index of (A, B): the smallest k with rank [B, AB, ..., A^(k-1) B] = n,
/// the depth of the system's chains of integrators (2 for a double integrator, 3 for a triple
/// integrator, 4 for the linearized quadrotor). Columns are normalised and the rank taken with
/// kControllabilityTolerance relative to the largest singular value. n + 1 if uncontrollable.
int controllabilityIndex(const LtiSystem& system);

/// (A, B) counts as uncontrollable when, at some eigenvalue lambda of A, the smallest singular
/// value of [A - lambda I, B] is at most this times the largest singular value of [A, B].
inline constexpr double kControllabilityTolerance = 1e-9;

/// One built-in model: the entry of the table every list of systems derives from (makeSystem,
/// `btit plan --list-systems`, dynamics/builtin_systems.json, the docs' table, the tests).
struct BuiltinSystem {
  const char* name;         ///< The name a problem file gives as "system".
  const char* description;  ///< One line: what it models and where it comes from.
  LtiSystem (*make)();      ///< Builds it, with the paper's state bounds.
};

/// The built-in models (dynamics/Models.cpp), in a stable order.
const std::vector<BuiltinSystem>& builtinSystems();

/// The built-in model of that name. Throws InputError for an unknown name, listing the known.
LtiSystem makeSystem(const std::string& name);

/// Names of the built-in models, in the table's order.
std::vector<std::string> systemNames();

}  // namespace btit::dynamics
