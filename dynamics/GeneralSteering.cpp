#include "dynamics/GeneralSteering.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/Error.h"

namespace btit::dynamics {

namespace {

constexpr int kMax = GeneralSteering::kMaxStates;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Series terms summed for a duration of at most stepLimit_ = 1 / (2 |A|): the k-th term of
// e^(A h) is at most 2^-k / k!, of G(h) at most h |Q| / (k + 1)!; 25 terms leave 1e-25.
constexpr int kSeriesTerms = 25;
// Ratio of successive grid times: the cost is sampled 24 times per decade of tau (see
// dynamics/README.md, "The general method", for the measurements behind this choice).
constexpr double kGridRatio = 1.1;
// Samples per oscillation period of A in the uniform part of the grid.
constexpr double kSamplesPerPeriod = 16.0;
// The table caches the grid between these times (in the system's time unit), at most
// kMaxTable entries; the search samples outside it by propagation, only more slowly.
constexpr double kTableStart = 1e-7;
constexpr double kTableEnd = 1e4;
constexpr int kMaxTable = 4096;
// Degree of each trajectory piece, whose length is at most 1 / max(|A|_inf, |A|_1): the
// remainder of the series is below 1 / 21! of the state's scale.
constexpr int kPieceDegree = 20;
constexpr int kMaxPieces = 1 << 16;
// The smallest pivot of the equilibrated Cholesky factorisation of G (whose diagonal is 1).
constexpr double kSmallestPivot = 1e-13;

// Row-major dense products on n x n blocks: the sizes are runtime values up to kMax.
void multiply(int n, const double* a, const double* b, double* out) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) out[i * n + j] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double aik = a[i * n + k];
      if (aik == 0.0) continue;
      for (int j = 0; j < n; ++j) out[i * n + j] += aik * b[k * n + j];
    }
  }
}

// out = a + m g m^T for symmetric a and g (m g m^T computed as (m g) m^T).
void congruenceAdd(int n, const double* a, const double* m, const double* g, double* out) {
  double mg[kMax * kMax];
  multiply(n, m, g, mg);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += mg[i * n + k] * m[j * n + k];
      out[i * n + j] = a[i * n + j] + sum;
      out[j * n + i] = out[i * n + j];
    }
  }
}

void multiplyVector(int n, const double* a, const double* x, double* out) {
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += a[i * n + j] * x[j];
    out[i] = sum;
  }
}

std::vector<double> rowMajor(const Eigen::MatrixXd& m) {
  std::vector<double> out(static_cast<std::size_t>(m.rows() * m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out[i * m.cols() + j] = m(i, j);
  }
  return out;
}

// integral over [0, t] of e^(rate s) ds, without cancellation for small rate t.
double expIntegral(double rate, double t) {
  return rate == 0.0 ? t : std::expm1(rate * t) / rate;
}

}  // namespace

struct GeneralSteering::Transition {
  double phi[kMax * kMax];
  double drift[kMax];
  double gramian[kMax * kMax];
};

GeneralSteering::GeneralSteering(const LtiSystem& system) : system_(system) {
  n_ = system.stateDimension();
  m_ = system.inputDimension();
  if (n_ > kMaxStates) {
    throw InputError(
        describeInput("system '" + system.name + "'", "A",
                      "steering supports at most " + std::to_string(kMaxStates) + " states"));
  }
  const Eigen::MatrixXd& A = system.A;
  const Eigen::LLT<Eigen::MatrixXd> weight(system.R);
  const Eigen::MatrixXd gain = weight.solve(system.B.transpose());  // R^-1 B^T
  const Eigen::MatrixXd Q = system.B * gain;
  A_ = rowMajor(A);
  c_.assign(system.c.data(), system.c.data() + n_);
  Q_ = rowMajor(0.5 * (Q + Q.transpose()));
  gain_ = rowMajor(gain);

  const double rowNorm = A.cwiseAbs().rowwise().sum().maxCoeff();
  const double columnNorm = A.cwiseAbs().colwise().sum().maxCoeff();
  rowNorm_ = rowNorm;
  stepLimit_ = rowNorm > 0.0 ? 0.5 / rowNorm : kInfinity;
  hamiltonianNorm_ = std::max(rowNorm, columnNorm);

  // Series: A^k / k!, A^k c / (k + 1)! and Gamma_k / (k + 1)! with Gamma_0 = Q and
  // Gamma_k = A Gamma_(k-1) + Gamma_(k-1) A^T (the k-th derivative of e^(As) Q e^(A^T s) at 0).
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n_, n_);
  Eigen::MatrixXd gamma = Q;
  double factorial = 1.0;  // k!
  for (int k = 0; k < kSeriesTerms; ++k) {
    const double next = factorial * (k + 1);
    const std::vector<double> phi = rowMajor(power / factorial);
    const Eigen::VectorXd drift = power * system.c / next;
    const std::vector<double> gram = rowMajor(gamma / next);
    phiTerms_.insert(phiTerms_.end(), phi.begin(), phi.end());
    driftTerms_.insert(driftTerms_.end(), drift.data(), drift.data() + n_);
    gramianTerms_.insert(gramianTerms_.end(), gram.begin(), gram.end());
    ++terms_;
    power = A * power;
    gamma = A * gamma + gamma * A.transpose();
    factorial = next;
    if (power.cwiseAbs().maxCoeff() == 0.0 && gamma.cwiseAbs().maxCoeff() == 0.0) break;
  }

  // Lower bound on short times: |e^(As)| <= e^(mu s) with mu the log-norm of A.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> symmetricPart(0.5 * (A + A.transpose()));
  logNorm_ = symmetricPart.eigenvalues().maxCoeff();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> inputPart(0.5 * (Q + Q.transpose()));
  largestQ_ = std::max(inputPart.eigenvalues().maxCoeff(), 0.0);

  // Grid: logarithmic, uniform beyond the time where its steps would exceed 1/16 of the
  // fastest oscillation period of A (the cost oscillates with the free motion).
  ratio_ = kGridRatio;
  logRatio_ = std::log(ratio_);
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(A, false);
  double frequency = 0.0;
  for (Eigen::Index i = 0; i < eigen.eigenvalues().size(); ++i) {
    frequency = std::max(frequency, std::abs(eigen.eigenvalues()(i).imag()));
  }
  if (frequency > 1e-12 * std::max(rowNorm, 1e-300)) {
    spacing_ = 2.0 * M_PI / (kSamplesPerPeriod * frequency);
    anchor_ = spacing_ / (ratio_ - 1.0);
  } else {
    spacing_ = kInfinity;
    anchor_ = 1.0;
  }

  entrySize_ = 3 * n_ * n_ + n_;
  firstIndex_ = gridIndexBelow(kTableStart);
  Transition transition;
  double inverse[kMax * kMax];
  for (long k = firstIndex_; gridTime(k) <= kTableEnd && tableSize() < kMaxTable; ++k) {
    const double t = gridTime(k);
    fromScratch(t, transition);
    if (!inverseFactor(transition.gramian, inverse)) {
      std::fill(inverse, inverse + n_ * n_, std::numeric_limits<double>::quiet_NaN());
    }
    tableTimes_.push_back(t);
    table_.insert(table_.end(), transition.phi, transition.phi + n_ * n_);
    table_.insert(table_.end(), transition.drift, transition.drift + n_);
    table_.insert(table_.end(), inverse, inverse + n_ * n_);
    table_.insert(table_.end(), transition.gramian, transition.gramian + n_ * n_);
  }
}

double GeneralSteering::gridTime(long k) const {
  if (k <= 0 || !std::isfinite(spacing_))
    return anchor_ * std::exp(static_cast<double>(k) * logRatio_);
  return anchor_ + static_cast<double>(k) * spacing_;
}

long GeneralSteering::gridIndexBelow(double t) const {
  long k = 0;
  if (t <= anchor_ || !std::isfinite(spacing_)) {
    k = static_cast<long>(std::floor(std::log(t / anchor_) / logRatio_));
  } else {
    k = static_cast<long>(std::floor((t - anchor_) / spacing_));
  }
  // Rounding in log and floor: settle on gridTime(k) <= t < gridTime(k + 1).
  while (gridTime(k) > t) --k;
  while (gridTime(k + 1) <= t) ++k;
  return k;
}

void GeneralSteering::taylor(double h, Transition& out) const {
  // Only the terms that matter for this h: the k-th term of G(h) is at most
  // h |Q| (2 |A| h)^k / (k + 1)! (and e^(A h)'s smaller), summed until that is below 1e-17.
  const double ratio = 2.0 * rowNorm_ * h;
  int used = 1;
  for (double bound = 1.0; used < terms_ && bound > 1e-17; ++used) bound *= ratio / (used + 1);
  const int nn = n_ * n_;
  const int last = used - 1;
  std::copy_n(&phiTerms_[last * nn], nn, out.phi);
  std::copy_n(&driftTerms_[last * n_], n_, out.drift);
  std::copy_n(&gramianTerms_[last * nn], nn, out.gramian);
  for (int k = last - 1; k >= 0; --k) {
    const double* phi = &phiTerms_[k * nn];
    const double* gram = &gramianTerms_[k * nn];
    const double* drift = &driftTerms_[k * n_];
    for (int e = 0; e < nn; ++e) {
      out.phi[e] = out.phi[e] * h + phi[e];
      out.gramian[e] = out.gramian[e] * h + gram[e];
    }
    for (int i = 0; i < n_; ++i) out.drift[i] = out.drift[i] * h + drift[i];
  }
  for (int e = 0; e < nn; ++e) out.gramian[e] *= h;
  for (int i = 0; i < n_; ++i) out.drift[i] *= h;
}

void GeneralSteering::fromScratch(double t, Transition& out) const {
  int doublings = 0;
  double h = t;
  while (h > stepLimit_) {
    h *= 0.5;
    ++doublings;
  }
  taylor(h, out);
  double phi[kMax * kMax];
  double drift[kMax];
  for (int s = 0; s < doublings; ++s) {
    // (phi, drift, G)(2h) = the transition of h followed by itself.
    congruenceAdd(n_, out.gramian, out.phi, out.gramian, out.gramian);
    multiplyVector(n_, out.phi, out.drift, drift);
    for (int i = 0; i < n_; ++i) out.drift[i] += drift[i];
    multiply(n_, out.phi, out.phi, phi);
    std::copy_n(phi, n_ * n_, out.phi);
  }
}

void GeneralSteering::propagate(double t, Transition& out) const {
  if (t <= stepLimit_ || tableTimes_.empty() || t < tableTimes_.front()) {
    fromScratch(t, out);
    return;
  }
  const long k = std::min<long>(gridIndexBelow(t) - firstIndex_, tableSize() - 1);
  const double* entry = &table_[static_cast<std::size_t>(k) * entrySize_];
  const double* phi = entry;
  const double* drift = entry + n_ * n_;
  const double* gramian = entry + 2 * n_ * n_ + n_;
  Transition step;
  fromScratch(t - tableTimes_[k], step);
  // The table's time, then the step: phi = phi_s phi_k, drift = phi_s drift_k + drift_s,
  // G = G_s + phi_s G_k phi_s^T.
  multiply(n_, step.phi, phi, out.phi);
  multiplyVector(n_, step.phi, drift, out.drift);
  for (int i = 0; i < n_; ++i) out.drift[i] += step.drift[i];
  congruenceAdd(n_, step.gramian, step.phi, gramian, out.gramian);
}

bool GeneralSteering::inverseFactor(const double* gramian, double* inverse) const {
  // Equilibrate first: G's entries scale like t^(w_i + w_j - 1) on short times, while
  // D^-1 G D^-1 with D = diag(sqrt(G_ii)) is well conditioned.
  double scale[kMax];
  for (int i = 0; i < n_; ++i) {
    const double diagonal = gramian[i * n_ + i];
    if (!(diagonal > 0.0) || !std::isfinite(diagonal)) return false;
    scale[i] = std::sqrt(diagonal);
  }
  double L[kMax * kMax];
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = gramian[i * n_ + j] / (scale[i] * scale[j]);
      for (int k = 0; k < j; ++k) sum -= L[i * n_ + k] * L[j * n_ + k];
      if (i == j) {
        // A pivot this small means cond(G) > 1e13 after equilibration: d^T G^-1 d would have
        // no correct digit (unstable A over long times), so the duration is not considered.
        if (!(sum > kSmallestPivot)) return false;
        L[i * n_ + i] = std::sqrt(sum);
      } else {
        L[i * n_ + j] = sum / L[j * n_ + j];
      }
    }
  }
  // inverse = (D L)^-1 = L^-1 D^-1, lower triangular: forward substitution column by column.
  for (int j = 0; j < n_; ++j) {
    for (int i = 0; i < n_; ++i) {
      if (i < j) {
        inverse[i * n_ + j] = 0.0;
        continue;
      }
      double sum = i == j ? 1.0 : 0.0;
      for (int k = j; k < i; ++k) sum -= L[i * n_ + k] * inverse[k * n_ + j];
      inverse[i * n_ + j] = sum / L[i * n_ + i];
    }
  }
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j <= i; ++j) inverse[i * n_ + j] /= scale[j];
  }
  return true;
}

bool GeneralSteering::evaluate(double tau, const double* phi, const double* drift,
                               const double* inverse, const double* x0, const double* x1,
                               const double* b, bool withDerivatives, Sample& out) const {
  double d[kMax];
  for (int i = 0; i < n_; ++i) {
    double sum = x1[i] - drift[i];
    for (int j = 0; j < n_; ++j) sum -= phi[i * n_ + j] * x0[j];
    d[i] = sum;
  }
  // v = W d, cost = tau + |v|^2 = tau + d^T G^-1 d.
  double v[kMax];
  double energy = 0.0;
  for (int i = 0; i < n_; ++i) {
    double sum = 0.0;
    for (int j = 0; j <= i; ++j) sum += inverse[i * n_ + j] * d[j];
    v[i] = sum;
    energy += sum * sum;
  }
  out.tau = tau;
  out.cost = tau + energy;
  if (!std::isfinite(out.cost)) return false;
  if (!withDerivatives) return true;
  // y = G^-1 d = W^T v; cost' = 1 - 2 b^T y - y^T Q y with b = A x1 + c (Webb and van den
  // Berg, Eq. 11); cost'' = -2 (b + Q y)^T y' with y' = -A^T y - G^-1 (b + Q y).
  double y[kMax];
  for (int j = 0; j < n_; ++j) {
    double sum = 0.0;
    for (int i = j; i < n_; ++i) sum += inverse[i * n_ + j] * v[i];
    y[j] = sum;
  }
  double r[kMax];
  double slope = 1.0;
  for (int i = 0; i < n_; ++i) {
    double qy = 0.0;
    for (int j = 0; j < n_; ++j) qy += Q_[i * n_ + j] * y[j];
    slope -= (2.0 * b[i] + qy) * y[i];
    r[i] = b[i] + qy;
  }
  double w[kMax];
  for (int i = 0; i < n_; ++i) {
    double sum = 0.0;
    for (int j = 0; j <= i; ++j) sum += inverse[i * n_ + j] * r[j];
    w[i] = sum;
  }
  double curvature = 0.0;
  for (int j = 0; j < n_; ++j) {
    double gr = 0.0;  // (G^-1 r)_j = (W^T w)_j
    for (int i = j; i < n_; ++i) gr += inverse[i * n_ + j] * w[i];
    double aty = 0.0;  // (A^T y)_j
    for (int i = 0; i < n_; ++i) aty += A_[i * n_ + j] * y[i];
    curvature += 2.0 * r[j] * (aty + gr);
  }
  out.slope = slope;
  out.curvature = curvature;
  return std::isfinite(slope) && std::isfinite(curvature);
}

bool GeneralSteering::sampleAt(long index, double tau, const double* x0, const double* x1,
                               const double* b, bool withDerivatives, Sample& out) const {
  const long k = index - firstIndex_;
  if (index != kNotOnGrid && k >= 0 && k < tableSize()) {
    const double* entry = &table_[static_cast<std::size_t>(k) * entrySize_];
    return evaluate(tableTimes_[k], entry, entry + n_ * n_, entry + n_ * n_ + n_, x0, x1, b,
                    withDerivatives, out);
  }
  Transition transition;
  propagate(tau, transition);
  double inverse[kMax * kMax];
  out.tau = tau;
  out.cost = kInfinity;
  if (!inverseFactor(transition.gramian, inverse)) return false;
  return evaluate(tau, transition.phi, transition.drift, inverse, x0, x1, b, withDerivatives, out);
}

GeneralSteering::Sample GeneralSteering::refine(double low, double high, const Sample& start,
                                                const double* x0, const double* x1,
                                                const double* b) const {
  // Safeguarded Newton on cost' = 0 inside (low, high): a step that leaves the bracket is
  // replaced by a geometric bisection; every point visited is a feasible duration, and the
  // cheapest one is kept.
  Sample current = start;
  Sample best = start;
  for (int iteration = 0; iteration < 60; ++iteration) {
    if (current.slope == 0.0) break;
    (current.slope < 0.0 ? low : high) = current.tau;
    double next = current.curvature > 0.0 ? current.tau - current.slope / current.curvature
                                          : std::numeric_limits<double>::quiet_NaN();
    if (!(next > low && next < high)) next = std::sqrt(low * high);
    // A step of 1e-9 tau changes the cost by cost'' (1e-9 tau)^2 / 2: far below rounding.
    if (std::abs(next - current.tau) <= 1e-9 * current.tau) break;
    Sample sample;
    if (!sampleAt(kNotOnGrid, next, x0, x1, b, true, sample)) {
      high = next;  // overflow or a singular Gramian: search below
      continue;
    }
    current = sample;
    if (current.cost < best.cost) best = current;
    if (high - low <= 1e-13 * high) break;
  }
  return best;
}

SteerResult GeneralSteering::solve(const double* x0, const double* x1) const {
  double b[kMax];  // A x1 + c
  double gap = 0.0;
  double speed = 0.0;  // |A x0 + c|
  for (int i = 0; i < n_; ++i) {
    double ax1 = c_[i];
    double ax0 = c_[i];
    for (int j = 0; j < n_; ++j) {
      ax1 += A_[i * n_ + j] * x1[j];
      ax0 += A_[i * n_ + j] * x0[j];
    }
    b[i] = ax1;
    speed += ax0 * ax0;
    gap += (x1[i] - x0[i]) * (x1[i] - x0[i]);
  }
  gap = std::sqrt(gap);
  speed = std::sqrt(speed);
  if (gap == 0.0) return {0.0, 0.0};

  // An upper bound first: the cheapest of a few durations (one per decade of the table).
  Sample best;
  best.cost = kInfinity;
  for (double t : {0.01, 0.1, 1.0, 10.0, 100.0}) {
    const long k = gridIndexBelow(t);
    Sample sample;
    if (sampleAt(k, gridTime(k), x0, x1, b, false, sample) && sample.cost < best.cost) {
      best = sample;
    }
  }
  const double upper = std::isfinite(best.cost) ? best.cost : kTableEnd;

  // tau* > tau for every tau with lowerBound(tau) > upper: with |xbar(t) - x0| <= speed E1(t)
  // and the largest eigenvalue of G(t) at most |Q| E2(t) (E_k(t) = integral of e^(k mu s)),
  // cost(t) >= (|x1 - x0| - speed E1(t))_+^2 / (|Q| E2(t)), which decreases in t.
  const auto lowerBound = [&](double t) {
    const double reach = gap - speed * expIntegral(logNorm_, t);
    if (reach <= 0.0) return 0.0;
    return reach * reach / (largestQ_ * expIntegral(2.0 * logNorm_, t));
  };
  long top = gridIndexBelow(upper);
  long bottom = top - 64;
  while (lowerBound(gridTime(bottom)) <= upper && gridTime(bottom) > 1e-300) bottom -= 256;
  if (lowerBound(gridTime(top)) > upper) {
    bottom = top;
  } else {
    // Largest index with lowerBound > upper (the bound decreases with the index).
    long good = bottom;
    long bad = top;
    while (bad - good > 1) {
      const long mid = good + (bad - good) / 2;
      (lowerBound(gridTime(mid)) > upper ? good : bad) = mid;
    }
    bottom = good;
  }

  // Scan the grid upwards from bottom while the grid time is below the best cost (no
  // duration above it can beat it), noting every sampled local minimum.
  struct Candidate {
    long index;
    double cost;
    double rise;  // to the higher of its two neighbours
  };
  constexpr int kMaxCandidates = 64;
  Candidate candidates[kMaxCandidates];
  int candidateCount = 0;
  double previous = kInfinity;
  double middle = kInfinity;
  constexpr long kMaxSamples = 1 << 20;
  for (long k = bottom; k - bottom < kMaxSamples; ++k) {
    const double t = gridTime(k);
    Sample current;
    if (!sampleAt(k, t, x0, x1, b, false, current)) current.cost = kInfinity;
    if (middle < previous && middle <= current.cost) {
      const Candidate found{k - 1, middle, std::max(previous, current.cost) - middle};
      if (candidateCount < kMaxCandidates) {
        candidates[candidateCount++] = found;
      } else {
        // Keep the cheapest: replace the most expensive one noted.
        Candidate* worst = std::max_element(
            candidates, candidates + candidateCount,
            [](const Candidate& a, const Candidate& c) { return a.cost < c.cost; });
        if (found.cost < worst->cost) *worst = found;
      }
    }
    if (current.cost < best.cost) best = current;
    if (t >= best.cost) break;
    previous = middle;
    middle = current.cost;
  }

  // Refine the cheapest first. For a parabola sampled at spacing w, the minimum lies within
  // w / 2 of the lowest sample and below it by at most a quarter of the rise to the higher
  // neighbour; a candidate whose sample minus its whole rise cannot beat the best is skipped.
  std::sort(candidates, candidates + candidateCount,
            [](const Candidate& a, const Candidate& c) { return a.cost < c.cost; });
  for (int i = 0; i < candidateCount; ++i) {
    const Candidate& candidate = candidates[i];
    if (candidate.cost - candidate.rise >= best.cost) continue;
    Sample start;
    if (!sampleAt(candidate.index, gridTime(candidate.index), x0, x1, b, true, start)) continue;
    const Sample refined =
        refine(gridTime(candidate.index - 1), gridTime(candidate.index + 1), start, x0, x1, b);
    if (refined.cost < best.cost) best = refined;
  }
  return {best.tau, best.cost};
}

double GeneralSteering::costAt(const double* x0, const double* x1, double tau) const {
  Sample sample;
  double b[kMax] = {};
  if (!sampleAt(kNotOnGrid, tau, x0, x1, b, false, sample)) return kInfinity;
  return sample.cost;
}

double GeneralSteering::costDerivativeAt(const double* x0, const double* x1, double tau) const {
  double b[kMax];
  for (int i = 0; i < n_; ++i) {
    b[i] = c_[i];
    for (int j = 0; j < n_; ++j) b[i] += A_[i * n_ + j] * x1[j];
  }
  Sample sample;
  if (!sampleAt(kNotOnGrid, tau, x0, x1, b, true, sample)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return sample.slope;
}

void GeneralSteering::trajectory(const double* x0, const double* x1, const SteerResult& result,
                                 Trajectory& out) const {
  out.tau_ = result.tau;
  out.cost_ = result.cost;
  out.n_ = n_;
  out.m_ = m_;
  const double tau = result.tau;
  if (!(tau > 0.0)) {
    out.pieces_ = 1;
    out.stateDegree_ = 0;
    out.controlDegree_ = 0;
    out.stateCoefficients_.assign(x0, x0 + n_);
    out.controlCoefficients_.assign(static_cast<std::size_t>(m_), 0.0);
    return;
  }
  // The costate at the end is y = G(tau)^-1 d; at the start e^(A^T tau) y. The state and the
  // costate then obey z' = H z + (c, 0) with H = [[A, Q], [0, -A^T]], and u = R^-1 B^T lambda.
  Transition transition;
  propagate(tau, transition);
  double inverse[kMax * kMax];
  double y[kMax];
  if (inverseFactor(transition.gramian, inverse)) {
    double d[kMax];
    double v[kMax];
    for (int i = 0; i < n_; ++i) {
      double sum = x1[i] - transition.drift[i];
      for (int j = 0; j < n_; ++j) sum -= transition.phi[i * n_ + j] * x0[j];
      d[i] = sum;
    }
    for (int i = 0; i < n_; ++i) {
      double sum = 0.0;
      for (int j = 0; j <= i; ++j) sum += inverse[i * n_ + j] * d[j];
      v[i] = sum;
    }
    for (int j = 0; j < n_; ++j) {
      double sum = 0.0;
      for (int i = j; i < n_; ++i) sum += inverse[i * n_ + j] * v[i];
      y[j] = sum;
    }
  } else {
    std::fill(y, y + n_, std::numeric_limits<double>::quiet_NaN());
  }
  double x[kMax];
  double lambda[kMax];
  std::copy_n(x0, n_, x);
  for (int j = 0; j < n_; ++j) {
    double sum = 0.0;
    for (int i = 0; i < n_; ++i) sum += transition.phi[i * n_ + j] * y[i];
    lambda[j] = sum;
  }

  const int pieces = static_cast<int>(
      std::clamp(std::ceil(tau * hamiltonianNorm_), 1.0, static_cast<double>(kMaxPieces)));
  const double h = tau / pieces;
  const int stride = kPieceDegree + 1;
  out.pieces_ = pieces;
  out.stateDegree_ = kPieceDegree;
  out.controlDegree_ = kPieceDegree;
  out.stateCoefficients_.resize(static_cast<std::size_t>(pieces) * n_ * stride);
  out.controlCoefficients_.resize(static_cast<std::size_t>(pieces) * m_ * stride);
  for (int p = 0; p < pieces; ++p) {
    double* state = &out.stateCoefficients_[static_cast<std::size_t>(p) * n_ * stride];
    double* control = &out.controlCoefficients_[static_cast<std::size_t>(p) * m_ * stride];
    // w_j = h^j / j! H^j z: the Taylor coefficients of z(t_p + s h) in s, exact derivatives.
    double wx[kMax];
    double wl[kMax];
    std::copy_n(x, n_, wx);
    std::copy_n(lambda, n_, wl);
    for (int j = 0; j <= kPieceDegree; ++j) {
      for (int i = 0; i < n_; ++i) state[i * stride + j] = wx[i];
      for (int l = 0; l < m_; ++l) {
        double sum = 0.0;
        for (int i = 0; i < n_; ++i) sum += gain_[l * n_ + i] * wl[i];
        control[l * stride + j] = sum;
      }
      if (j > 0) {
        for (int i = 0; i < n_; ++i) {
          x[i] += wx[i];
          lambda[i] += wl[i];
        }
      }
      if (j == kPieceDegree) break;
      const double factor = h / (j + 1);
      double nx[kMax];
      double nl[kMax];
      for (int i = 0; i < n_; ++i) {
        double sx = j == 0 ? c_[i] : 0.0;
        double sl = 0.0;
        for (int k = 0; k < n_; ++k) {
          sx += A_[i * n_ + k] * wx[k] + Q_[i * n_ + k] * wl[k];
          sl -= A_[k * n_ + i] * wl[k];
        }
        nx[i] = factor * sx;
        nl[i] = factor * sl;
      }
      std::copy_n(nx, n_, wx);
      std::copy_n(nl, n_, wl);
    }
  }
}

}  // namespace btit::dynamics
