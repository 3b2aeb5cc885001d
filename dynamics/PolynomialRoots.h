// Real roots of polynomials, as steering needs them: Horner evaluation, the root of a polynomial
// monotone on a bracket, and the isolation of the rising roots of a polynomial on (0, hi) through
// the roots of its derivatives. Coefficients are stored lowest degree first: a[k] of x^k.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace btit::dynamics {

/// Most coefficients of a polynomial these functions take (degree <= 23; weights up to 11).
inline constexpr int kMaxPolynomialCoefficients = 24;

/// sum_k a[k] x^k for k = 0..degree, by Horner's scheme.
inline double horner(const double* a, int degree, double x) {
  double value = a[degree];
  for (int k = degree - 1; k >= 0; --k) value = value * x + a[k];
  return value;
}

/// sum_k a[k] x^k (value) and its derivative (slope) at x, by Horner's scheme.
inline void hornerWithDerivative(const double* a, int degree, double x, double& value,
                                 double& slope) {
  value = a[degree];
  slope = 0.0;
  for (int k = degree - 1; k >= 0; --k) {
    slope = slope * x + value;
    value = value * x + a[k];
  }
}

/// The root of a polynomial a of the given degree that is monotone on [lo, hi] and changes sign
/// there (fLo: its value at lo); start, when inside the bracket, is the first guess.
// Newton steps are taken while they stay inside the bracket; when they leave it, or have shrunk
// by half or less for three steps in a row (far from a root of a degree-K polynomial, Newton
// only shrinks x by about (K - 1) / K), the bracket is bisected instead, geometrically when it
// spans orders of magnitude, since brackets from Cauchy's bound can be many decades wide.
// bracketedRootBy is the same with the polynomial's value and slope at x given by
// evaluate(x, value, slope), which must compute exactly what hornerWithDerivative(a, degree, ...)
// computes (a caller that knows some coefficients can skip work on them); a and degree still
// give the lower root bound of a bracket from 0.
template <typename Evaluate>
double bracketedRootBy(const double* a, int degree, Evaluate evaluate, double lo, double hi,
                       double fLo, double start = std::numeric_limits<double>::quiet_NaN()) {
  const bool increasing = fLo < 0.0;
  if (lo == 0.0) {
    // From 0 neither bisection is geometric, and a root 1e-75 in a bracket of 1e150 (a cost
    // term that underflowed, tests/dynamics/SteeringFuzzRegressionTest.cpp) is out of reach of
    // the iteration limit. Every root r satisfies |r| >= |a0| / (|a0| + max_k |ak|) (Cauchy's
    // bound for the reversed polynomial), and a0 = f(0) != 0 has the sign of fLo there. Only
    // brackets that span more than 30 decades above that bound start from it, so the roots of
    // every real problem are found exactly as before, bit for bit.
    double largest = 0.0;
    for (int k = 1; k <= degree; ++k) largest = std::max(largest, std::abs(a[k]));
    const double bound = std::abs(a[0]) / (std::abs(a[0]) + largest);
    if (bound > 0.0 && bound < 1e-30 * hi) lo = bound;
  }
  const auto split = [&] {
    if (!(lo > 0.0 && hi > 8.0 * lo)) return 0.5 * (lo + hi);
    // sqrt(lo) sqrt(hi) where lo * hi underflows or overflows (a bracket [1e-323, 1e-71]).
    const double product = lo * hi;
    return product > 0.0 && std::isfinite(product) ? std::sqrt(product)
                                                   : std::sqrt(lo) * std::sqrt(hi);
  };
  double x = start >= lo && start <= hi ? start : split();
  double lastStep = std::numeric_limits<double>::infinity();
  int slowSteps = 0;
  for (int iteration = 0; iteration < 400; ++iteration) {
    double f = 0.0;
    double df = 0.0;
    evaluate(x, f, df);
    if (f == 0.0) return x;
    if ((f < 0.0) == increasing) {
      lo = x;
    } else {
      hi = x;
    }
    double next = df != 0.0 ? x - f / df : x;
    if (df != 0.0 && next == x) {
      return x;  // a Newton step below x's resolution: converged (x may be the bracket's end)
    }
    const double step = std::abs(next - x);
    // Far from a root Newton shrinks x by (K - 1) / K >= 1/2 per step, so consecutive steps
    // shrink by that ratio too; near a root they shrink quadratically. Steps that shrink by
    // exactly 1/2 (K = 2, from x = 1 down to a root near 1e-153: a velocity of 1e80 over a
    // displacement of 1e-300, tests/dynamics/SteeringFuzzRegressionTest.cpp) must count as
    // slow, hence 0.45 rather than 0.5; a smaller factor would bisect, geometrically, away from
    // Newton steps converging at a ratio near 0.3, down to where the polynomial underflows.
    slowSteps = step > 0.45 * lastStep ? slowSteps + 1 : 0;
    if (!(next > lo && next < hi) || slowSteps >= 3) {
      next = split();
      slowSteps = 0;
    }
    lastStep = std::abs(next - x);
    // A Newton step of relative size 1e-13 leaves an error of order 1e-26; a bisection step
    // that small means the bracket is that small. Waiting for exact ulp-level steps instead
    // lets rounding noise in f keep the iteration going.
    if (lastStep <= 1e-13 * std::abs(next) ||
        hi - lo <= 2.0 * std::numeric_limits<double>::epsilon() * hi) {
      return next;
    }
    x = next;
  }
  return x;
}

inline double bracketedRoot(const double* a, int degree, double lo, double hi, double fLo,
                            double start = std::numeric_limits<double>::quiet_NaN()) {
  const auto horner = [a, degree](double x, double& value, double& slope) {
    hornerWithDerivative(a, degree, x, value, slope);
  };
  return bracketedRootBy(a, degree, horner, lo, hi, fLo, start);
}

/// The roots in (0, hi) at which q (degree 2..kMaxPolynomialCoefficients - 1, q(0) < 0) changes
/// sign from negative to positive, in increasing order, written to minima; returns how many.
int risingRoots(const double* q, int degree, double hi, double* minima);

}  // namespace btit::dynamics
