// Fuzz target `steering`: the optimal steering function on arbitrary doubles.
//
// Input: byte 0 picks the system (double_integrator_2d, double_integrator_3d,
// linearized_quadrotor), byte 1 how the rest becomes numbers. Even: raw IEEE-754 doubles (8
// bytes each: NaN, infinities, subnormals, 1e308 included). Odd: 16-bit fractions of the range
// of real problems, positions in [-64, 64] m and every other coordinate in twice the system's
// bounds. The numbers fill x0, then x1 (missing ones are 0), then a fraction f of tau* for a
// trajectory query.
//
// Contract: checkedSolve (what `btit steer` answers) either throws btit::InputError, always for
// a state with a non-finite entry and never in the range of real problems, or returns tau* and
// c* that are finite with c* >= tau* > 0 for different states and c* = tau* = 0 for equal ones;
// cost() agrees with solve(); costAt(tau*) is c* and no other duration is cheaper (tau* is the
// global optimum; beyond the range of real problems where costAt reproduces c*);
// checkedTrajectoryAt (`btit steer --at`) answers at 0, tau* and f tau* in the range of real
// problems, with x(0) = x0 and x(tau*) = x1 to 1e-6 of the largest coordinate; elsewhere it may
// refuse a point beyond double range, and x(0) = x0 where it answers.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "FuzzSupport.h"
#include "common/Error.h"
#include "dynamics/CheckedSteering.h"
#include "dynamics/LtiSystem.h"
#include "dynamics/Steering.h"

namespace {

using btit::fuzz::violated;

const btit::dynamics::Steering& steeringFor(unsigned pick) {
  static const std::vector<btit::dynamics::Steering> all = [] {
    std::vector<btit::dynamics::Steering> built;
    for (const char* name :
         {"double_integrator_2d", "double_integrator_3d", "linearized_quadrotor"})
      built.emplace_back(btit::dynamics::makeSystem(name));
    return built;
  }();
  return all[pick % all.size()];
}

std::string show(const Eigen::VectorXd& x) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < x.size(); ++i) out << (i ? "," : "") << x(i);
  return out.str();
}

// Largest magnitude of the two states: the scale of the absolute errors of a trajectory.
double scaleOf(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1) {
  return std::max({1.0, x0.cwiseAbs().maxCoeff(), x1.cwiseAbs().maxCoeff()});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const auto& steering = steeringFor(data[0]);
  const bool raw = (data[1] & 1) == 0;
  const int n = steering.system().stateDimension();
  const auto& system = steering.system();
  std::vector<double> numbers(2 * n + 1, 0.0);
  std::size_t at = 2;
  for (std::size_t k = 0; k < numbers.size(); ++k) {
    if (raw && at + 8 <= size) {
      std::memcpy(&numbers[k], data + at, 8);
      at += 8;
    } else if (!raw && at + 2 <= size) {
      std::uint16_t v;
      std::memcpy(&v, data + at, 2);
      at += 2;
      const int i = static_cast<int>(k) % n;
      const bool position = i < system.positionDimension;
      const double lo = position ? -64.0 : 2.0 * system.lower(i);
      const double hi = position ? 64.0 : 2.0 * system.upper(i);
      numbers[k] =
          k == 2 * static_cast<std::size_t>(n) ? v / 65535.0 : lo + (hi - lo) * (v / 65535.0);
    }
  }
  const Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(numbers.data(), n);
  const Eigen::VectorXd x1 = Eigen::Map<const Eigen::VectorXd>(numbers.data() + n, n);
  const double fraction = numbers[2 * n];
  const std::string what = steering.system().name + " from " + show(x0) + " to " + show(x1);
  const bool finite = x0.allFinite() && x1.allFinite();

  btit::dynamics::SteerResult result;
  try {
    result = btit::dynamics::checkedSolve(steering, x0, x1, "fuzz");
  } catch (const btit::InputError&) {
    // Non-finite states must be refused; finite ones may be (beyond double range). Only the
    // short range of real problems must always have an answer.
    if (!raw && finite) violated("refused a state of the problem range: " + what);
    return 0;
  }
  if (!finite) violated("accepted a non-finite state: " + what);
  const double tau = result.tau;
  const double cost = result.cost;
  if (x0 == x1) {
    if (tau != 0.0 || cost != 0.0) violated("equal states, tau or cost not 0: " + what);
    return 0;
  }
  if (!(tau > 0.0 && cost >= tau * (1.0 - 1e-12))) {
    violated("need cost >= tau > 0, got tau " + std::to_string(tau) + " cost " +
             std::to_string(cost) + ": " + what);
  }
  if (steering.cost(x0.data(), x1.data()) != cost) violated("cost() differs from solve(): " + what);

  // Global optimality: the cost at tau* is c*, and no duration is cheaper. The costs are sums of
  // terms that cancel, so the comparison allows a relative error of 1e-6. costAt (a test aid,
  // evaluated without the solver's care) may itself cancel to nothing far beyond the range of
  // real problems: there the neighbours are compared only where it reproduces c*.
  const double tolerance = 1e-6 * cost;
  const double atOptimum = steering.costAt(x0.data(), x1.data(), tau);
  const bool costAtExact = std::abs(atOptimum - cost) <= tolerance;
  if (!raw && !costAtExact) {
    violated("costAt(tau*) = " + std::to_string(atOptimum) + " != c* = " + std::to_string(cost) +
             ": " + what);
  }
  for (const double factor : {0.5, 0.9, 0.99, 1.01, 1.1, 2.0}) {
    if (!costAtExact) break;
    const double other = steering.costAt(x0.data(), x1.data(), factor * tau);
    if (std::isfinite(other) && other < cost - tolerance) {
      violated("costAt(" + std::to_string(factor) + " tau*) = " + std::to_string(other) +
               " < c* = " + std::to_string(cost) + ": " + what);
    }
  }

  // The trajectory, as `btit steer --at` answers it: in the range of real problems it answers
  // at every t, from x0 to x1 with rounding errors of the largest coordinate's order; beyond
  // it, it may refuse (x(t) or u(t) beyond double range), and what it answers at 0 is x0.
  const btit::dynamics::Trajectory trajectory = steering.trajectory(x0.data(), x1.data(), result);
  if (trajectory.duration() != tau) violated("trajectory duration != tau*: " + what);
  const double scale = scaleOf(x0, x1);
  const double t = std::isfinite(fraction) ? tau * std::clamp(std::abs(fraction), 0.0, 1.0) : 0.5;
  for (const double when : {0.0, t, tau}) {
    btit::dynamics::TrajectoryPoint point;
    try {
      point = btit::dynamics::checkedTrajectoryAt(steering, x0, x1, result, when, "fuzz");
    } catch (const btit::InputError&) {
      if (!raw) violated("x(t) or u(t) not finite at t = " + std::to_string(when) + ": " + what);
      continue;
    }
    const Eigen::VectorXd* expected = when == 0.0 ? &x0 : when == tau && !raw ? &x1 : nullptr;
    if (expected && !((point.state - *expected).cwiseAbs().maxCoeff() <= 1e-6 * scale)) {
      violated("x(" + std::to_string(when) + ") = " + show(point.state) +
               " is not the end state: " + what);
    }
  }
  return 0;
}
