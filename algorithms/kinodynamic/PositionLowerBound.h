// A symmetric, consistent, admissible lower bound on the steering cost that depends only on
// the distance between two positions; AIT*'s reverse search needs such an edge heuristic.
#pragma once

#include <vector>

#include "dynamics/LtiSystem.h"

namespace btit::algorithms::kinodynamic {

/// h(x0, x1) = L(|p1 - p0|), a lower bound on c*(x0, x1) for any two states inside the state
/// bounds, in either direction.
///
/// For a double integrator (x = [p, v], v' = D a, no offset) L is the exact optimum of a
/// relaxation: project the motion onto the unit direction e of p1 - p0 (a 1D double integrator
/// q'' = e.u with |e.u| <= |u|), bound the endpoint speeds along e by V = |v_max| (the norm of
/// the largest absolute velocity bounds), and bound u^T R u below by k |u|^2. The optimum of
/// the 1D problem with free endpoint speeds in [-V, V] is to start and end at V and make up the
/// rest of the distance with the minimum-energy manoeuvre, so
///   L(d) = min over T > 0 of  T + 12 k (d - V T)_+^2 / T^3.
/// L is nondecreasing and subadditive, hence consistent (triangle inequality), and symmetric.
/// For any other system the same relaxation is applied to each position axis that is a double
/// integrator of its own input (the quadrotor's z) and h is the largest of those per-axis
/// bounds; without such an axis h = 0 (sound, uninformative). See algorithms/README.md.
class PositionLowerBound {
 public:
  /// Derives V and k from a double integrator's bounds and R; any other system gives L = 0.
  explicit PositionLowerBound(const dynamics::LtiSystem& system);

  /// L(|p1 - p0|) for two full states (positions are their first coordinates).
  double operator()(const double* x0, const double* x1) const;
  /// L(d) for a position distance d >= 0 (double integrators; 0 in the per-axis fallback).
  double ofDistance(double distance) const;
  /// False when the bound is identically zero (no double-integrator structure found).
  bool informative() const { return informative_; }
  /// Number of per-axis bounds in the fallback (0 for a double integrator).
  int axisCount() const { return static_cast<int>(axes_.size()); }
  /// Lower bound k of u^T R u / |D u|^2 used by the bound (double integrators).
  double energyWeight() const { return energyWeight_; }
  /// min over T > 0 of T + 12 k (d - V T)_+^2 / T^3, the relaxed optimum (see class comment).
  static double relaxedCost(double d, double speed, double energyWeight);

 private:
  // One double-integrator position axis of a larger system.
  struct Axis {
    int position = 0;
    double speed = 0.0;
    double energyWeight = 0.0;
  };
  int positionDimension_ = 0;
  bool informative_ = false;
  double speed_ = 0.0;
  double energyWeight_ = 0.0;
  std::vector<Axis> axes_;
};

}  // namespace btit::algorithms::kinodynamic
