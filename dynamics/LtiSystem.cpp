#include "dynamics/LtiSystem.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <limits>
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

  // Controllable, by the Popov-Belevitch-Hautus test: rank [A - lambda I, B] = n at every
  // eigenvalue lambda of A. The smallest singular value of that matrix is the distance (in the
  // 2-norm) to a pair that loses rank there, so a relative tolerance on it is scale-aware,
  // unlike the rank of the Kalman matrix [B, AB, ...], whose columns grow like |A|^k.
  Eigen::MatrixXd stacked(n, n + m);
  stacked << A, B;
  const double scale = std::max(Eigen::JacobiSVD<Eigen::MatrixXd>(stacked).singularValues()(0),
                                std::numeric_limits<double>::min());
  const Eigen::EigenSolver<Eigen::MatrixXd> spectrum(A, false);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::complex<double> lambda = spectrum.eigenvalues()(k);
    Eigen::MatrixXcd pencil(n, n + m);
    pencil << A.cast<std::complex<double>>() - lambda * Eigen::MatrixXcd::Identity(n, n),
        B.cast<std::complex<double>>();
    const double smallest = Eigen::JacobiSVD<Eigen::MatrixXcd>(pencil).singularValues()(n - 1);
    if (smallest <= kControllabilityTolerance * scale) {
      std::ostringstream what;
      what << "not controllable: [A - lambda I, B] is rank-deficient at the eigenvalue lambda = "
           << lambda.real();
      if (lambda.imag() != 0.0)
        what << (lambda.imag() > 0 ? " + " : " - ") << std::abs(lambda.imag()) << "i";
      what << " of A (smallest singular value " << smallest << ", at most "
           << kControllabilityTolerance << " |[A, B]| = " << kControllabilityTolerance * scale
           << ")";
      fail(*this, "(A, B)", what.str());
    }
  }
}

int controllabilityIndex(const LtiSystem& system) {
  const Eigen::Index n = system.A.rows();
  const Eigen::Index m = system.B.cols();
  Eigen::MatrixXd kalman(n, 0);
  Eigen::MatrixXd block = system.B;
  for (Eigen::Index k = 1; k <= n; ++k) {
    kalman.conservativeResize(n, k * m);
    for (Eigen::Index j = 0; j < m; ++j) {
      const double norm = block.col(j).norm();
      kalman.col((k - 1) * m + j) =
          norm > 0.0 ? Eigen::VectorXd(block.col(j) / norm) : Eigen::VectorXd::Zero(n);
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(kalman);
    const auto& values = svd.singularValues();
    if (values(0) > 0.0 && values.size() >= n &&
        values(n - 1) > kControllabilityTolerance * values(0)) {
      return static_cast<int>(k);
    }
    block = system.A * block;
  }
  return static_cast<int>(n) + 1;
}

}  // namespace btit::dynamics
