// Motion validation along the optimal steering trajectory, not the straight line.
#pragma once

#include <ompl/base/MotionValidator.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "algorithms/kinodynamic/StateValidity.h"
#include "algorithms/kinodynamic/SteeringModel.h"

namespace btit::algorithms::kinodynamic {

/// An edge x0 -> x1 is valid when the states x(t_i), t_i = i / N * tau*, i = 1..N, of its
/// optimal trajectory are all valid (collision-free and, if enabled, inside the full state
/// bounds). N = statesPerEdge (200 in the paper) regardless of the edge's length. The states
/// are visited in bisection order (N, N/2, N/4, 3N/4, ...) so that a collision is usually found
/// after a few checks. They are evaluated and tested in blocks of consecutive ranks (all
/// coordinates of a block at once, one coordinate over all its times at a time), and the
/// answer, the first invalid rank and every counter are those of checking them one by one.
class TrajectoryMotionValidator : public ompl::base::MotionValidator {
 public:
  /// A validator checking statesPerEdge states per edge with validity; blockChecks false
  /// makes checkRanks and checkMotion check one state at a time (checkTrajectoryOneByOne), the
  /// reference the block check must equal in every decision.
  TrajectoryMotionValidator(const ompl::base::SpaceInformationPtr& si,
                            std::shared_ptr<const SteeringModel> model,
                            std::shared_ptr<const KinodynamicValidityChecker> validity,
                            int statesPerEdge, bool blockChecks = true);

  /// True when the optimal trajectory from s1 to s2 is valid at all N checked states.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// Checks the states in time order; on failure lastValid holds the last valid checked state
  /// (when lastValid.first is not null) and its time fraction of tau* in lastValid.second.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override;

  /// Checks the states of ranks [begin, end) of checkOrder() (clamped to [0, N]) on the optimal
  /// trajectory from s1 to s2, with one steering solve and one trajectory build. Returns the rank
  /// of the first invalid state, or the clamped end when all are valid. Checking ranks [0, N) in
  /// any nested sequence of calls evaluates exactly the states checkMotion(s1, s2) evaluates, so
  /// an edge whose N ranks are all valid is exactly an edge checkMotion accepts. When tau* = 0
  /// (s1 = s2) the only state is s2, checked at rank 0. Counts the states it checks, and one
  /// motion (valid or invalid) when the call decides the edge: it finds an invalid state, or its
  /// range ends at rank N with every state valid.
  int checkRanks(const ompl::base::State* s1, const ompl::base::State* s2, int begin,
                 int end) const;
  /// The same with another resolution: order must be bisectionOrder(M) for the M states
  /// t_k = k / M tau* this check is about (a planner's own states-per-edge parameter).
  int checkRanks(const ompl::base::State* s1, const ompl::base::State* s2, int begin, int end,
                 const std::vector<int>& order) const;

  /// checkRanks on raw coordinates with the steering result of x0 -> x1 already known (no
  /// solve; for the edge-check benchmark): the same states, answer and counters.
  int checkTrajectory(const double* x0, const double* x1, const dynamics::SteerResult& result,
                      int begin, int end, const std::vector<int>& order) const;

  /// The same check one state at a time (Trajectory::state and the validity checker's isValid
  /// per rank, as before the block test): the reference that checkTrajectory equals in its
  /// answer and in every counter, for tests and benchmarks.
  int checkTrajectoryOneByOne(const double* x0, const double* x1,
                              const dynamics::SteerResult& result, int begin, int end,
                              const std::vector<int>& order) const;

  /// Called with x0 and x1 (stateDimension values each) whenever a check of an edge starts
  /// (checkRanks from rank 0, checkMotion), before it is checked: how experiments/bench records
  /// the edges of real runs. Not synchronised: set it before planning (it is const, as the
  /// setup hands the validator out); an empty function removes it.
  void setEdgeObserver(std::function<void(const double*, const double*)> observer) const {
    observer_ = std::move(observer);
  }

  /// States checked per edge (N).
  int statesPerEdge() const { return statesPerEdge_; }
  /// The order in which the indices 1..N are checked.
  const std::vector<int>& checkOrder() const { return order_; }
  /// Motions checked so far (both overloads, and checkRanks calls that decide an edge).
  std::uint64_t motionChecks() const { return motionChecks_.load(std::memory_order_relaxed); }
  /// Single states checked so far by this validator.
  std::uint64_t stateChecks() const { return stateChecks_.load(std::memory_order_relaxed); }

 private:
  // checkTrajectory from rank begin on, in blocks: adds the states it stands for to checked
  // and returns the first invalid rank (end when none).
  int checkBlocks(const dynamics::Trajectory& trajectory, const double* x1, double step, int begin,
                  int end, const std::vector<int>& order, std::uint64_t& checked) const;
  // Counts the states of a check and, when it decides the edge, the motion.
  void countDecided(std::uint64_t checked, int firstInvalid, int end, int statesPerEdge) const;

  std::shared_ptr<const SteeringModel> model_;
  std::shared_ptr<const KinodynamicValidityChecker> validity_;
  int statesPerEdge_;
  bool blockChecks_;
  std::vector<int> order_;
  mutable std::function<void(const double*, const double*)> observer_;
  mutable std::atomic<std::uint64_t> motionChecks_{0};
  mutable std::atomic<std::uint64_t> stateChecks_{0};
};

/// Indices 1..n in bisection order: n first, then the midpoints of ever finer halvings of
/// [0, n] in breadth-first order; every index appears exactly once.
std::vector<int> bisectionOrder(int n);

}  // namespace btit::algorithms::kinodynamic
