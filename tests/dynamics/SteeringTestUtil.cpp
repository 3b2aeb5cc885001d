#include "SteeringTestUtil.h"

namespace btit::testing {

Eigen::VectorXd randomState(const dynamics::LtiSystem& system, std::mt19937_64& rng) {
  Eigen::VectorXd x(system.stateDimension());
  for (int i = 0; i < x.size(); ++i) {
    std::uniform_real_distribution<double> coordinate(system.lower(i), system.upper(i));
    x(i) = coordinate(rng);
  }
  return x;
}

TextbookCost::TextbookCost(const dynamics::LtiSystem& system) : c_(system.c) {
  const int n = system.stateDimension();
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k <= n && power.cwiseAbs().maxCoeff() > 0.0; ++k) {
    expTerms_.push_back(power);
    power = power * system.A / static_cast<double>(k + 1);
  }
  const Eigen::MatrixXd BRB = system.B * system.R.inverse() * system.B.transpose();
  gramianTerms_.assign(2 * expTerms_.size(), Eigen::MatrixXd::Zero(n, n));
  for (std::size_t a = 0; a < expTerms_.size(); ++a) {
    for (std::size_t b = 0; b < expTerms_.size(); ++b) {
      const std::size_t p = a + b + 1;
      gramianTerms_[p] += expTerms_[a] * BRB * expTerms_[b].transpose() / static_cast<double>(p);
    }
  }
}

double TextbookCost::operator()(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1,
                                double tau) const {
  const Eigen::Index n = x0.size();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t p = gramianTerms_.size(); p-- > 0;) G = G * tau + gramianTerms_[p];
  Eigen::VectorXd drift = Eigen::VectorXd::Zero(n);
  double tauPower = 1.0;
  for (std::size_t a = 0; a < expTerms_.size(); ++a) {
    drift += expTerms_[a] * (x0 * tauPower + c_ * (tauPower * tau / (a + 1.0)));
    tauPower *= tau;
  }
  const Eigen::VectorXd d = x1 - drift;
  return tau + d.dot(G.ldlt().solve(d));
}

}  // namespace btit::testing
