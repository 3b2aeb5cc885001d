#include "dynamics/Steering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#include "common/Error.h"
#include "dynamics/GeneralSteering.h"
#include "dynamics/PolynomialRoots.h"

namespace btit::dynamics {

namespace {

double factorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

// j! / (j - k)!: the factor of the k-th derivative of sigma^j at sigma = 1.
inline double fallingFactorial(int j, int k) {
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= (j - i);
  return f;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Trajectory

const double* Trajectory::pieceAt(double t, const std::vector<double>& coefficients, int rows,
                                  int stride, double& local) const {
  local = tau_ > 0.0 ? std::clamp(t / tau_, 0.0, 1.0) : 0.0;
  if (pieces_ == 1) return coefficients.data();
  const double scaled = local * pieces_;
  // A NaN time stays NaN (as in one piece: every coordinate NaN), in the first piece: converting
  // NaN to int is undefined.
  const int piece = scaled >= 0.0 ? std::min(static_cast<int>(scaled), pieces_ - 1) : 0;
  local = scaled - piece;
  return coefficients.data() + static_cast<std::size_t>(piece) * rows * stride;
}

void Trajectory::state(double t, double* out) const {
  const int stride = stateDegree_ + 1;
  double sigma = 0.0;
  const double* coefficients = pieceAt(t, stateCoefficients_, n_, stride, sigma);
  for (int i = 0; i < n_; ++i) out[i] = horner(coefficients + i * stride, stateDegree_, sigma);
}

void Trajectory::control(double t, double* out) const {
  const int stride = controlDegree_ + 1;
  double sigma = 0.0;
  const double* coefficients = pieceAt(t, controlCoefficients_, m_, stride, sigma);
  for (int l = 0; l < m_; ++l) out[l] = horner(coefficients + l * stride, controlDegree_, sigma);
}

namespace {

// out[k] = a(sigma[k]) for k < count by Horner's scheme, the degree known at compile time so
// that the loop over k holds each value in a register and vectorises.
template <int Degree>
void hornerRows(const double* a, const double* sigma, int count, double* out) {
  for (int k = 0; k < count; ++k) {
    double value = a[Degree];
    for (int j = Degree - 1; j >= 0; --j) value = value * sigma[k] + a[j];
    out[k] = value;
  }
}

void hornerRows(const double* a, int degree, const double* sigma, int count, double* out) {
  switch (degree) {
    case 0:
      return hornerRows<0>(a, sigma, count, out);
    case 1:
      return hornerRows<1>(a, sigma, count, out);
    case 2:
      return hornerRows<2>(a, sigma, count, out);
    case 3:
      return hornerRows<3>(a, sigma, count, out);
    case 4:
      return hornerRows<4>(a, sigma, count, out);
    case 5:
      return hornerRows<5>(a, sigma, count, out);
    case 6:
      return hornerRows<6>(a, sigma, count, out);
    case 7:
      return hornerRows<7>(a, sigma, count, out);
    default:
      for (int k = 0; k < count; ++k) out[k] = horner(a, degree, sigma[k]);
  }
}

// 1 / C(d, j) for every degree d a trajectory can have (the rounding is within the margin of
// Trajectory::staysWithin).
struct InverseBinomials {
  double value[kMaxPolynomialCoefficients][kMaxPolynomialCoefficients] = {};
  constexpr InverseBinomials() {
    for (int d = 0; d < kMaxPolynomialCoefficients; ++d) {
      double binomial = 1.0;
      for (int j = 0; j <= d; ++j) {
        value[d][j] = 1.0 / binomial;
        binomial = binomial * (d - j) / (j + 1);
      }
    }
  }
};
constexpr InverseBinomials kInverseBinomials;

}  // namespace

int Trajectory::effectiveDegree(int i, int p) const {
  const double* a = stateRow(i, p);
  int degree = stateDegree_;
  while (degree > 0 && a[degree] == 0.0) --degree;
  return degree;
}

void Trajectory::states(const double* times, int count, const int* coordinates, int rows,
                        double* out, std::size_t stride) const {
  if (pieces_ > 1) {
    // GeneralSteering's pieces: each time in its own piece, exactly as state() evaluates it.
    const int coefficientStride = stateDegree_ + 1;
    for (int k = 0; k < count; ++k) {
      double local = 0.0;
      const double* piece = pieceAt(times[k], stateCoefficients_, n_, coefficientStride, local);
      for (int r = 0; r < rows; ++r) {
        out[static_cast<std::size_t>(r) * stride + k] =
            horner(piece + coordinates[r] * coefficientStride, stateDegree_, local);
      }
    }
    return;
  }
  constexpr int kChunk = 64;
  double sigma[kChunk];
  for (int start = 0; start < count; start += kChunk) {
    const int chunk = std::min(kChunk, count - start);
    double sum = 0.0;
    for (int k = 0; k < chunk; ++k) {
      sigma[k] = tau_ > 0.0 ? std::clamp(times[start + k] / tau_, 0.0, 1.0) : 0.0;
      sum += sigma[k];
    }
    // A zero leading coefficient adds nothing at a finite sigma (0 sigma + a = a), so it is
    // skipped: the quadrotor's lower chains and the double integrators' velocities have lower
    // degrees than the top coordinates. A NaN sigma (a NaN time) keeps every term, as state().
    const bool finite = std::isfinite(sum);
    for (int r = 0; r < rows; ++r) {
      const int i = coordinates[r];
      hornerRows(stateRow(i), finite ? effectiveDegree(i) : stateDegree_, sigma, chunk,
                 out + static_cast<std::size_t>(r) * stride + start);
    }
  }
}

namespace {

// The smallest and largest Bernstein coefficient of a (degree known at compile time when
// Degree >= 0): b_k = sum_j C(k, j) / C(d, j) a_j, by the binomial transform of a_j / C(d, j)
// with repeated neighbour sums (Pascal's rule). On [0, 1], a lies between them.
template <int Degree>
void bernsteinHull(const double* a, int degree, double& lowest, double& highest) {
  const int d = Degree >= 0 ? Degree : degree;
  const double* inverseBinomial = kInverseBinomials.value[d];
  double b[Degree >= 0 ? Degree + 1 : kMaxPolynomialCoefficients] = {};
  for (int j = 0; j <= d; ++j) b[j] = a[j] * inverseBinomial[j];
  for (int level = 1; level <= d; ++level) {
    for (int j = d; j >= level; --j) b[j] += b[j - 1];
  }
  lowest = b[0];
  highest = b[0];
  for (int k = 1; k <= d; ++k) {
    lowest = std::min(lowest, b[k]);
    highest = std::max(highest, b[k]);
  }
}

void bernsteinHull(const double* a, int degree, double& lowest, double& highest) {
  switch (degree) {
    case 0:
      return bernsteinHull<0>(a, degree, lowest, highest);
    case 1:
      return bernsteinHull<1>(a, degree, lowest, highest);
    case 2:
      return bernsteinHull<2>(a, degree, lowest, highest);
    case 3:
      return bernsteinHull<3>(a, degree, lowest, highest);
    case 4:
      return bernsteinHull<4>(a, degree, lowest, highest);
    case 5:
      return bernsteinHull<5>(a, degree, lowest, highest);
    case 6:
      return bernsteinHull<6>(a, degree, lowest, highest);
    case 7:
      return bernsteinHull<7>(a, degree, lowest, highest);
    default:
      return bernsteinHull<-1>(a, degree, lowest, highest);
  }
}

}  // namespace

bool Trajectory::staysWithin(int i, double lower, double upper) const {
  // x_i(sigma) on [0, 1] lies in the hull of its Bernstein coefficients. The margin covers the
  // rounding of those sums and of Horner's scheme in state(): both err by at most about
  // (2 d + 2) u sum_j |a_j| with u = 2^-53, far below 1e-12 sum_j |a_j|. Non-finite or huge
  // coefficients prove nothing. A trajectory of several pieces (GeneralSteering's) stays
  // within when each piece does on its own local time [0, 1].
  for (int p = 0; p < pieces_; ++p) {
    const int degree = effectiveDegree(i, p);
    const double* a = stateRow(i, p);
    double magnitude = 0.0;
    for (int j = 0; j <= degree; ++j) magnitude += std::abs(a[j]);
    double lowest = 0.0;
    double highest = 0.0;
    bernsteinHull(a, degree, lowest, highest);
    const double margin = 1e-12 * magnitude;
    if (!(magnitude < 1e300 && lowest - margin >= lower && highest + margin <= upper)) {
      return false;
    }
  }
  return true;
}

bool Trajectory::bounds(int i, const double* times, int count, double* lower, double* upper) const {
  // Between sigma_s and sigma_(s+1) = sigma_s + D, x_i is its chord plus x_i''(xi) (sigma -
  // sigma_s)(sigma - sigma_(s+1)) / 2, which is at most K D^2 / 8 for K >= |x_i''| on [0, 1]
  // (from the hull of the Bernstein coefficients of x_i''). sigma = t / tau rounds
  // monotonically, so every time between two partition times maps between their sigmas. The
  // margins: the values at the partition times, the state values and K are computed with
  // errors far below 1e-12 sum_j |a_j| (see staysWithin).
  constexpr int kChunk = 64;
  if (pieces_ > 1) return false;  // the chord bound is per polynomial; the caller checks states
  const int degree = effectiveDegree(i);
  const double* a = stateRow(i);
  double magnitude = 0.0;
  double curvatureMagnitude = 0.0;
  double second[kMaxPolynomialCoefficients] = {};
  for (int j = 0; j <= degree; ++j) {
    magnitude += std::abs(a[j]);
    if (j >= 2) {
      second[j - 2] = j * (j - 1.0) * a[j];
      curvatureMagnitude += std::abs(second[j - 2]);
    }
  }
  double lowest = 0.0;
  double highest = 0.0;
  bernsteinHull(second, std::max(degree - 2, 0), lowest, highest);
  const double curvature =
      std::max(std::abs(lowest), std::abs(highest)) + 1e-12 * curvatureMagnitude;
  const double margin = 3e-12 * magnitude;
  if (!(magnitude < 1e300 && curvature < 1e300)) return false;
  double sigma[kChunk];
  double value[kChunk];
  for (int start = 0; start + 1 < count; start += kChunk - 1) {
    const int chunk = std::min(kChunk, count - start);
    for (int k = 0; k < chunk; ++k) {
      sigma[k] = tau_ > 0.0 ? std::clamp(times[start + k] / tau_, 0.0, 1.0) : 0.0;
    }
    hornerRows(a, degree, sigma, chunk, value);
    for (int k = 0; k + 1 < chunk; ++k) {
      const double width = sigma[k + 1] - sigma[k];
      if (!(width >= 0.0)) return false;
      const double bow = curvature * width * width * (0.125 * (1.0 + 1e-9)) + margin;
      lower[start + k] = std::min(value[k], value[k + 1]) - bow;
      upper[start + k] = std::max(value[k], value[k + 1]) + bow;
    }
  }
  return true;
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
  if (n_ > kMaxStates) {
    throw InputError(
        describeInput("system '" + system_.name + "'", "A",
                      "steering supports at most " + std::to_string(kMaxStates) + " states"));
  }
  if (!assignWeights().empty()) {
    weights_.clear();
    general_ = std::make_shared<const GeneralSteering>(system_);
    return;
  }
  Rinv_ = system_.R.inverse();
  invertGramian(unitGramian());
  orderIntegration();
  hasOffset_ = system_.c.cwiseAbs().maxCoeff() > 0.0;
  listOperations();  // after hasOffset_: an offset adds a drift term and the cost's a, b = 0
  quarticFastPath_ = maxWeight_ == 2 && !hasOffset_;
  detectChains();
}

void Steering::notGraded(const std::string& why) const {
  throw InputError(describeInput(
      "system '" + system_.name + "'", "(A, B)",
      "steering needs a graded chain-of-integrators structure (every state is actuated or the "
      "integral of states one level closer to the input): " +
          why));
}

std::string Steering::assignWeights() {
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
  for (int i = 0; i < n_; ++i) {
    if (weights_[i] == 0) return "state " + system_.stateNames[i] + " has no weight";
    if (B.row(i).cwiseAbs().maxCoeff() > 0.0 && weights_[i] != 1) {
      return "state " + system_.stateNames[i] + " is both actuated and integrated";
    }
    for (int j = 0; j < n_; ++j) {
      if (A(i, j) != 0.0 && weights_[i] != weights_[j] + 1) {
        return "A(" + std::to_string(i) + "," + std::to_string(j) + ") links weights " +
               std::to_string(weights_[i]) + " and " + std::to_string(weights_[j]);
      }
    }
  }
  maxWeight_ = *std::max_element(weights_.begin(), weights_.end());
  if (2 * maxWeight_ + 1 > kMaxCoeffs) return "chains are too long";
  return {};
}

Eigen::MatrixXd Steering::unitGramian() const {
  // G(1)_ij = [A^(w_i-1) B R^-1 B^T A^T^(w_j-1)]_ij / ((w_i-1)! (w_j-1)! (w_i + w_j - 1)).
  const auto& A = system_.A;
  const auto& B = system_.B;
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
  return gramian;
}

void Steering::invertGramian(const Eigen::MatrixXd& gramian) {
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
    if (!members.empty()) invertBlock(gramian, members, inverse);
  }
  gramianInverseDense_ = inverse;
  for (int i = 0; i < n_; ++i) {
    for (int j = i; j < n_; ++j) {
      if (inverse(i, j) != 0.0) {
        gramianInverse_.push_back({i, j, (i == j ? 1.0 : 2.0) * inverse(i, j)});
      }
    }
  }
}

void Steering::invertBlock(const Eigen::MatrixXd& gramian, const std::vector<int>& members,
                           Eigen::MatrixXd& inverse) const {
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

void Steering::orderIntegration() {
  // Coordinates in order of increasing weight, so that integrating along the chains sees every
  // source coordinate complete before its integral.
  const auto& A = system_.A;
  const auto& B = system_.B;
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
  double* table = &drift[0][0];
  for (const DriftOp& op : driftOps_) table[op.target] += op.value * table[op.source] / op.divisor;
}

namespace {

// One nonzero M_ij of the cost polynomial's quadratic form, for weights up to 4: the loops of
// the general case with constant bounds (the same operations in the same order).
template <int Lowest, int Wi, int Wj>
void addCostTerm(double value, const double* ui, const double* uj, double* p) {
  for (int a = Lowest; a <= Wi; ++a) {
    const double scaled = value * ui[a];
    for (int b = Lowest; b <= Wj; ++b) p[a + b] += scaled * uj[b];
  }
}

template <int Lowest, int... Weights>
constexpr std::array<Steering::CostKernel, sizeof...(Weights) * sizeof...(Weights)> kernelRow(
    std::integer_sequence<int, Weights...>) {
  std::array<Steering::CostKernel, sizeof...(Weights) * sizeof...(Weights)> row{};
  int k = 0;
  const auto fill = [&]<int Wi>() { ((row[k++] = &addCostTerm<Lowest, Wi, Weights>), ...); };
  (fill.template operator()<Weights>(), ...);
  return row;
}

}  // namespace

Steering::CostKernel Steering::costKernel(int lowest, int wi, int wj) {
  constexpr int kWeights = 4;
  using Sequence = std::integer_sequence<int, 1, 2, 3, 4>;
  static constexpr auto kWithOffset = kernelRow<0>(Sequence{});
  static constexpr auto kWithoutOffset = kernelRow<1>(Sequence{});
  if (wi < 1 || wi > kWeights || wj < 1 || wj > kWeights) return nullptr;
  return (lowest == 0 ? kWithOffset : kWithoutOffset)[(wi - 1) * kWeights + (wj - 1)];
}

void Steering::listOperations() {
  // The loops of the general computation, listed once: the drift's operations with their
  // operands' places, and each nonzero of M with the kernel of its weights, in the order the
  // loops visit them, so evaluating the lists does the same arithmetic in the same order (the
  // same values, bit for bit) with less of the loops' bookkeeping.
  const int extra = hasOffset_ ? 1 : 0;
  for (const Entry& e : driftEntries_) {
    for (int k = weights_[e.j] - 1 + extra; k >= 0; --k) {
      driftOps_.push_back(
          {e.i * kMaxCoeffs + k + 1, e.j * kMaxCoeffs + k, e.value, static_cast<double>(k + 1)});
    }
  }
  const int lowest = hasOffset_ ? 0 : 1;
  for (const Entry& e : gramianInverse_) {
    costTerms_.push_back({e.i, e.j, weights_[e.i], weights_[e.j], e.value,
                          costKernel(lowest, weights_[e.i], weights_[e.j])});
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
  // p[a + b] += M_ij U_ia U_jb over the nonzeros of M (off-diagonals doubled), i <= j.
  for (const CostTerm& term : costTerms_) {
    if (term.kernel != nullptr) {
      term.kernel(term.value, U[term.i], U[term.j], p.data());
      continue;
    }
    for (int a = lowest; a <= term.wi; ++a) {
      const double scaled = term.value * U[term.i][a];
      for (int b = lowest; b <= term.wj; ++b) p[a + b] += scaled * U[term.j][b];
    }
  }
  return degree;
}

int Steering::costPolynomial(const double* x0, const double* x1, double* p) const {
  Poly poly;
  const int degree = costPolynomial(x0, x1, poly);
  std::copy(poly.begin(), poly.begin() + degree + 1, p);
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
  if (general_) return general_->solve(x0, x1);

  Poly p;
  const int degree = costPolynomial(x0, x1, p);
  if (quarticFastPath_ && p[4] > 0.0) return minimiseQuartic(p[2], p[3], p[4]);
  return minimiseByRootIsolation(p, degree);
}

SteerResult Steering::solveByRootIsolation(const double* x0, const double* x1) const {
  bool equal = true;
  for (int i = 0; i < n_; ++i) equal = equal && x0[i] == x1[i];
  if (equal) return {0.0, 0.0};
  if (general_) return general_->solve(x0, x1);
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
  // T's value and slope as hornerWithDerivative(T, 4, ...) computes them, without its first
  // step on T's known coefficients 1 and 0 (at x > 0 it gives slope 1 and value x exactly; then
  // slope x + x, which is 2x exactly): the same doubles through a shorter chain of dependent
  // operations. Every x an iteration takes lies in (0, hi]; an infinite bound (overflowing
  // coefficients) takes the general evaluation, whose inf and NaN this would not reproduce.
  const auto quartic = [a, b, c](double x, double& value, double& slope) {
    double v = x * x + -a;
    double d = (x + x) * x + v;
    const double v1 = v * x + -b;
    d = d * x + v1;
    value = v1 * x + -c;
    slope = d;
  };
  const bool finiteBound = std::isfinite(hi);
  const auto rootOfT = [&](double lo, double up, double fLo, double start) {
    return finiteBound ? bracketedRootBy(T, 4, quartic, lo, up, fLo, start)
                       : bracketedRoot(T, 4, lo, up, fLo, start);
  };
  if (b < 0.0) {
    const double ti = std::sqrt(a / 6.0);
    const double slopeAtTi = horner(dT, 3, ti);
    if (slopeAtTi < 0.0) {
      const double ta = bracketedRoot(dT, 3, 0.0, ti, -b);
      const double peak = horner(T, 4, ta);
      if (peak > 0.0) {
        const double r1 = rootOfT(0.0, ta, -c, std::numeric_limits<double>::quiet_NaN());
        SteerResult best{r1, cost(r1)};
        const double tb = bracketedRoot(dT, 3, ti, hi, slopeAtTi);
        const double trough = horner(T, 4, tb);
        if (trough < 0.0) {
          const double r3 = rootOfT(tb, hi, trough, hi);
          const double c3 = cost(r3);
          if (c3 < best.cost) best = {r3, c3};
        }
        return best;
      }
    }
  }
  // Newton from the bound's side: on the convex part it descends monotonically onto the root.
  const double r = rootOfT(0.0, hi, -c, hi);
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
  // (Dividing by -q0 = p0 = 1, as costPolynomial writes it, changes nothing: skipped. The
  // largest |q_k / q_K| is the largest |q_k| over |q_K|, division being monotone.)
  for (int k = 0; k <= degree; ++k) {
    q[k] = -q0 == 1.0 ? (k - 1) * p[k] * power : (k - 1) * p[k] * power / -q0;
    power *= sigma;
  }
  if (std::isfinite(q[degree])) {
    double largest = 0.0;
    for (int k = 0; k < degree; ++k) largest = std::max(largest, std::abs(q[k]));
    bound = largest / std::abs(q[degree]);
  } else {
    for (int k = 0; k < degree; ++k) bound = std::max(bound, std::abs(q[k] / q[degree]));
  }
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
  if (general_) return general_->costAt(x0, x1, tau);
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
  if (general_) {
    general_->trajectory(x0, x1, result, traj);
    return;
  }
  traj.pieces_ = 1;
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

namespace {

// fallingFactorial(j, k) for j, k < 2 * kMaxFastChain: exact integers, as the loop computes them.
constexpr int kMaxFastChain = 4;
struct FallingFactorials {
  double value[2 * kMaxFastChain][2 * kMaxFastChain] = {};
  constexpr FallingFactorials() {
    for (int j = 0; j < 2 * kMaxFastChain; ++j) {
      for (int k = 0; k < 2 * kMaxFastChain; ++k) {
        double f = 1.0;
        for (int i = 0; i < k; ++i) f *= (j - i);
        value[j][k] = f;
      }
    }
  }
};
constexpr FallingFactorials kFalling;

}  // namespace

template <int W>
void Steering::hermiteChain(const Chain& chain, const double* x0, const double* x1,
                            Trajectory& traj) const {
  // W > 0: a chain of W coordinates, every loop bound a constant; W = 0: any length.
  constexpr int kCapacity = W > 0 ? 2 * W : kMaxCoeffs;
  const int w = W > 0 ? W : static_cast<int>(chain.coordinates.size());
  const double tau = traj.tau_;
  const double* c = system_.c.data();
  const int sStride = traj.stateDegree_ + 1;
  const int uStride = traj.controlDegree_ + 1;
  // Derivatives of z in sigma at both ends: tau^k d^k z / dt^k.
  double start[kCapacity];
  double end[kCapacity];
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
  double h[kCapacity];
  double factorialK = 1.0;
  for (int k = 0; k < w; ++k) {
    if (k > 0) factorialK *= k;
    h[k] = start[k] / factorialK;
  }
  double rhs[kCapacity];
  for (int k = 0; k < w; ++k) {
    double known = 0.0;
    for (int j = k; j < w; ++j) {
      known += h[j] * (W > 0 ? kFalling.value[j][k] : fallingFactorial(j, k));
    }
    rhs[k] = end[k] - known;
  }
  const double* inverse = hermiteInverses_[w].data();
  for (int j = 0; j < w; ++j) {
    double sum = 0.0;
    for (int k = 0; k < w; ++k) sum += inverse[j * w + k] * rhs[k];
    h[w + j] = sum;
  }

  // x_k(sigma) = (tau^-k d^k z / dsigma^k - (a_0 ... a_(k-2)) c_(k-1)) / (a_0 ... a_(k-1)),
  // with x_w the input; h is differentiated in place.
  double* poly = h;
  product = 1.0;
  shorter = 1.0;
  double tauInverse = 1.0;
  for (int k = 0; k <= w; ++k) {
    const int degree = 2 * w - 1 - k;
    const bool isInput = k == w;
    double* target = isInput ? &traj.controlCoefficients_[chain.input * uStride]
                             : &traj.stateCoefficients_[chain.coordinates[k] * sStride];
    // A row holds every coefficient: chains are at most maxWeight_ long, so degree < uStride
    // for the input and < sStride for a state.
    for (int j = 0; j <= degree; ++j) target[j] = poly[j] * tauInverse / product;
    if (k > 0) target[0] -= shorter * c[chain.coordinates[k - 1]] / product;
    // Differentiate once more for the next coordinate.
    for (int j = 0; j < degree; ++j) poly[j] = poly[j + 1] * (j + 1);
    shorter = product;
    if (k < w) product *= chain.gains[k];
    tauInverse /= tau;
  }
}

void Steering::hermiteTrajectory(const double* x0, const double* x1, Trajectory& traj) const {
  // Each chain's top coordinate z is a polynomial of degree 2w - 1 in sigma = t / tau (the
  // optimal control has degree w - 1), so it is the Hermite interpolant of its w derivatives
  // at both ends: d^k z / dt^k = (a_0 ... a_(k-1)) x_k + (a_0 ... a_(k-2)) c_(k-1). The other
  // chain coordinates and the control follow by differentiation. Unlike integrating the
  // control along the chain (where the quadrotor's gains g l / I amplify rounding by ~1e7),
  // this matches both endpoint states to rounding. The chains of the built-in systems (2 and
  // 4 long) take the instances with constant loop bounds: 316 instead of 1142 instructions per
  // double-integrator trajectory, 1266 instead of 3081 per quadrotor one (callgrind).
  static_assert(kMaxFastChain == 4, "an instance per chain length up to kMaxFastChain");
  for (const Chain& chain : chains_) {
    switch (chain.coordinates.size()) {
      case 1:
        hermiteChain<1>(chain, x0, x1, traj);
        break;
      case 2:
        hermiteChain<2>(chain, x0, x1, traj);
        break;
      case 3:
        hermiteChain<3>(chain, x0, x1, traj);
        break;
      case 4:
        hermiteChain<4>(chain, x0, x1, traj);
        break;
      default:
        hermiteChain<0>(chain, x0, x1, traj);
        break;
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
