// Helpers shared by the dynamics tests: random states and an independent cost evaluation.
#pragma once

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "dynamics/LtiSystem.h"

namespace btit::testing {

/// A state drawn uniformly within the system's bounds.
Eigen::VectorXd randomState(const dynamics::LtiSystem& system, std::mt19937_64& rng);

/// cost(tau) = tau + d^T G(tau)^-1 d computed the textbook way, independently of the graded
/// closed form: G(tau) = sum_p G_p tau^p from the series of e^(As) B R^-1 B^T e^(A^T s),
/// d = x1 - e^(A tau) x0 - integral of e^(As) c, solved with a pivoting LDL^T.
class TextbookCost {
 public:
  explicit TextbookCost(const dynamics::LtiSystem& system);
  /// The cost of the optimal trajectory of duration tau.
  double operator()(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1, double tau) const;

 private:
  std::vector<Eigen::MatrixXd> expTerms_;      // A^k / k!
  std::vector<Eigen::MatrixXd> gramianTerms_;  // G_p, p = 0.. (G_0 = 0)
  Eigen::VectorXd c_;
};

}  // namespace btit::testing
