// Nested, exact checks of directed edges along their steering trajectories, for planners that
// check an edge a little at a time (EIT*'s sparse checks, and any lazy planner).
#pragma once

#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <unordered_map>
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
/// N per edge. With the btit adapter (si's motion validator is a TrajectoryMotionValidator) N is
/// fixed, the constructor's (the paper checks 200 states whatever the edge's length); the states
/// are those of the optimal steering trajectory, one steering solve serves one call, and when N
/// is the validator's own an edge whose N ranks are valid is exactly an edge that
/// si->checkMotion accepts (another N checks the same trajectory at t_k = k / N instead).
/// In any other OMPL program N follows the space's validity-checking resolution the way OMPL's
/// DiscreteMotionValidator does, N(from, to) = si->getStateSpace()->validSegmentCount(from, to)
/// (at least 1), so setStateValidityCheckingResolution changes what is checked; the states are
/// si->getStateSpace()->interpolate(from, to, k / N) checked by si->isValid: for a geometric
/// space exactly the states DiscreteMotionValidator::checkMotion checks. When si's motion
/// validator is a user's own (neither of the two), an edge whose N ranks are valid is also put
/// to si->checkMotion, so that validator's verdict is honoured.
class MotionChecks {
 public:
  /// Checks for si. With the adapter's TrajectoryMotionValidator (and allowFastPath) N is
  /// statesPerEdge (>= 1) for every edge and checks take the validator's fast path; without the
  /// fast path but on a TrajectoryMotionValidator, N is statesPerEdge too and the states come
  /// from interpolate; otherwise N is the space's validSegmentCount per edge.
  MotionChecks(ompl::base::SpaceInformationPtr si, int statesPerEdge, bool allowFastPath = true);
  ~MotionChecks();
  MotionChecks(const MotionChecks&) = delete;
  MotionChecks& operator=(const MotionChecks&) = delete;

  /// The fixed N of every edge, or 0 when N follows the space's resolution per edge.
  int statesPerEdge() const { return statesPerEdge_; }
  /// N of the edge from -> to: the rank after its last.
  int statesPerEdge(const ompl::base::State* from, const ompl::base::State* to) const;
  /// Whether checks go through the adapter's TrajectoryMotionValidator.
  bool usesTrajectoryValidator() const { return validator_ != nullptr; }
  /// Checks ranks [begin, end) (clamped to [0, N]) of from -> to; returns the rank of the first
  /// invalid state, or the clamped end when every checked state is valid.
  int check(const ompl::base::State* from, const ompl::base::State* to, int begin, int end);
  /// States checked so far by this object.
  std::uint64_t stateChecks() const { return stateChecks_; }

  /// The N of si's motion validator when it is a TrajectoryMotionValidator, else fallback.
  static int statesPerEdgeOf(const ompl::base::SpaceInformationPtr& si, int fallback);
  /// N of the edge from -> to as MotionChecks(si, statesPerEdgeOf(si, ...)) checks it: the N of
  /// si's TrajectoryMotionValidator, else the space's validSegmentCount(from, to) (at least 1).
  static int statesPerEdgeOf(const ompl::base::SpaceInformationPtr& si,
                             const ompl::base::State* from, const ompl::base::State* to);

 private:
  ompl::base::SpaceInformationPtr si_;
  int statesPerEdge_;
  const algorithms::kinodynamic::TrajectoryMotionValidator* validator_ = nullptr;
  std::vector<int> order_;                            // the fixed N's order (fixed N only)
  std::unordered_map<int, std::vector<int>> orders_;  // per-edge N -> its order
  bool userValidator_ = false;  // si's motion validator is a user's: also ask checkMotion
  ompl::base::State* scratch_ = nullptr;
  std::uint64_t stateChecks_ = 0;
};

}  // namespace btit::planners
