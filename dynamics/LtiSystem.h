// Linear time-invariant control-affine systems x' = A x + B u + c with quadratic control cost.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "common/Registry.h"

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

/// One registered system: the single place a model is made known by name (docs/EXTENDING.md,
/// "A system"). makeSystem, a problem file's `"system": NAME`, `btit list systems`,
/// dynamics/builtin_systems.json (scripts/sync-components.py), the docs' table and the steering
/// tests over every model (`AllModels/*`) all read the registry.
struct SystemEntry {
  std::string name;     ///< The name a problem file gives as "system", e.g. "double_integrator_2d".
  std::string summary;  ///< One line for listings: what it models and where it comes from.
  std::function<LtiSystem()> create;  ///< Builds it with its default state bounds; named name.
};

/// The registry: the built-in models (dynamics/Models.cpp), then those a program added with
/// registerSystem, in listing order.
const Registry<SystemEntry>& systems();

/// Adds a model to the registry; a program that extends btit calls it before it reads any
/// problem file. Throws InputError when the name is taken or not one word, or when create()
/// does not build a valid system (LtiSystem::validate) of that name.
void registerSystem(SystemEntry entry);

/// The registered model of that name. Throws InputError for an unknown name, listing the known.
LtiSystem makeSystem(const std::string& name);

/// Names of the registered models, in listing order.
std::vector<std::string> systemNames();

}  // namespace btit::dynamics
