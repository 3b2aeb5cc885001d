// Optimal fixed-final-state, free-final-time steering for any controllable LTI system, through
// the matrix exponential and the controllability Gramian (Webb and van den Berg 2013), with a
// global search over the arrival time. Steering dispatches here when a system is not graded.
#pragma once

#include <limits>
#include <vector>

#include "dynamics/LtiSystem.h"
#include "dynamics/Steering.h"

namespace btit::dynamics {

/// The steering function of a system that is not a graded chain of integrators (drag,
/// springs, any A): cost(tau) = tau + d(tau)^T G(tau)^-1 d(tau), with the free drift
/// xbar(tau) = e^(A tau) x0 + integral of e^(A s) c, d = x1 - xbar(tau) and the Gramian
/// G(tau) = integral over [0, tau] of e^(A s) B R^-1 B^T e^(A^T s) ds.
///
/// Method (dynamics/README.md, "The general method", has the argument in full):
/// - e^(A t), the drift and G(t) come from their Taylor series for short times and from
///   composition (e^(A (a + b)) = e^(A b) e^(A a), G(a + b) = G(b) + e^(A b) G(a) e^(A^T b))
///   for long ones; built once on a grid of times (the table), with G's Cholesky inverse.
/// - tau* is searched globally: every tau* satisfies tau* <= cost(tau) for any tau (the cost is
///   at least tau), and an a-priori lower bound (from |d| and the largest eigenvalue of G)
///   excludes short times; between the two, the cost is sampled on a grid in log tau (ratio
///   r) that becomes uniform (at most 1/16 of the fastest oscillation period of A) where A
///   oscillates, and every sampled local minimum is refined by safeguarded Newton on
///   cost'(tau) = 1 - 2 (A x1 + c)^T y - y^T B R^-1 B^T y, y = G^-1 d (Webb and van den Berg,
///   Eq. 11), using the exact second derivative.
/// - The trajectory is the solution of the state-costate system z' = H z + (c, 0) from
///   (x0, e^(A^T tau) y): pieces of equal length, each its exact Taylor polynomial.
/// After construction every query is allocation-free and thread-safe.
class GeneralSteering {
 public:
  /// The largest state dimension supported (the fixed scratch arrays of a query).
  static constexpr int kMaxStates = 32;

  /// Precomputes the series and the table. system must be valid (LtiSystem::validate).
  explicit GeneralSteering(const LtiSystem& system);

  /// Optimal arrival time and cost from x0 to x1 (x0 != x1).
  SteerResult solve(const double* x0, const double* x1) const;
  /// Cost of the optimal trajectory of duration tau > 0.
  double costAt(const double* x0, const double* x1, double tau) const;
  /// d cost / d tau at tau > 0 (Webb and van den Berg, Eq. 11); for tests.
  double costDerivativeAt(const double* x0, const double* x1, double tau) const;
  /// The optimal trajectory for a known result of solve(x0, x1), written into out.
  void trajectory(const double* x0, const double* x1, const SteerResult& result,
                  Trajectory& out) const;

  /// Ratio of successive grid times in the logarithmic part of the grid.
  double gridRatio() const { return ratio_; }
  /// Spacing of the uniform part of the grid (infinite when A does not oscillate).
  double gridSpacing() const { return spacing_; }
  /// The grid time of index k (any integer; the table caches a window of indices).
  double gridTime(long k) const;
  /// Number of grid times held in the table.
  int tableSize() const { return static_cast<int>(tableTimes_.size()); }

 private:
  // The index sampleAt is given for a time that is not a grid time.
  static constexpr long kNotOnGrid = std::numeric_limits<long>::min();
  // e^(A t), the drift integral of e^(A s) c and G(t) of one duration t.
  struct Transition;
  // What the search needs at one time: the cost and, when asked, its first two derivatives.
  struct Sample {
    double tau = 0.0;
    double cost = 0.0;
    double slope = 0.0;
    double curvature = 0.0;
  };

  // Taylor series of the transition of a duration h <= stepLimit_.
  void taylor(double h, Transition& out) const;
  // The transition of any duration t >= 0 (table, Taylor, doubling and composition).
  void propagate(double t, Transition& out) const;
  // The transition of duration t by the series and repeated doubling only.
  void fromScratch(double t, Transition& out) const;
  // W = L^-1 with G = L L^T (equilibrated Cholesky); false when G is not positive definite.
  bool inverseFactor(const double* gramian, double* inverse) const;
  // Cost (and derivatives when withDerivatives) at time tau from its transition pieces.
  bool evaluate(double tau, const double* phi, const double* drift, const double* inverse,
                const double* x0, const double* x1, const double* b, bool withDerivatives,
                Sample& out) const;
  // The same at any tau: from the table when tau is a table time, else propagated.
  bool sampleAt(long index, double tau, const double* x0, const double* x1, const double* b,
                bool withDerivatives, Sample& out) const;
  // Grid index of the largest grid time <= t.
  long gridIndexBelow(double t) const;
  // Newton on cost' inside (low, high) from the sampled minimum at start.
  Sample refine(double low, double high, const Sample& start, const double* x0, const double* x1,
                const double* b) const;

  LtiSystem system_;
  int n_ = 0;
  int m_ = 0;
  std::vector<double> A_;     // n x n, row-major
  std::vector<double> c_;     // n
  std::vector<double> Q_;     // B R^-1 B^T, n x n
  std::vector<double> gain_;  // R^-1 B^T, m x n
  // Taylor coefficients: e^(A h) = sum_k phiTerms_[k] h^k, drift = sum_k driftTerms_[k] h^(k+1),
  // G(h) = sum_k gramianTerms_[k] h^(k+1), k = 0 .. terms_ - 1.
  int terms_ = 0;
  std::vector<double> phiTerms_;
  std::vector<double> driftTerms_;
  std::vector<double> gramianTerms_;
  double rowNorm_ = 0.0;    // max row sum of |A|
  double stepLimit_ = 0.0;  // the longest duration the series is summed for directly
  // Constants of the lower bound on short times: log-norm of A and largest eigenvalue of Q.
  double logNorm_ = 0.0;
  double largestQ_ = 0.0;
  // Grid: gridTime(k) = anchor_ ratio_^k for k <= 0, anchor_ + k spacing_ for k > 0.
  double ratio_ = 1.0;
  double logRatio_ = 0.0;
  double spacing_ = 0.0;
  double anchor_ = 1.0;
  // Table: entries for grid indices firstIndex_ .. firstIndex_ + size - 1, each
  // [phi (n x n) | drift (n) | W = L^-1 (n x n) | G (n x n)].
  long firstIndex_ = 0;
  std::vector<double> tableTimes_;
  std::vector<double> table_;
  int entrySize_ = 0;
  // Trajectory: pieces are at most 1 / hamiltonianNorm_ long (max of A's row and column sums).
  double hamiltonianNorm_ = 0.0;
};

}  // namespace btit::dynamics
