#include "dynamics/PolynomialRoots.h"

#include <algorithm>
#include <cmath>

namespace btit::dynamics {

// Found by isolating the roots of every derivative in turn (between two consecutive roots of
// q', q is monotone and has at most one root). Returns how many were written to `minima`.
int risingRoots(const double* q, int degree, double hi, double* minima) {
  // The k-th derivative's coefficients are q_k, ..., q_degree times positive factors. From the
  // lowest k = top at which none of those is negative (q's leading coefficient is positive),
  // q^(k) has no root in (0, hi] and every derivative above it has none either: isolating
  // their roots finds nothing (the values at 0 and hi of a polynomial with coefficients >= 0
  // are >= 0, with no sign change), so the isolation starts at level top - 1 with no critical
  // points, exactly where the whole cascade would arrive: the same roots, bit for bit, without
  // the levels above.
  int top = degree;
  if (q[degree] > 0.0) {
    while (top > 1 && q[top - 1] >= 0.0) --top;
  }
  const bool skip = top <= degree - 2;
  const int deepest = skip ? top - 1 : degree - 2;  // the highest derivative used
  // derivatives[level] holds the level-th derivative's coefficients (degree - level).
  double derivatives[kMaxPolynomialCoefficients][kMaxPolynomialCoefficients];
  std::copy(q, q + degree + 1, derivatives[0]);
  double magnitude = 0.0;  // finite when every coefficient is
  for (int k = 0; k <= degree; ++k) magnitude += std::abs(q[k]);
  for (int level = 1; level <= deepest; ++level) {
    const int d = degree - level;
    for (int k = 0; k <= d; ++k) {
      derivatives[level][k] = derivatives[level - 1][k + 1] * (k + 1);
      magnitude += std::abs(derivatives[level][k]);
    }
  }
  // With finite coefficients, Horner's scheme at 0 gives the constant coefficient (up to the
  // sign of a zero, which no comparison below distinguishes): it is not evaluated.
  const bool finite = std::isfinite(magnitude);
  // Roots of the quadratic (degree-2) derivative in closed form (the stable formula).
  double critical[kMaxPolynomialCoefficients];
  int count = 0;
  if (!skip) {
    // Scaled to a largest coefficient of 1 when a coefficient is extreme: squaring one of 1e306
    // would overflow the discriminant and lose the roots. (Only then, so that the roots of real
    // problems are computed exactly as before.)
    const double* unscaled = derivatives[degree - 2];
    const double largest =
        std::max({std::abs(unscaled[0]), std::abs(unscaled[1]), std::abs(unscaled[2])});
    const double scale = largest > 1e100 || (largest > 0.0 && largest < 1e-100) ? largest : 1.0;
    const double quad[3] = {unscaled[0] / scale, unscaled[1] / scale, unscaled[2] / scale};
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
  double points[kMaxPolynomialCoefficients + 2];
  double values[kMaxPolynomialCoefficients + 2];
  for (int level = skip ? top - 1 : degree - 3; level >= 0; --level) {
    const double* poly = derivatives[level];
    const int d = degree - level;
    int np = 0;
    points[np++] = 0.0;
    for (int i = 0; i < count; ++i) points[np++] = critical[i];
    points[np++] = hi;
    values[0] = finite ? poly[0] : horner(poly, d, 0.0);
    for (int i = 1; i < np; ++i) values[i] = horner(poly, d, points[i]);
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

}  // namespace btit::dynamics
