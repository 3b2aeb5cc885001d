#include "algorithms/kinodynamic/PositionLowerBound.h"

#include <algorithm>
#include <cmath>

namespace btit::algorithms::kinodynamic {

namespace {

// True when A = [[0, I], [0, 0]], B = [[0], [D]] with D diagonal and invertible, and c = 0.
bool isDoubleIntegrator(const dynamics::LtiSystem& system) {
  const int k = system.positionDimension;
  const int n = system.stateDimension();
  if (n != 2 * k || system.inputDimension() != k) {
    return false;
  }
  if (system.c.size() == n && system.c.cwiseAbs().maxCoeff() != 0.0) {
    return false;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double expected = (i < k && j == i + k) ? 1.0 : 0.0;
      if (system.A(i, j) != expected) {
        return false;
      }
    }
    for (int j = 0; j < k; ++j) {
      const bool diagonal = i == j + k;
      if (diagonal ? system.B(i, j) == 0.0 : system.B(i, j) != 0.0) {
        return false;
      }
    }
  }
  return true;
}

// A position coordinate i whose only dynamics is p_i' = v_j, v_j' = b u_c, with input c driving
// nothing else and no offset: a double-integrator axis inside a larger system (the
// quadrotor's z). Returns false otherwise.
bool doubleIntegratorAxis(const dynamics::LtiSystem& system, int i, int& velocity, int& input) {
  const int n = system.stateDimension();
  const bool hasOffset = system.c.size() == n;
  velocity = -1;
  for (int j = 0; j < n; ++j) {
    if (system.A(i, j) == 0.0) {
      continue;
    }
    if (velocity >= 0 || system.A(i, j) != 1.0) {
      return false;
    }
    velocity = j;
  }
  if (velocity < system.positionDimension || system.B.row(i).cwiseAbs().maxCoeff() != 0.0) {
    return false;
  }
  if (system.A.row(velocity).cwiseAbs().maxCoeff() != 0.0) {
    return false;
  }
  if (hasOffset && (system.c(i) != 0.0 || system.c(velocity) != 0.0)) {
    return false;
  }
  input = -1;
  for (int c = 0; c < system.inputDimension(); ++c) {
    if (system.B(velocity, c) == 0.0) {
      continue;
    }
    if (input >= 0) {
      return false;
    }
    input = c;
  }
  if (input < 0) {
    return false;
  }
  for (int row = 0; row < n; ++row) {
    if (row != velocity && system.B(row, input) != 0.0) {
      return false;
    }
  }
  return true;
}

}  // namespace

PositionLowerBound::PositionLowerBound(const dynamics::LtiSystem& system)
    : positionDimension_(system.positionDimension) {
  if (!isDoubleIntegrator(system)) {
    // Fall back to the double-integrator axes: for each, the 1D problem along that axis alone
    // is a relaxation, with u^T R u >= u_c^2 / (R^-1)_cc (the minimum over the other inputs).
    const Eigen::MatrixXd rInverse = system.R.inverse();
    for (int i = 0; i < system.positionDimension; ++i) {
      int velocity = 0;
      int input = 0;
      if (!doubleIntegratorAxis(system, i, velocity, input)) {
        continue;
      }
      const double gain = system.B(velocity, input);
      Axis axis;
      axis.position = i;
      axis.speed = std::max(std::abs(system.lower(velocity)), std::abs(system.upper(velocity)));
      axis.energyWeight = 1.0 / (gain * gain * rInverse(input, input));
      if (axis.energyWeight > 0.0) {
        axes_.push_back(axis);
      }
    }
    informative_ = !axes_.empty();
    return;
  }
  const int k = system.positionDimension;
  double speedSquared = 0.0;
  for (int i = k; i < 2 * k; ++i) {
    const double largest = std::max(std::abs(system.lower(i)), std::abs(system.upper(i)));
    speedSquared += largest * largest;
  }
  // With acceleration a = D u, u^T R u = a^T (D^-1 R D^-1) a >= lambda_min |a|^2.
  Eigen::MatrixXd dInverse = Eigen::MatrixXd::Zero(k, k);
  for (int j = 0; j < k; ++j) {
    dInverse(j, j) = 1.0 / system.B(j + k, j);
  }
  const Eigen::MatrixXd weighted = dInverse * system.R * dInverse;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 *
                                                             (weighted + weighted.transpose()));
  energyWeight_ = eigen.eigenvalues().minCoeff();
  speed_ = std::sqrt(speedSquared);
  informative_ = energyWeight_ > 0.0;
}

double PositionLowerBound::ofDistance(double d) const {
  if (!informative_ || !axes_.empty()) {
    return 0.0;
  }
  return relaxedCost(d, speed_, energyWeight_);
}

double PositionLowerBound::relaxedCost(double d, double v, double k) {
  if (!(d > 0.0)) {
    return 0.0;
  }
  // f(T) = T + 12 k (d - V T)^2 / T^3 is convex on (0, d / V]; its minimiser is the root of
  // h(T) = T^4 - 12 k (d - V T)(3 d - V T), which is increasing there (h(0) < 0 < h(d / V)).
  // Safeguarded Newton: a Newton step that leaves the bracket is replaced by bisection. AIT*
  // evaluates this millions of times, so it converges in a handful of steps, not 60.
  const auto h = [&](double t) {
    return t * t * t * t - 12.0 * k * (d - v * t) * (3.0 * d - v * t);
  };
  const auto slope = [&](double t) {
    return 4.0 * t * t * t + 12.0 * k * v * (4.0 * d - 2.0 * v * t);
  };
  double low = 0.0;
  double high = v > 0.0 ? d / v : 2.0 * std::pow(36.0 * k * d * d, 0.25);
  while (h(high) < 0.0) {
    high *= 2.0;
  }
  double t = high;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double value = h(t);
    if (value == 0.0) {
      break;
    }
    (value < 0.0 ? low : high) = t;
    double next = t - value / slope(t);
    if (!(next > low && next < high)) {
      next = 0.5 * (low + high);
    }
    if (std::abs(next - t) <= 1e-14 * t) {
      t = next;
      break;
    }
    t = next;
  }
  const double slack = std::max(d - v * t, 0.0);
  const double value = t + 12.0 * k * slack * slack / (t * t * t);
  // f at an approximate minimiser overestimates the minimum by a second-order amount; the
  // factor keeps the bound on the admissible side of rounding.
  return value * (1.0 - 1e-9);
}

double PositionLowerBound::operator()(const double* x0, const double* x1) const {
  if (!informative_) {
    return 0.0;
  }
  if (!axes_.empty()) {
    // A maximum of consistent symmetric bounds is consistent and symmetric.
    double best = 0.0;
    for (const auto& axis : axes_) {
      const double d = std::abs(x1[axis.position] - x0[axis.position]);
      best = std::max(best, relaxedCost(d, axis.speed, axis.energyWeight));
    }
    return best;
  }
  double squared = 0.0;
  for (int i = 0; i < positionDimension_; ++i) {
    const double delta = x1[i] - x0[i];
    squared += delta * delta;
  }
  return ofDistance(std::sqrt(squared));
}

}  // namespace btit::algorithms::kinodynamic
