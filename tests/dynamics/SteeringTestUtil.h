// Helpers shared by the dynamics tests: random states, an independent cost evaluation and a
// brute-force optimum.
#pragma once

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "dynamics/LtiSystem.h"

namespace btit::testing {

/// A state drawn uniformly within the system's bounds.
Eigen::VectorXd randomState(const dynamics::LtiSystem& system, std::mt19937_64& rng);

/// cost(tau) = tau + d^T G(tau)^-1 d computed the textbook way, independently of the steering
/// code: for nilpotent A, G(tau) = sum_p G_p tau^p from the series of e^(As) B R^-1 B^T
/// e^(A^T s) and d = x1 - e^(A tau) x0 - integral of e^(As) c; otherwise Eigen's matrix
/// exponential of Van Loan's block matrices. Solved with a pivoting LDL^T.
class TextbookCost {
 public:
  explicit TextbookCost(const dynamics::LtiSystem& system);
  /// The cost of the optimal trajectory of duration tau.
  double operator()(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1, double tau) const;

 private:
  bool nilpotent_ = true;
  Eigen::MatrixXd A_;
  Eigen::MatrixXd BRB_;
  std::vector<Eigen::MatrixXd> expTerms_;      // A^k / k!
  std::vector<Eigen::MatrixXd> gramianTerms_;  // G_p, p = 0.. (G_0 = 0)
  Eigen::VectorXd c_;
};

/// Systems the exact polynomial method does not solve, one of each kind: planar drag, damped
/// springs with a diagonal R, drag with a constant acceleration, coupled velocities and inputs
/// with a full R, a fully actuated (nilpotent, not graded) double integrator, and unstable
/// inverted pendulums.
std::vector<dynamics::LtiSystem> ungradedSystems();

/// The optimum by brute force: TextbookCost sampled at ratio 1.01 over [low, high] and every
/// sampled local minimum refined by golden-section search. Slow (a thousand matrix
/// exponentials per decade), independent of the steering code: the tests' reference.
struct BruteForceOptimum {
  double tau = 0.0;
  double cost = 0.0;
};
BruteForceOptimum bruteForceOptimum(const TextbookCost& cost, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& x1, double low, double high);

}  // namespace btit::testing
