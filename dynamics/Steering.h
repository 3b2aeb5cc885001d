// Optimal fixed-final-state, free-final-time steering for nilpotent LTI systems
// (Webb and van den Berg, "Kinodynamic RRT*", ICRA 2013), exact and allocation-free.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dynamics/LtiSystem.h"

namespace btit::dynamics {

/// Optimal arrival time and cost of one steering problem.
struct SteerResult {
  double tau = 0.0;   ///< Optimal duration tau* (s); 0 when x0 == x1.
  double cost = 0.0;  ///< tau* + integral of u^T R u over the optimal trajectory.
};

class Steering;
class GeneralSteering;

/// The optimal trajectory of one steering problem, as polynomials in normalised time t / tau:
/// one polynomial per coordinate over the whole of [0, tau] for a graded system, or pieces()
/// equal pieces of [0, tau], each a polynomial in its own local time in [0, 1], for any other
/// system (GeneralSteering: its trajectory is not polynomial). Both kinds are evaluated alike.
class Trajectory {
 public:
  /// Duration tau* (s).
  double duration() const { return tau_; }
  /// Cost of the whole trajectory.
  double cost() const { return cost_; }
  /// Writes x(t) into out (n values); t is clamped to [0, tau].
  void state(double t, double* out) const;
  /// Writes u(t) into out (m values); t is clamped to [0, tau].
  void control(double t, double* out) const;
  /// Convenience wrappers returning Eigen vectors.
  Eigen::VectorXd state(double t) const;
  Eigen::VectorXd control(double t) const;
  /// Several coordinates of x at count times at once, as a structure of arrays: out[r * stride
  /// + k] is coordinate coordinates[r] at times[k] (each t clamped to [0, tau]); the values
  /// state() writes, evaluated one coordinate at a time over all the times (the edge checks).
  void states(const double* times, int count, const int* coordinates, int rows, double* out,
              std::size_t stride) const;
  /// True when coordinate i provably lies in [lower, upper] at every t, as state() and states()
  /// compute it (their rounding included); false when it may leave the interval, or is not
  /// known to stay inside. A check of the states' bounds may skip such a coordinate.
  bool staysWithin(int i, double lower, double upper) const;
  /// Bounds on coordinate i between consecutive times of an ascending partition: for s <
  /// count - 1, lower[s] <= x_i(t) <= upper[s] at every t in [times[s], times[s + 1]], as
  /// state() and states() compute it (their rounding included). Returns false (nothing
  /// written) when it cannot bound them: the times do not ascend, or values are not finite,
  /// or the trajectory has several pieces (GeneralSteering's).
  bool bounds(int i, const double* times, int count, double* lower, double* upper) const;
  /// Number of equal pieces of [0, tau]: 1 for graded systems.
  int pieces() const { return pieces_; }

 private:
  friend class Steering;
  friend class GeneralSteering;
  // The coefficients of the piece holding t and the local time in it, in [0, 1].
  const double* pieceAt(double t, const std::vector<double>& coefficients, int rows, int stride,
                        double& local) const;
  // Lowest-degree-first coefficients of coordinate i in piece p and its degree without zero
  // leading terms.
  const double* stateRow(int i, int p = 0) const {
    return &stateCoefficients_[(static_cast<std::size_t>(p) * n_ + i) * (stateDegree_ + 1)];
  }
  int effectiveDegree(int i, int p = 0) const;
  double tau_ = 0.0;
  double cost_ = 0.0;
  int n_ = 0;
  int m_ = 0;
  int pieces_ = 1;                           // coefficients hold pieces_ blocks, piece by piece
  int stateDegree_ = 0;                      // highest power of sigma in x
  int controlDegree_ = 0;                    // highest power of sigma in u
  std::vector<double> stateCoefficients_;    // per piece n x (stateDegree_ + 1), row-major
  std::vector<double> controlCoefficients_;  // per piece m x (controlDegree_ + 1)
};

/// The steering function of one system. Built once per system (it derives the cost polynomial
/// from A, B, R); afterwards every query is allocation-free and thread-safe.
///
/// Method: for a graded (chain-of-integrators) system, the Gramian is G(tau)_ij =
/// tau^(w_i + w_j - 1) G(1)_ij with integer weights w. With s = 1/tau the cost is
/// cost(s) = P(s) / s for a polynomial P of degree 2 w_max whose coefficients are quadratic
/// forms in (x0, x1); cost'(s) = 0 is a polynomial equation of degree 2 w_max (4 for the
/// double integrator, 8 for the quadrotor). All its positive real roots are isolated by
/// recursive derivative bracketing and the one with the smallest cost is returned: the global
/// minimiser, not the first stationary point.
///
/// Any other valid system (A not nilpotent, e.g. drag or springs, or a nilpotent A without the
/// graded structure) is solved by GeneralSteering (dynamics/GeneralSteering.h) behind this same
/// interface: the matrix exponential and the Gramian, with a global search over tau.
class Steering {
 public:
  /// Validates the system and precomputes the cost polynomial (graded systems) or the tables
  /// of the general method. Throws InputError when the system is invalid.
  explicit Steering(LtiSystem system);

  /// The system this steering function solves.
  const LtiSystem& system() const { return system_; }

  /// Optimal arrival time and cost from x0 to x1 (n values each).
  SteerResult solve(const double* x0, const double* x1) const;
  /// Optimal cost only; same value as solve().cost.
  double cost(const double* x0, const double* x1) const { return solve(x0, x1).cost; }
  /// The same optimum by the generic method only (recursive root isolation), bypassing the
  /// specialised quartic solver used for double-integrator-like systems; for tests and
  /// benchmarks.
  SteerResult solveByRootIsolation(const double* x0, const double* x1) const;
  /// The cost as a polynomial in s = 1 / tau, cost(tau) = P(s) / s = sum_k p[k] tau^(1 - k)
  /// (p[0] = 1), written lowest degree first into p, which holds kMaxCostCoefficients values;
  /// returns its degree. solve() minimises it; for the benchmark of the authors' method.
  int costPolynomial(const double* x0, const double* x1, double* p) const;
  /// Room costPolynomial needs.
  static constexpr int kMaxCostCoefficients = 24;
  /// Cost of the optimal trajectory with a prescribed duration tau > 0.
  double costAt(const double* x0, const double* x1, double tau) const;
  /// Optimal trajectory from x0 to x1.
  Trajectory trajectory(const double* x0, const double* x1) const;
  /// Optimal trajectory with a known result of solve(x0, x1) (avoids solving twice).
  Trajectory trajectory(const double* x0, const double* x1, const SteerResult& result) const;
  /// The same, written into out: reuses out's storage, so a caller that keeps one Trajectory
  /// (the motion validator, per thread) builds trajectories without allocating.
  void trajectory(const double* x0, const double* x1, const SteerResult& result,
                  Trajectory& out) const;

  /// Eigen conveniences; they check the vector lengths and finiteness and throw InputError.
  SteerResult solve(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1) const;
  Trajectory trajectory(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1) const;

  /// Integer weight (chain depth) of each state coordinate: 1 for directly actuated ones
  /// (empty when the system is not graded).
  const std::vector<int>& weights() const { return weights_; }
  /// True when the exact polynomial method applies; false when GeneralSteering solves.
  bool graded() const { return general_ == nullptr; }

 public:
  /// The contribution of one nonzero M_ij to the cost polynomial: p[a + b] += value U_ia U_jb
  /// (an implementation detail, public so that the kernel table can name it).
  using CostKernel = void (*)(double value, const double* ui, const double* uj, double* p);

 private:
  static constexpr int kMaxCoeffs = kMaxCostCoefficients;  // enough for weights up to 11
  // The kernel for weights (wi, wj) without (lowest 1) or with (0) an offset; null when a
  // weight exceeds 4.
  static CostKernel costKernel(int lowest, int wi, int wj);
  static constexpr int kMaxStates = 32;
  using Poly = std::array<double, kMaxCoeffs>;
  using DriftTable = double[kMaxStates][kMaxCoeffs];

  // The steps of the constructor. Throws the InputError that the system is not graded (why).
  [[noreturn]] void notGraded(const std::string& why) const;
  // Weights of the coordinates (weights_, maxWeight_); returns why the system is not graded,
  // empty when it is.
  std::string assignWeights();
  // The unit-time controllability Gramian G(1) of the weighted chains.
  Eigen::MatrixXd unitGramian() const;
  // M = G(1)^-1 (gramianInverse_, gramianInverseDense_), by the blocks of G(1)'s sparsity.
  void invertGramian(const Eigen::MatrixXd& gramian);
  // The block of G(1) on the coordinates members, inverted into inverse (equilibrated LLT).
  void invertBlock(const Eigen::MatrixXd& gramian, const std::vector<int>& members,
                   Eigen::MatrixXd& inverse) const;
  // order_, driftEntries_ and inputEntries_: A and B in order of increasing weight.
  void orderIntegration();
  // driftOps_ and costOps_: freeDrift's and costPolynomial's loops as lists of operations.
  void listOperations();

  void checkState(const Eigen::VectorXd& x, const char* which) const;
  // Free drift from x0 as polynomials in tau: xbar_i(tau) = sum_k drift[i][k] tau^k.
  void freeDrift(const double* x0, DriftTable& drift) const;
  // Coefficients of P(s) = 1 + u(s)^T M u(s) for the pair (x0, x1); returns its degree.
  int costPolynomial(const double* x0, const double* x1, Poly& p) const;
  // The global minimiser of P(s) / s over s > 0 from the positive roots of its derivative.
  SteerResult minimiseByRootIsolation(Poly& p, int degree) const;
  // The same for weight-2 systems without offset: cost = tau + p2/tau + p3/tau^2 + p4/tau^3.
  static SteerResult minimiseQuartic(double p2, double p3, double p4);

  LtiSystem system_;
  int n_ = 0;
  int m_ = 0;
  int maxWeight_ = 0;
  std::vector<int> weights_;
  // Sparse drift chain: x_i' += A_ij x_j, with w_i = w_j + 1.
  struct Entry {
    int i;
    int j;
    double value;
  };
  std::vector<Entry> driftEntries_;  // nonzeros of A, ordered by increasing w_i
  std::vector<Entry>
      gramianInverse_;               // nonzeros of M = G(1)^-1 with i <= j (off-diagonals doubled)
  std::vector<Entry> inputEntries_;  // nonzeros of B, ordered like driftEntries_
  std::vector<int> order_;           // coordinates by increasing weight
  // drift[target] += value * drift[source] / divisor (flat indices into a DriftTable).
  struct DriftOp {
    int target;
    int source;
    double value;
    double divisor;
  };
  // A nonzero M_ij with its coordinates' weights and, for weights up to 4, its kernel.
  struct CostTerm {
    int i;
    int j;
    int wi;
    int wj;
    double value;
    CostKernel kernel;
  };
  std::vector<DriftOp> driftOps_;
  std::vector<CostTerm> costTerms_;
  Eigen::MatrixXd gramianInverseDense_;
  Eigen::MatrixXd Rinv_;
  bool hasOffset_ = false;
  bool quarticFastPath_ = false;  // weight-2 chains without offset (the double integrators)

  // A simple chain of integrators driven by one input: coordinates from the top (highest
  // weight) down, gains[k] the factor of coordinate k + 1 in coordinate k's derivative (the
  // input's for the bottom one).
  struct Chain {
    std::vector<int> coordinates;
    std::vector<double> gains;
    int input = 0;
  };
  void detectChains();
  void hermiteTrajectory(const double* x0, const double* x1, Trajectory& traj) const;
  // One chain of length W of hermiteTrajectory, with every loop bound known at compile time
  // (the same operations in the same order as the general loop, so the same coefficients).
  template <int W>
  void hermiteChain(const Chain& chain, const double* x0, const double* x1, Trajectory& traj) const;
  std::vector<Chain> chains_;  // empty unless the whole system decomposes into chains
  // Inverse of the Hermite end-condition matrix by chain length w (w x w, row-major), applied
  // as a small product: the matrices are fixed and well conditioned (w <= 11), and a dynamic
  // Eigen solve allocated on every trajectory.
  std::vector<std::vector<double>> hermiteInverses_;
  // The solver of a system that is not graded (shared: copies of a Steering share its tables).
  std::shared_ptr<const GeneralSteering> general_;
};

}  // namespace btit::dynamics
