#include "SteeringTestUtil.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace btit::testing {

Eigen::VectorXd randomState(const dynamics::LtiSystem& system, std::mt19937_64& rng) {
  Eigen::VectorXd x(system.stateDimension());
  for (int i = 0; i < x.size(); ++i) {
    std::uniform_real_distribution<double> coordinate(system.lower(i), system.upper(i));
    x(i) = coordinate(rng);
  }
  return x;
}

TextbookCost::TextbookCost(const dynamics::LtiSystem& system)
    : A_(system.A), BRB_(system.B * system.R.inverse() * system.B.transpose()), c_(system.c) {
  const int n = system.stateDimension();
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k <= n; ++k) power = power * system.A;
  nilpotent_ = power.cwiseAbs().maxCoeff() == 0.0;
  if (!nilpotent_) return;
  power = Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k <= n && power.cwiseAbs().maxCoeff() > 0.0; ++k) {
    expTerms_.push_back(power);
    power = power * system.A / static_cast<double>(k + 1);
  }
  gramianTerms_.assign(2 * expTerms_.size(), Eigen::MatrixXd::Zero(n, n));
  for (std::size_t a = 0; a < expTerms_.size(); ++a) {
    for (std::size_t b = 0; b < expTerms_.size(); ++b) {
      const std::size_t p = a + b + 1;
      gramianTerms_[p] += expTerms_[a] * BRB_ * expTerms_[b].transpose() / static_cast<double>(p);
    }
  }
}

double TextbookCost::operator()(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1,
                                double tau) const {
  const Eigen::Index n = x0.size();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd drift = Eigen::VectorXd::Zero(n);
  if (nilpotent_) {
    for (std::size_t p = gramianTerms_.size(); p-- > 0;) G = G * tau + gramianTerms_[p];
    double tauPower = 1.0;
    for (std::size_t a = 0; a < expTerms_.size(); ++a) {
      drift += expTerms_[a] * (x0 * tauPower + c_ * (tauPower * tau / (a + 1.0)));
      tauPower *= tau;
    }
  } else {
    // Van Loan: exp([[-A, Q], [0, A^T]] tau) = [[., F], [0, e^(A^T tau)]], G = e^(A tau) F;
    // exp([[A, c], [0, 0]] tau) = [[e^(A tau), integral of e^(As) c], [0, 1]].
    Eigen::MatrixXd block = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    block.topLeftCorner(n, n) = -A_;
    block.topRightCorner(n, n) = BRB_;
    block.bottomRightCorner(n, n) = A_.transpose();
    const Eigen::MatrixXd scaled = block * tau;
    const Eigen::MatrixXd E = scaled.exp();
    const Eigen::MatrixXd phi = E.bottomRightCorner(n, n).transpose();
    G = phi * E.topRightCorner(n, n);
    Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
    augmented.topLeftCorner(n, n) = A_;
    augmented.topRightCorner(n, 1) = c_;
    const Eigen::MatrixXd scaledAugmented = augmented * tau;
    const Eigen::MatrixXd F = scaledAugmented.exp();
    drift = phi * x0 + F.topRightCorner(n, 1);
  }
  const Eigen::VectorXd d = x1 - drift;
  return tau + d.dot(G.ldlt().solve(d));
}

BruteForceOptimum bruteForceOptimum(const TextbookCost& cost, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& x1, double low, double high) {
  std::vector<double> times;
  std::vector<double> costs;
  for (double t = low; t <= high * 1.01; t *= 1.01) {
    times.push_back(t);
    costs.push_back(cost(x0, x1, t));
  }
  BruteForceOptimum best{0.0, std::numeric_limits<double>::infinity()};
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (costs[k] < best.cost) best = {times[k], costs[k]};
    if (k == 0 || k + 1 == times.size() || costs[k] > costs[k - 1] || costs[k] > costs[k + 1]) {
      continue;
    }
    double a = times[k - 1];
    double b = times[k + 1];
    constexpr double golden = 0.3819660112501051;
    double m1 = a + golden * (b - a);
    double m2 = b - golden * (b - a);
    double c1 = cost(x0, x1, m1);
    double c2 = cost(x0, x1, m2);
    for (int iteration = 0; iteration < 60; ++iteration) {
      if (c1 < c2) {
        b = m2;
        m2 = m1;
        c2 = c1;
        m1 = a + golden * (b - a);
        c1 = cost(x0, x1, m1);
      } else {
        a = m1;
        m1 = m2;
        c1 = c2;
        m2 = b - golden * (b - a);
        c2 = cost(x0, x1, m2);
      }
    }
    const double t = 0.5 * (a + b);
    const double value = cost(x0, x1, t);
    if (value < best.cost) best = {t, value};
  }
  return best;
}

namespace {

// A planar double integrator [px, py, vx, vy] with the given extra terms; positions in
// [0, 10], velocities in [-2, 2].
dynamics::LtiSystem planar(const std::string& name) {
  dynamics::LtiSystem s;
  s.name = name;
  s.A = Eigen::MatrixXd::Zero(4, 4);
  s.A(0, 2) = 1.0;
  s.A(1, 3) = 1.0;
  s.B = Eigen::MatrixXd::Zero(4, 2);
  s.B(2, 0) = 1.0;
  s.B(3, 1) = 1.0;
  s.c = Eigen::VectorXd::Zero(4);
  s.R = Eigen::MatrixXd::Identity(2, 2);
  s.lower = Eigen::Vector4d(0, 0, -2, -2);
  s.upper = Eigen::Vector4d(10, 10, 2, 2);
  s.stateNames = {"px", "py", "vx", "vy"};
  s.positionDimension = 2;
  return s;
}

}  // namespace

std::vector<dynamics::LtiSystem> ungradedSystems() {
  std::vector<dynamics::LtiSystem> systems;
  dynamics::LtiSystem drag = planar("drag");  // v' = u - 0.5 v
  drag.A(2, 2) = drag.A(3, 3) = -0.5;
  systems.push_back(drag);
  dynamics::LtiSystem springs = planar("springs");  // two damped oscillators, omega 2 and 1
  springs.A(2, 0) = -4.0;
  springs.A(2, 2) = -0.2;
  springs.A(3, 1) = -1.0;
  springs.A(3, 3) = -0.1;
  springs.R = Eigen::Vector2d(0.5, 2.0).asDiagonal();
  springs.lower = Eigen::Vector4d(-2, -2, -2, -2);
  springs.upper = Eigen::Vector4d(2, 2, 2, 2);
  systems.push_back(springs);
  dynamics::LtiSystem falling = drag;  // drag and a constant acceleration (gravity on y)
  falling.name = "falling";
  falling.c(3) = -2.0;
  systems.push_back(falling);
  dynamics::LtiSystem coupled = planar("coupled");  // coupled inputs and velocities, full R
  coupled.A(2, 2) = -0.3;
  coupled.A(3, 3) = 0.2;
  coupled.A(2, 3) = 0.4;
  coupled.B << 0, 0, 0, 0, 1, 0.5, 0.2, 1;
  coupled.R << 2, 0.3, 0.3, 1;
  systems.push_back(coupled);
  dynamics::LtiSystem actuated = planar("fully_actuated");  // nilpotent but not graded
  actuated.B = Eigen::MatrixXd::Identity(4, 4);
  actuated.R = 0.3 * Eigen::MatrixXd::Identity(4, 4);
  systems.push_back(actuated);
  dynamics::LtiSystem pendulum = planar("inverted_pendulums");  // unstable: eigenvalues +-1.41, +-1
  pendulum.A(2, 0) = 2.0;
  pendulum.A(3, 1) = 1.0;
  pendulum.lower = Eigen::Vector4d(-0.5, -0.5, -0.5, -0.5);
  pendulum.upper = Eigen::Vector4d(0.5, 0.5, 0.5, 0.5);
  systems.push_back(pendulum);
  return systems;
}

}  // namespace btit::testing
