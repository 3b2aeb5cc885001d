// Nested, exact checks of directed edges along their steering trajectories, for planners that
// check an edge a little at a time (EIT*'s sparse checks, and any lazy planner).
#pragma once

#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <vector>

namespace btit::algorithms::kinodynamic {
class TrajectoryMotionValidator;
}

namespace btit::planners {

/// Checks the states of an edge from -> to by *rank*: the N states x(t_k), t_k = k / N, k = 1..N,
/// of the edge are visited in bisection order (kinodynamic::bisectionOrder(N): k = N, N/2, N/4,
/// 3N/4, ...), and check(from, to, begin, end) evaluates the states of ranks [begin, end) of that
/// order. A planner that checks [0, n1), then [n1, n2), ... up to N has evaluated each of the N
/// states exactly once, and the first n ranks are always the coarsest n-point cover of the edge.
///
/// With the btit adapter (si's motion validator is a TrajectoryMotionValidator) the states are
/// those of the optimal steering trajectory, one steering solve serves one call, and when N is
/// the validator's own an edge whose N ranks are valid is exactly an edge that si->checkMotion
/// accepts (another N checks the same trajectory at t_k = k / N instead). In any other
/// OMPL program it falls back to si->getStateSpace()->interpolate(from, to, t) and si->isValid,
/// which for the kinodynamic space is the same trajectory and for a geometric space the straight
/// line that OMPL's DiscreteMotionValidator would check (on its own grid).
class MotionChecks {
 public:
  /// Checks for si with N = statesPerEdge states per edge (N >= 1); uses the adapter's fast path
  /// when si's motion validator is a TrajectoryMotionValidator (and allowFastPath).
  MotionChecks(ompl::base::SpaceInformationPtr si, int statesPerEdge, bool allowFastPath = true);
  ~MotionChecks();
  MotionChecks(const MotionChecks&) = delete;
  MotionChecks& operator=(const MotionChecks&) = delete;

  /// States per edge, N: the rank after the last.
  int statesPerEdge() const { return statesPerEdge_; }
  /// Whether checks go through the adapter's TrajectoryMotionValidator.
  bool usesTrajectoryValidator() const { return validator_ != nullptr; }
  /// Checks ranks [begin, end) (clamped to [0, N]) of from -> to; returns the rank of the first
  /// invalid state, or the clamped end when every checked state is valid.
  int check(const ompl::base::State* from, const ompl::base::State* to, int begin, int end);
  /// States checked so far by this object.
  std::uint64_t stateChecks() const { return stateChecks_; }

  /// The N of si's motion validator when it is a TrajectoryMotionValidator, else fallback.
  static int statesPerEdgeOf(const ompl::base::SpaceInformationPtr& si, int fallback);

 private:
  ompl::base::SpaceInformationPtr si_;
  int statesPerEdge_;
  const algorithms::kinodynamic::TrajectoryMotionValidator* validator_ = nullptr;
  std::vector<int> order_;
  ompl::base::State* scratch_ = nullptr;
  std::uint64_t stateChecks_ = 0;
};

}  // namespace btit::planners
