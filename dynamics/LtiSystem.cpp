#include "dynamics/LtiSystem.h"

#include <cmath>
#include <sstream>

#include "common/Error.h"

namespace btit::dynamics {

namespace {

std::string shapeOf(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

[[noreturn]] void fail(const LtiSystem& s, const std::string& field, const std::string& what) {
  throw InputError(describeInput("system '" + s.name + "'", field, what));
}

void requireShape(const LtiSystem& s, const char* field, const Eigen::MatrixXd& m,
                  Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    fail(s, field,
         "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, got " +
             shapeOf(m));
  }
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j))) {
        std::ostringstream value;
        value << m(i, j);
        fail(s, std::string(field) + "(" + std::to_string(i) + "," + std::to_string(j) + ")",
             "must be finite, got " + value.str());
      }
    }
  }
}

}  // namespace

void LtiSystem::validate() const {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  if (n < 1) fail(*this, "A", "must have at least one row, got " + shapeOf(A));
  if (m < 1) fail(*this, "B", "must have at least one column, got " + shapeOf(B));
  requireShape(*this, "A", A, n, n);
  requireShape(*this, "B", B, n, m);
  requireShape(*this, "c", c, n, 1);
  requireShape(*this, "R", R, m, m);
  requireShape(*this, "lower", lower, n, 1);
  requireShape(*this, "upper", upper, n, 1);
  if (static_cast<Eigen::Index>(stateNames.size()) != n) {
    fail(*this, "stateNames",
         "expected " + std::to_string(n) + " names, got " + std::to_string(stateNames.size()));
  }
  if (positionDimension < 0 || positionDimension > n) {
    fail(*this, "positionDimension",
         "must be in [0, " + std::to_string(n) + "], got " + std::to_string(positionDimension));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (lower(i) > upper(i)) {
      std::ostringstream what;
      what << "lower bound " << lower(i) << " exceeds upper bound " << upper(i);
      fail(*this, "bounds[" + std::to_string(i) + "] (" + stateNames[i] + ")", what.str());
    }
  }

  const double rScale = std::max(1.0, R.cwiseAbs().maxCoeff());
  if ((R - R.transpose()).cwiseAbs().maxCoeff() > 1e-12 * rScale) {
    fail(*this, "R", "must be symmetric");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(R);
  if (eigen.eigenvalues().minCoeff() <= 1e-12 * rScale) {
    std::ostringstream what;
    what << "must be positive definite, smallest eigenvalue " << eigen.eigenvalues().minCoeff();
    fail(*this, "R", what.str());
  }

  // Nilpotent: A^n == 0 up to rounding relative to the size of A.
  const double aScale = std::max(1.0, A.cwiseAbs().maxCoeff());
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 0; k < n; ++k) power = power * A;
  if (power.cwiseAbs().maxCoeff() > 1e-9 * std::pow(aScale, static_cast<double>(n))) {
    fail(*this, "A",
         "must be nilpotent (A^n = 0); btit's exact steering needs a polynomial e^(At)");
  }

  // Controllable: the Kalman matrix [B, AB, ..., A^(n-1) B] has full rank.
  Eigen::MatrixXd kalman(n, n * m);
  Eigen::MatrixXd block = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    kalman.middleCols(k * m, m) = block;
    block = A * block;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(kalman);
  lu.setThreshold(1e-10);
  if (lu.rank() < n) {
    fail(*this, "(A, B)",
         "not controllable: the Kalman matrix has rank " + std::to_string(lu.rank()) + " < " +
             std::to_string(n));
  }
}

}  // namespace btit::dynamics
