#include "dynamics/CeresVerifier.h"

#include <ceres/ceres.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

namespace btit::dynamics {

namespace {

// Over one interval of length h with u(t) = u_k + (u_(k+1) - u_k) t / h, the augmented state
// z = (x, u_k, (u_(k+1) - u_k) / h, 1) evolves as z' = Z z, so z(h) = e^(Z h) z(0) exactly.
// The exponential is Eigen's (scaling and squaring with Pade approximants: for any A, and
// sharing no code with the steering it checks).
struct IntervalMap {
  int n = 0;
  int m = 0;
  Eigen::MatrixXd Z;

  explicit IntervalMap(const LtiSystem& s) : n(s.stateDimension()), m(s.inputDimension()) {
    const int size = n + 2 * m + 1;
    Z = Eigen::MatrixXd::Zero(size, size);
    Z.topLeftCorner(n, n) = s.A;
    Z.block(0, n, n, m) = s.B;
    Z.block(n, n + m, m, m) = Eigen::MatrixXd::Identity(m, m);
    Z.block(0, n + 2 * m, n, 1) = s.c;
  }

  // The top n rows of exp(Z h).
  Eigen::MatrixXd intervalMatrix(double h) const {
    const Eigen::MatrixXd scaled = Z * h;
    return scaled.exp().topRows(n);
  }

  // d x(tau) / d knots (n x m (N + 1)): x(tau) is affine in the knots. With one interval
  // x+ = Phi x + (Gu - Gw/h) u_k + Gw/h u_(k+1), knot k enters through Phi^(N-1-k) (Gu - Gw/h)
  // and Phi^(N-k) Gw/h.
  Eigen::MatrixXd knotJacobian(double tau, int intervals) const {
    const Eigen::MatrixXd E = intervalMatrix(tau / intervals);
    const Eigen::MatrixXd Phi = E.leftCols(n);
    const Eigen::MatrixXd left = E.middleCols(n, m) - E.middleCols(n + m, m) * (intervals / tau);
    const Eigen::MatrixXd right = E.middleCols(n + m, m) * (intervals / tau);
    Eigen::MatrixXd J(n, m * (intervals + 1));
    Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);  // Phi^(N-1-k) for k = N-1 .. 0
    J.rightCols(m) = right;
    for (int k = intervals - 1; k >= 0; --k) {
      Eigen::MatrixXd block = power * left;
      power = power * Phi;
      if (k > 0) block += power * right;
      J.middleCols(k * m, m) = block;
    }
    return J;
  }

  // x(tau) for controls U (m x (N + 1)) and duration tau.
  Eigen::VectorXd terminal(const Eigen::VectorXd& x0, double tau, const Eigen::MatrixXd& U) const {
    const int intervals = static_cast<int>(U.cols()) - 1;
    const double h = tau / intervals;
    const Eigen::MatrixXd E = intervalMatrix(h);
    const Eigen::MatrixXd Phi = E.leftCols(n);
    const Eigen::MatrixXd Gu = E.middleCols(n, m);
    const Eigen::MatrixXd Gw = E.middleCols(n + m, m);
    const Eigen::VectorXd gc = E.col(n + 2 * m);
    Eigen::VectorXd x = x0;
    for (int k = 0; k < intervals; ++k) {
      const Eigen::VectorXd slope = (U.col(k + 1) - U.col(k)) / h;
      x = Phi * x + Gu * U.col(k) + Gw * slope + gc;
    }
    return x;
  }
};

// Variable projection: for a fixed duration the transcribed problem is an equality-constrained
// quadratic program in the knots, whose exact minimiser is U* = H^-1 J^T S^-1 gap with
// S = J H^-1 J^T, and whose effort is tau gap^T S^-1 gap. Ceres minimises the rest over the
// (log) duration: residuals sqrt(tau) and sqrt(tau) L_S^-1 gap, with L_S L_S^T = S.
struct ProjectedCost {
  const IntervalMap* map;
  const Eigen::LLT<Eigen::MatrixXd>* effortFactor;  // of H, the effort per unit duration
  Eigen::VectorXd x0;
  Eigen::VectorXd x1;
  int intervals;

  // The least-effort knots reaching x1 in duration tau, and gap^T S^-1 gap.
  Eigen::VectorXd knots(double tau, double* normalisedEffort) const {
    const int m = map->m;
    const Eigen::MatrixXd J = map->knotJacobian(tau, intervals);
    const Eigen::VectorXd gap =
        x1 - map->terminal(x0, tau, Eigen::MatrixXd::Zero(m, intervals + 1));
    const Eigen::MatrixXd HinvJt = effortFactor->solve(J.transpose());
    const Eigen::LLT<Eigen::MatrixXd> S(J * HinvJt);
    const Eigen::VectorXd multipliers = S.solve(gap);
    if (normalisedEffort != nullptr) *normalisedEffort = gap.dot(multipliers);
    return HinvJt * multipliers;
  }

  bool operator()(const double* logTau, double* residuals) const {
    const double tau = std::exp(logTau[0]);
    const int m = map->m;
    const Eigen::MatrixXd J = map->knotJacobian(tau, intervals);
    const Eigen::VectorXd gap =
        x1 - map->terminal(x0, tau, Eigen::MatrixXd::Zero(m, intervals + 1));
    const Eigen::LLT<Eigen::MatrixXd> S(J * effortFactor->solve(J.transpose()));
    const Eigen::VectorXd whitened = S.matrixL().solve(gap);
    residuals[0] = std::sqrt(tau);
    for (int i = 0; i < map->n; ++i) residuals[1 + i] = std::sqrt(tau) * whitened(i);
    return std::isfinite(residuals[0]) && whitened.allFinite();
  }
};

double trajectoryCost(const Eigen::MatrixXd& R, const Eigen::MatrixXd& U, double tau) {
  const int intervals = static_cast<int>(U.cols()) - 1;
  const double h = tau / intervals;
  double effort = 0.0;
  for (int k = 0; k < intervals; ++k) {
    const Eigen::VectorXd a = U.col(k);
    const Eigen::VectorXd b = U.col(k + 1);
    effort += h / 3.0 * (a.dot(R * a) + a.dot(R * b) + b.dot(R * b));
  }
  return tau + effort;
}

}  // namespace

VerifierResult solveSteeringNumerically(const LtiSystem& system, const Eigen::VectorXd& x0,
                                        const Eigen::VectorXd& x1, const VerifierOptions& options) {
  system.validate();
  const int n = system.stateDimension();
  const int m = system.inputDimension();
  const int intervals = options.intervals;
  const IntervalMap map(system);

  // Effort of linear elements: h/3 (a'Ra + a'Rb + b'Rb) per interval, per unit duration.
  Eigen::MatrixXd weight(2 * m, 2 * m);
  weight << system.R / 3.0, system.R / 6.0, system.R / 6.0, system.R / 3.0;
  const int unknowns = m * (intervals + 1);
  Eigen::MatrixXd effort = Eigen::MatrixXd::Zero(unknowns, unknowns);
  for (int k = 0; k < intervals; ++k)
    effort.block(k * m, k * m, 2 * m, 2 * m) += weight / intervals;
  const Eigen::LLT<Eigen::MatrixXd> effortFactor(effort);
  const ProjectedCost projected{&map, &effortFactor, x0, x1, intervals};

  VerifierResult best;
  best.cost = std::numeric_limits<double>::infinity();
  best.terminalError = std::numeric_limits<double>::infinity();
  for (double initialTau : options.initialDurations) {
    double logTau = std::log(initialTau);
    ceres::Problem problem;
    auto* cost =
        new ceres::NumericDiffCostFunction<ProjectedCost, ceres::CENTRAL, ceres::DYNAMIC, 1>(
            new ProjectedCost(projected), ceres::TAKE_OWNERSHIP, 1 + n);
    problem.AddResidualBlock(cost, nullptr, &logTau);
    problem.SetParameterLowerBound(&logTau, 0, std::log(options.minimumDuration));
    problem.SetParameterUpperBound(&logTau, 0, std::log(options.maximumDuration));
    ceres::Solver::Options solverOptions;
    solverOptions.linear_solver_type = ceres::DENSE_QR;
    solverOptions.max_num_iterations = 200;
    solverOptions.function_tolerance = 1e-15;
    solverOptions.gradient_tolerance = 1e-15;
    solverOptions.parameter_tolerance = 1e-14;
    solverOptions.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solverOptions, &problem, &summary);
    if (std::getenv("BTIT_CERES_DEBUG"))
      std::fprintf(stderr, "%s\n", summary.BriefReport().c_str());

    const double tau = std::exp(logTau);
    const Eigen::VectorXd stacked = projected.knots(tau, nullptr);
    const Eigen::MatrixXd U = Eigen::Map<const Eigen::MatrixXd>(stacked.data(), m, intervals + 1);
    const double total = trajectoryCost(system.R, U, tau);
    const double error = (map.terminal(x0, tau, U) - x1).cwiseAbs().maxCoeff();
    if (total < best.cost) best = {tau, total, error, U};
  }
  return best;
}

}  // namespace btit::dynamics
