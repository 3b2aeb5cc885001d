#include "dynamics/Steering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "common/Error.h"

namespace btit::dynamics {

namespace {

constexpr int kMaxCoeffs = 24;

double factorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

// Horner evaluation of sum_k a[k] x^k and its derivative.
inline void hornerWithDerivative(const double* a, int degree, double x, double& value,
                                 double& slope) {
  value = a[degree];
  slope = 0.0;
  for (int k = degree - 1; k >= 0; --k) {
    slope = slope * x + value;
    value = value * x + a[k];
  }
}

// j! / (j - k)!: the factor of the k-th derivative of sigma^j at sigma = 1.
inline double fallingFactorial(int j, int k) {
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= (j - i);
  return f;
}

inline double horner(const double* a, int degree, double x) {
  double value = a[degree];
  for (int k = degree - 1; k >= 0; --k) value = value * x + a[k];
  return value;
}

// The root of a polynomial that is monotone on [lo, hi] and changes sign there. Newton steps
// are taken while they stay inside the bracket; when they leave it, or have shrunk by half or
// less for three steps in a row (far from a root of a degree-K polynomial, Newton
// only shrinks x by about (K - 1) / K), the bracket is bisected instead, geometrically when it
// spans orders of magnitude, since brackets from Cauchy's bound can be many decades wide.
double bracketedRoot(const double* a, int degree, double lo, double hi, double fLo,
                     double start = std::numeric_limits<double>::quiet_NaN()) {
  const bool increasing = fLo < 0.0;
  if (lo == 0.0) {
    // From 0 neither bisection is geometric, and a root 1e-75 in a bracket of 1e150 (a cost
    // term that underflowed, tests/dynamics/SteeringFuzzRegressionTest.cpp) is out of reach of
    // the iteration limit. Every root r satisfies |r| >= |a0| / (|a0| + max_k |ak|) (Cauchy's
    // bound for the reversed polynomial), and a0 = f(0) != 0 has the sign of fLo there.
    double largest = 0.0;
    for (int k = 1; k <= degree; ++k) largest = std::max(largest, std::abs(a[k]));
    const double bound = std::abs(a[0]) / (std::abs(a[0]) + largest);
    if (bound > 0.0 && bound < hi) lo = bound;
  }
  const auto split = [&] {
    // sqrt(lo) sqrt(hi): lo * hi underflows for a bracket [1e-323, 1e-71].
    return lo > 0.0 && hi > 8.0 * lo ? std::sqrt(lo) * std::sqrt(hi) : 0.5 * (lo + hi);
  };
  double x = start >= lo && start <= hi ? start : split();
  double lastStep = std::numeric_limits<double>::infinity();
  int slowSteps = 0;
  for (int iteration = 0; iteration < 400; ++iteration) {
    double f = 0.0;
    double df = 0.0;
    hornerWithDerivative(a, degree, x, f, df);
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

// All roots in (0, hi) of q (degree K >= 2) at which q changes sign from negative to positive,
// found by isolating the roots of every derivative in turn (between two consecutive roots of
// q', q is monotone and has at most one root). Returns how many were written to `minima`.
int risingRoots(const double* q, int degree, double hi, double* minima) {
  // derivatives[level] holds the level-th derivative's coefficients (degree - level).
  double derivatives[kMaxCoeffs][kMaxCoeffs];
  std::copy(q, q + degree + 1, derivatives[0]);
  for (int level = 1; level < degree; ++level) {
    const int d = degree - level;
    for (int k = 0; k <= d; ++k) derivatives[level][k] = derivatives[level - 1][k + 1] * (k + 1);
  }
  // Roots of the quadratic (degree-2) derivative in closed form (the stable formula).
  double critical[kMaxCoeffs];
  int count = 0;
  {
    // Scaled to a largest coefficient of 1: squaring a coefficient of 1e306 would overflow the
    // discriminant and lose the roots.
    const double* unscaled = derivatives[degree - 2];
    const double largest =
        std::max({std::abs(unscaled[0]), std::abs(unscaled[1]), std::abs(unscaled[2])});
    const double quad[3] = {unscaled[0] / largest, unscaled[1] / largest, unscaled[2] / largest};
    const double discriminant = quad[1] * quad[1] - 4.0 * quad[2] * quad[0];
    if (discriminant >= 0.0) {
      const double half = -0.5 * (quad[1] + std::copysign(std::sqrt(discriminant), quad[1]));
      double r1 = half / quad[2];
      double r2 = half != 0.0 ? quad[0] / half : r1;
      if (r1 > r2) std::swap(r1, r2);
      if (r1 > 0.0 && r1 < hi) critical[count++] = r1;
      if (r2 > 0.0 && r2 < hi && r2 != r1) critical[count++] = r2;
    }
  }
  double points[kMaxCoeffs + 2];
  double values[kMaxCoeffs + 2];
  for (int level = degree - 3; level >= 0; --level) {
    const double* poly = derivatives[level];
    const int d = degree - level;
    int np = 0;
    points[np++] = 0.0;
    for (int i = 0; i < count; ++i) points[np++] = critical[i];
    points[np++] = hi;
    for (int i = 0; i < np; ++i) values[i] = horner(poly, d, points[i]);
    int found = 0;
    for (int i = 0; i + 1 < np; ++i) {
      const bool rising = values[i] < 0.0 && values[i + 1] >= 0.0;
      const bool falling = values[i] > 0.0 && values[i + 1] <= 0.0;
      if (level == 0 ? !rising : !(rising || falling)) continue;
      double root = points[i + 1];
      if (values[i + 1] != 0.0) root = bracketedRoot(poly, d, points[i], points[i + 1], values[i]);
      critical[found++] = root;
    }
    count = found;
  }
  if (degree == 2) {
    // q itself is the quadratic: q(0) = -1 < 0, so its first positive root is the rising one.
    count = std::min(count, 1);
  }
  std::copy(critical, critical + count, minima);
  return count;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Trajectory

void Trajectory::state(double t, double* out) const {
  const double sigma = tau_ > 0.0 ? std::clamp(t / tau_, 0.0, 1.0) : 0.0;
  const int stride = stateDegree_ + 1;
  for (int i = 0; i < n_; ++i)
    out[i] = horner(&stateCoefficients_[i * stride], stateDegree_, sigma);
}

void Trajectory::control(double t, double* out) const {
  const double sigma = tau_ > 0.0 ? std::clamp(t / tau_, 0.0, 1.0) : 0.0;
  const int stride = controlDegree_ + 1;
  for (int l = 0; l < m_; ++l) {
    out[l] = horner(&controlCoefficients_[l * stride], controlDegree_, sigma);
  }
}

Eigen::VectorXd Trajectory::state(double t) const {
  Eigen::VectorXd x(n_);
  state(t, x.data());
  return x;
}

Eigen::VectorXd Trajectory::control(double t) const {
  Eigen::VectorXd u(m_);
  control(t, u.data());
  return u;
}

// ---------------------------------------------------------------------------------------------
// Steering

Steering::Steering(LtiSystem system) : system_(std::move(system)) {
  system_.validate();
  n_ = system_.stateDimension();
  m_ = system_.inputDimension();
  const std::string who = "system '" + system_.name + "'";
  if (n_ > kMaxStates) {
    throw InputError(describeInput(
        who, "A", "steering supports at most " + std::to_string(kMaxStates) + " states"));
  }
  const auto& A = system_.A;
  const auto& B = system_.B;

  // Weights: 1 for actuated coordinates, w_j + 1 for the integral of a weight-w_j coordinate.
  weights_.assign(n_, 0);
  for (int i = 0; i < n_; ++i) {
    if (B.row(i).cwiseAbs().maxCoeff() > 0.0) weights_[i] = 1;
  }
  for (int sweep = 0; sweep < n_; ++sweep) {
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        if (A(i, j) != 0.0 && weights_[j] > 0 && weights_[i] == 0) weights_[i] = weights_[j] + 1;
      }
    }
  }
  const auto notGraded = [&](const std::string& why) {
    throw InputError(describeInput(
        who, "(A, B)",
        "steering needs a graded chain-of-integrators structure (every state is actuated or the "
        "integral of states one level closer to the input): " +
            why));
  };
  for (int i = 0; i < n_; ++i) {
    if (weights_[i] == 0) notGraded("state " + system_.stateNames[i] + " has no weight");
    if (B.row(i).cwiseAbs().maxCoeff() > 0.0 && weights_[i] != 1) {
      notGraded("state " + system_.stateNames[i] + " is both actuated and integrated");
    }
    for (int j = 0; j < n_; ++j) {
      if (A(i, j) != 0.0 && weights_[i] != weights_[j] + 1) {
        notGraded("A(" + std::to_string(i) + "," + std::to_string(j) + ") links weights " +
                  std::to_string(weights_[i]) + " and " + std::to_string(weights_[j]));
      }
    }
  }
  maxWeight_ = *std::max_element(weights_.begin(), weights_.end());
  if (2 * maxWeight_ + 1 > kMaxCoeffs) notGraded("chains are too long");

  // G(1)_ij = [A^(w_i-1) B R^-1 B^T A^T^(w_j-1)]_ij / ((w_i-1)! (w_j-1)! (w_i + w_j - 1)).
  Rinv_ = system_.R.inverse();
  std::vector<Eigen::MatrixXd> powersB(maxWeight_);
  powersB[0] = B;
  for (int k = 1; k < maxWeight_; ++k) powersB[k] = A * powersB[k - 1];
  Eigen::MatrixXd rowsB(n_, m_);
  for (int i = 0; i < n_; ++i) {
    rowsB.row(i) = powersB[weights_[i] - 1].row(i) / factorial(weights_[i] - 1);
  }
  Eigen::MatrixXd gramian = rowsB * Rinv_ * rowsB.transpose();
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) gramian(i, j) /= (weights_[i] + weights_[j] - 1);
  }

  // Invert G(1) block by block (connected components of its sparsity pattern) so that M keeps
  // exact zeros between independent chains and the per-pair work stays small.
  std::vector<int> component(n_);
  std::iota(component.begin(), component.end(), 0);
  const auto root = [&](int i) {
    while (component[i] != i) i = component[i] = component[component[i]];
    return i;
  };
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      if (gramian(i, j) != 0.0) component[root(i)] = root(j);
    }
  }
  Eigen::MatrixXd inverse = Eigen::MatrixXd::Zero(n_, n_);
  for (int r = 0; r < n_; ++r) {
    std::vector<int> members;
    for (int i = 0; i < n_; ++i) {
      if (root(i) == r) members.push_back(i);
    }
    if (members.empty()) continue;
    const int k = static_cast<int>(members.size());
    // Equilibrate before inverting: the gains (g, l / I, 1 / m) make G(1) badly scaled, while
    // D^-1 G(1) D^-1 with D = diag(sqrt(G_ii)) is close to a Hilbert matrix (condition ~1e4 for
    // a chain of four), which keeps trajectory endpoints exact to ~1e-12.
    Eigen::VectorXd scale(k);
    for (int a = 0; a < k; ++a) scale(a) = std::sqrt(gramian(members[a], members[a]));
    Eigen::MatrixXd block(k, k);
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b) {
        block(a, b) = gramian(members[a], members[b]) / (scale(a) * scale(b));
      }
    }
    Eigen::LLT<Eigen::MatrixXd> llt(block);
    if (llt.info() != Eigen::Success) notGraded("the unit-time Gramian is not positive definite");
    const Eigen::MatrixXd blockInverse = llt.solve(Eigen::MatrixXd::Identity(k, k));
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b) {
        inverse(members[a], members[b]) = blockInverse(a, b) / (scale(a) * scale(b));
      }
    }
  }
  gramianInverseDense_ = inverse;
  for (int i = 0; i < n_; ++i) {
    for (int j = i; j < n_; ++j) {
      if (inverse(i, j) != 0.0) {
        gramianInverse_.push_back({i, j, (i == j ? 1.0 : 2.0) * inverse(i, j)});
      }
    }
  }

  // Coordinates in order of increasing weight, so that integrating along the chains sees every
  // source coordinate complete before its integral.
  order_.resize(n_);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return weights_[a] < weights_[b]; });
  for (int i : order_) {
    for (int j = 0; j < n_; ++j) {
      if (A(i, j) != 0.0) driftEntries_.push_back({i, j, A(i, j)});
    }
    for (int l = 0; l < m_; ++l) {
      if (B(i, l) != 0.0) inputEntries_.push_back({i, l, B(i, l)});
    }
  }
  hasOffset_ = system_.c.cwiseAbs().maxCoeff() > 0.0;
  quarticFastPath_ = maxWeight_ == 2 && !hasOffset_;
  detectChains();
}

void Steering::detectChains() {
  // Every coordinate must lie on a simple chain top -> ... -> bottom, each integrating exactly
  // one coordinate of the next lower weight, the bottom driven by exactly one input that
  // drives nothing else, and R^-1 must not couple the inputs of different chains. Then each
  // chain is an independent minimum-effort problem whose solution is a Hermite interpolant.
  const auto& A = system_.A;
  const auto& B = system_.B;
  std::vector<Chain> chains;
  std::vector<int> inputUsers(m_, 0);
  for (int l = 0; l < m_; ++l) {
    for (int i = 0; i < n_; ++i) inputUsers[l] += B(i, l) != 0.0 ? 1 : 0;
  }
  std::vector<bool> covered(n_, false);
  for (int bottom = 0; bottom < n_; ++bottom) {
    if (weights_[bottom] != 1) continue;
    int input = -1;
    for (int l = 0; l < m_; ++l) {
      if (B(bottom, l) != 0.0) {
        if (input >= 0 || inputUsers[l] != 1) return;
        input = l;
      }
    }
    Chain chain;
    chain.input = input;
    std::vector<int> upward = {bottom};
    std::vector<double> upwardGains = {B(bottom, input)};
    int current = bottom;
    while (true) {
      int above = -1;
      for (int i = 0; i < n_; ++i) {
        if (A(i, current) == 0.0) continue;
        if (above >= 0) return;  // two coordinates integrate `current`: not a simple chain
        above = i;
      }
      if (above < 0) break;
      for (int j = 0; j < n_; ++j) {
        if (j != current && A(above, j) != 0.0) return;  // `above` integrates two coordinates
      }
      upwardGains.push_back(A(above, current));
      upward.push_back(above);
      current = above;
    }
    for (int i : upward) covered[i] = true;
    chain.coordinates.assign(upward.rbegin(), upward.rend());  // top first
    chain.gains.assign(upwardGains.rbegin(), upwardGains.rend());
    chains.push_back(std::move(chain));
  }
  for (int i = 0; i < n_; ++i) {
    if (!covered[i]) return;
  }
  for (const Chain& a : chains) {
    for (const Chain& b : chains) {
      if (&a != &b && Rinv_(a.input, b.input) != 0.0) return;
    }
  }
  // z(sigma) = sum h_j sigma^j; at sigma = 1 the k-th derivative is sum_j h_j j! / (j - k)!.
  hermiteInverses_.assign(maxWeight_ + 1, {});
  for (int w = 1; w <= maxWeight_; ++w) {
    Eigen::MatrixXd conditions(w, w);
    for (int k = 0; k < w; ++k) {
      for (int j = 0; j < w; ++j) conditions(k, j) = fallingFactorial(w + j, k);
    }
    const Eigen::MatrixXd inverse = Eigen::FullPivLU<Eigen::MatrixXd>(conditions).inverse();
    auto& flat = hermiteInverses_[w];
    for (int r = 0; r < w; ++r) {
      for (int col = 0; col < w; ++col) flat.push_back(inverse(r, col));
    }
  }
  chains_ = std::move(chains);
}

void Steering::freeDrift(const double* x0, DriftTable& drift) const {
  // Integrating along the chains: a weight-w coordinate's drift has degree w - 1 in tau (w with
  // an offset c), built from coordinates of weight w - 1, which driftEntries_ visits first.
  const int width = maxWeight_ + 1;
  const double* c = system_.c.data();
  for (int i = 0; i < n_; ++i) {
    drift[i][0] = x0[i];
    for (int k = 1; k < width; ++k) drift[i][k] = 0.0;
    if (hasOffset_) drift[i][1] = c[i];
  }
  const int extra = hasOffset_ ? 1 : 0;
  for (const Entry& e : driftEntries_) {
    for (int k = weights_[e.j] - 1 + extra; k >= 0; --k) {
      drift[e.i][k + 1] += e.value * drift[e.j][k] / (k + 1);
    }
  }
}

int Steering::costPolynomial(const double* x0, const double* x1, Poly& p) const {
  DriftTable drift;
  freeDrift(x0, drift);
  // u_i(s) = s^(w_i) (x1_i - xbar_i(1/s)) = sum_e U[i][e] s^e, e in [lowest, w_i].
  const int lowest = hasOffset_ ? 0 : 1;
  DriftTable U;
  for (int i = 0; i < n_; ++i) {
    const int w = weights_[i];
    U[i][w] = x1[i] - x0[i];
    for (int e = lowest; e < w; ++e) U[i][e] = -drift[i][w - e];
  }
  const int degree = 2 * maxWeight_;
  std::fill(p.begin(), p.begin() + degree + 1, 0.0);
  p[0] = 1.0;
  for (const Entry& e : gramianInverse_) {
    const int wi = weights_[e.i];
    const int wj = weights_[e.j];
    for (int a = lowest; a <= wi; ++a) {
      const double scaled = e.value * U[e.i][a];
      for (int b = lowest; b <= wj; ++b) p[a + b] += scaled * U[e.j][b];
    }
  }
  return degree;
}

SteerResult Steering::solve(const double* x0, const double* x1) const {
  double sum = 0.0;
  bool equal = true;
  for (int i = 0; i < n_; ++i) {
    sum += x0[i] + x1[i];
    equal = equal && x0[i] == x1[i];
  }
  if (!std::isfinite(sum)) throw InputError("steering: a state has a non-finite entry");
  if (equal) return {0.0, 0.0};

  Poly p;
  const int degree = costPolynomial(x0, x1, p);
  if (quarticFastPath_ && p[4] > 0.0) return minimiseQuartic(p[2], p[3], p[4]);
  return minimiseByRootIsolation(p, degree);
}

SteerResult Steering::solveByRootIsolation(const double* x0, const double* x1) const {
  bool equal = true;
  for (int i = 0; i < n_; ++i) equal = equal && x0[i] == x1[i];
  if (equal) return {0.0, 0.0};
  Poly p;
  const int degree = costPolynomial(x0, x1, p);
  return minimiseByRootIsolation(p, degree);
}

SteerResult Steering::minimiseQuartic(double p2, double p3, double p4) {
  // In tau, cost(tau) = tau + p2 / tau + p3 / tau^2 + p4 / tau^3 and
  // cost'(tau) tau^4 = T(tau) = tau^4 - a tau^2 - b tau - c with a = p2 >= 0, b = 2 p3,
  // c = 3 p4 > 0, so T(0) < 0. T'' = 12 tau^2 - 2a: T is concave below ti = sqrt(a / 6) and
  // convex above. If b >= 0, T' <= 0 on [0, ti] and increases after: one positive root. If
  // b < 0, T' > 0 at 0 and T may have a local maximum ta < ti and a local minimum tb > ti;
  // when T(ta) > 0 > T(tb) there are three roots r1 < ta < r2 < tb < r3, and the cost has
  // local minima at r1 and r3. Every root is then alone in a bracket found in closed form.
  const double a = p2;
  const double b = 2.0 * p3;
  const double c = 3.0 * p4;
  const double T[5] = {-c, -b, -a, 0.0, 1.0};
  const double dT[4] = {-b, -2.0 * a, 0.0, 4.0};
  const auto cost = [&](double t) { return t + ((p4 / t + p3) / t + p2) / t; };
  // Every positive root r has r^4 = a r^2 + b r + c <= 3 max(a r^2, |b| r, c), hence:
  const double hi =
      std::max({std::sqrt(3.0 * a), std::cbrt(3.0 * std::abs(b)), std::sqrt(std::sqrt(3.0 * c))});
  if (b < 0.0) {
    const double ti = std::sqrt(a / 6.0);
    const double slopeAtTi = horner(dT, 3, ti);
    if (slopeAtTi < 0.0) {
      const double ta = bracketedRoot(dT, 3, 0.0, ti, -b);
      const double peak = horner(T, 4, ta);
      if (peak > 0.0) {
        const double r1 = bracketedRoot(T, 4, 0.0, ta, -c);
        SteerResult best{r1, cost(r1)};
        const double tb = bracketedRoot(dT, 3, ti, hi, slopeAtTi);
        const double trough = horner(T, 4, tb);
        if (trough < 0.0) {
          const double r3 = bracketedRoot(T, 4, tb, hi, trough, hi);
          const double c3 = cost(r3);
          if (c3 < best.cost) best = {r3, c3};
        }
        return best;
      }
    }
  }
  // Newton from the bound's side: on the convex part it descends monotonically onto the root.
  const double r = bracketedRoot(T, 4, 0.0, hi, -c, hi);
  return {r, cost(r)};
}

SteerResult Steering::minimiseByRootIsolation(Poly& p, int degree) const {
  // cost(s) = P(s) / s; cost'(s) = 0  <=>  q(s) = sum_k (k - 1) p_k s^k = 0.
  while (degree > 1 && p[degree] <= 0.0) --degree;
  if (degree < 2) {
    // P(s) = p0 + p1 s: the cost decreases towards tau -> 0 (only coincident states at rest).
    return {0.0, std::max(0.0, p[1])};
  }
  // Scale s = sigma t so that q's constant and leading coefficients are -1 and +1; Cauchy's
  // bound on the scaled polynomial then brackets every positive root.
  const double q0 = -p[0];
  const double qK = (degree - 1) * p[degree];
  const double ratio = -q0 / qK;
  const double sigma = degree == 4   ? std::sqrt(std::sqrt(ratio))
                       : degree == 8 ? std::sqrt(std::sqrt(std::sqrt(ratio)))
                                     : std::pow(ratio, 1.0 / degree);
  double q[kMaxCoeffs];
  double bound = 0.0;
  double power = 1.0;
  for (int k = 0; k <= degree; ++k) {
    q[k] = (k - 1) * p[k] * power / -q0;
    power *= sigma;
  }
  for (int k = 0; k < degree; ++k) bound = std::max(bound, std::abs(q[k] / q[degree]));
  bound += 1.0;

  double roots[kMaxCoeffs];
  const int count = risingRoots(q, degree, bound, roots);
  SteerResult best{0.0, std::numeric_limits<double>::infinity()};
  for (int r = 0; r < count; ++r) {
    const double s = roots[r] * sigma;
    // P(s) / s = p0 / s + p1 + s (p2 + s (p3 + ...)).
    double tail = 0.0;
    for (int k = degree; k >= 2; --k) tail = tail * s + p[k];
    const double cost = p[0] / s + p[1] + tail * s;
    if (cost < best.cost) best = {1.0 / s, cost};
  }
  return best;
}

double Steering::costAt(const double* x0, const double* x1, double tau) const {
  Poly p;
  const int degree = costPolynomial(x0, x1, p);
  const double s = 1.0 / tau;
  return horner(p.data(), degree, s) * tau;
}

Trajectory Steering::trajectory(const double* x0, const double* x1) const {
  return trajectory(x0, x1, solve(x0, x1));
}

Trajectory Steering::trajectory(const double* x0, const double* x1,
                                const SteerResult& result) const {
  Trajectory traj;
  trajectory(x0, x1, result, traj);
  return traj;
}

void Steering::trajectory(const double* x0, const double* x1, const SteerResult& result,
                          Trajectory& traj) const {
  traj.tau_ = result.tau;
  traj.cost_ = result.cost;
  traj.n_ = n_;
  traj.m_ = m_;
  traj.controlDegree_ = maxWeight_ - 1;
  traj.stateDegree_ = 2 * maxWeight_ - 1;
  const int sStride = traj.stateDegree_ + 1;
  const int uStride = traj.controlDegree_ + 1;
  traj.stateCoefficients_.assign(static_cast<std::size_t>(n_) * sStride, 0.0);
  traj.controlCoefficients_.assign(static_cast<std::size_t>(m_) * uStride, 0.0);
  const double tau = result.tau;
  if (!(tau > 0.0)) {
    for (int i = 0; i < n_; ++i) traj.stateCoefficients_[i * sStride] = x0[i];
    return;
  }

  if (!chains_.empty()) {
    hermiteTrajectory(x0, x1, traj);
    return;
  }

  // Costate at the end: y = G(tau)^-1 d(tau) = tau S M u(s) with S = diag(s^w), s = 1 / tau.
  const double s = 1.0 / tau;
  const int width = maxWeight_ + 1;
  const double* c = system_.c.data();
  DriftTable drift;
  freeDrift(x0, drift);
  Eigen::VectorXd scaledGap(n_);  // s^(w_i) (x1_i - xbar_i(tau))
  for (int i = 0; i < n_; ++i) {
    const double xbar = horner(drift[i], width - 1, tau);
    scaledGap(i) = std::pow(s, weights_[i]) * (x1[i] - xbar);
  }
  Eigen::VectorXd y = gramianInverseDense_ * scaledGap;
  for (int i = 0; i < n_; ++i) y(i) *= tau * std::pow(s, weights_[i]);

  // u(sigma) = R^-1 B^T sum_k (A^T)^k y (tau (1 - sigma))^k / k!, expanded in powers of sigma.
  Eigen::MatrixXd controlCoeffs = Eigen::MatrixXd::Zero(m_, uStride);
  Eigen::VectorXd term = y;
  const Eigen::MatrixXd gain = Rinv_ * system_.B.transpose();
  for (int k = 0; k < maxWeight_; ++k) {
    const Eigen::VectorXd contribution = gain * term;  // times (1 - sigma)^k
    double binomial = 1.0;
    for (int j = 0; j <= k; ++j) {
      controlCoeffs.col(j) += ((j % 2 == 0) ? binomial : -binomial) * contribution;
      binomial = binomial * (k - j) / (j + 1);
    }
    term = system_.A.transpose() * term * (tau / (k + 1));
  }
  for (int l = 0; l < m_; ++l) {
    for (int j = 0; j < uStride; ++j)
      traj.controlCoefficients_[l * uStride + j] = controlCoeffs(l, j);
  }

  // x(sigma): integrate dx/dsigma = tau (A x + B u + c) along the chains, lowest weight first.
  std::vector<double>& X = traj.stateCoefficients_;
  std::vector<double> rate(sStride);
  std::size_t driftCursor = 0;
  std::size_t inputCursor = 0;
  for (int i : order_) {
    std::fill(rate.begin(), rate.end(), 0.0);
    if (hasOffset_) rate[0] += c[i];
    for (; inputCursor < inputEntries_.size() && inputEntries_[inputCursor].i == i; ++inputCursor) {
      const Entry& e = inputEntries_[inputCursor];
      for (int j = 0; j < uStride; ++j) rate[j] += e.value * controlCoeffs(e.j, j);
    }
    for (; driftCursor < driftEntries_.size() && driftEntries_[driftCursor].i == i; ++driftCursor) {
      const Entry& e = driftEntries_[driftCursor];
      for (int j = 0; j < sStride; ++j) rate[j] += e.value * X[e.j * sStride + j];
    }
    X[i * sStride] = x0[i];
    for (int j = 0; j + 1 < sStride; ++j) X[i * sStride + j + 1] = tau * rate[j] / (j + 1);
  }
}

void Steering::hermiteTrajectory(const double* x0, const double* x1, Trajectory& traj) const {
  // Each chain's top coordinate z is a polynomial of degree 2w - 1 in sigma = t / tau (the
  // optimal control has degree w - 1), so it is the Hermite interpolant of its w derivatives
  // at both ends: d^k z / dt^k = (a_0 ... a_(k-1)) x_k + (a_0 ... a_(k-2)) c_(k-1). The other
  // chain coordinates and the control follow by differentiation. Unlike integrating the
  // control along the chain (where the quadrotor's gains g l / I amplify rounding by ~1e7),
  // this matches both endpoint states to rounding.
  const double tau = traj.tau_;
  const double* c = system_.c.data();
  const int sStride = traj.stateDegree_ + 1;
  const int uStride = traj.controlDegree_ + 1;
  for (const Chain& chain : chains_) {
    const int w = static_cast<int>(chain.coordinates.size());
    // Derivatives of z in sigma at both ends: tau^k d^k z / dt^k.
    double start[kMaxCoeffs];
    double end[kMaxCoeffs];
    double product = 1.0;  // a_0 ... a_(k-1)
    double shorter = 1.0;  // a_0 ... a_(k-2)
    double tauPower = 1.0;
    for (int k = 0; k < w; ++k) {
      const int i = chain.coordinates[k];
      const double offset = k > 0 ? shorter * c[chain.coordinates[k - 1]] : 0.0;
      start[k] = tauPower * (product * x0[i] + offset);
      end[k] = tauPower * (product * x1[i] + offset);
      shorter = product;
      product *= chain.gains[k];
      tauPower *= tau;
    }
    // z(sigma) = sum_j h_j sigma^j: h_k = start_k / k! for k < w; the rest from the end.
    double h[kMaxCoeffs];
    double factorialK = 1.0;
    for (int k = 0; k < w; ++k) {
      if (k > 0) factorialK *= k;
      h[k] = start[k] / factorialK;
    }
    double rhs[kMaxCoeffs];
    for (int k = 0; k < w; ++k) {
      double known = 0.0;
      for (int j = k; j < w; ++j) known += h[j] * fallingFactorial(j, k);
      rhs[k] = end[k] - known;
    }
    const double* inverse = hermiteInverses_[w].data();
    for (int j = 0; j < w; ++j) {
      double sum = 0.0;
      for (int k = 0; k < w; ++k) sum += inverse[j * w + k] * rhs[k];
      h[w + j] = sum;
    }

    // x_k(sigma) = (tau^-k d^k z / dsigma^k - (a_0 ... a_(k-2)) c_(k-1)) / (a_0 ... a_(k-1)),
    // with x_w the input.
    double poly[kMaxCoeffs];
    for (int j = 0; j < 2 * w && j < kMaxCoeffs; ++j) poly[j] = h[j];
    int degree = 2 * w - 1;
    product = 1.0;
    shorter = 1.0;
    double tauInverse = 1.0;
    for (int k = 0; k <= w; ++k) {
      const bool isInput = k == w;
      double* target = isInput ? &traj.controlCoefficients_[chain.input * uStride]
                               : &traj.stateCoefficients_[chain.coordinates[k] * sStride];
      const int capacity = isInput ? uStride : sStride;
      for (int j = 0; j <= degree && j < capacity; ++j) target[j] = poly[j] * tauInverse / product;
      if (k > 0) target[0] -= shorter * c[chain.coordinates[k - 1]] / product;
      // Differentiate once more for the next coordinate.
      for (int j = 0; j < degree; ++j) poly[j] = poly[j + 1] * (j + 1);
      --degree;
      shorter = product;
      if (k < w) product *= chain.gains[k];
      tauInverse /= tau;
    }
  }
}

void Steering::checkState(const Eigen::VectorXd& x, const char* which) const {
  if (x.size() != n_) {
    throw InputError(describeInput(which, "",
                                   "expected " + std::to_string(n_) + " values for " +
                                       system_.name + ", got " + std::to_string(x.size())));
  }
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(x(i))) {
      std::ostringstream value;
      value << x(i);
      throw InputError(describeInput(
          std::string(which) + "[" + std::to_string(i) + "] (" + system_.stateNames[i] + ")", "",
          "must be finite, got " + value.str()));
    }
  }
}

SteerResult Steering::solve(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1) const {
  checkState(x0, "x0");
  checkState(x1, "x1");
  return solve(x0.data(), x1.data());
}

Trajectory Steering::trajectory(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1) const {
  checkState(x0, "x0");
  checkState(x1, "x1");
  return trajectory(x0.data(), x1.data());
}

}  // namespace btit::dynamics
