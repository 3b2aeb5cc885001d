#include "algorithms/kinodynamic/TrajectoryMotionValidator.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <deque>
#include <utility>

#include "common/Error.h"

namespace btit::algorithms::kinodynamic {

namespace {

const double* valuesOf(const ompl::base::State* state) {
  return state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}

}  // namespace

std::vector<int> bisectionOrder(int n) {
  std::vector<int> order;
  if (n < 1) {
    return order;
  }
  order.reserve(static_cast<std::size_t>(n));
  order.push_back(n);
  std::deque<std::pair<int, int>> intervals{{0, n}};
  while (!intervals.empty()) {
    const auto [low, high] = intervals.front();
    intervals.pop_front();
    if (high - low < 2) {
      continue;
    }
    const int mid = low + (high - low) / 2;
    order.push_back(mid);
    intervals.emplace_back(low, mid);
    intervals.emplace_back(mid, high);
  }
  return order;
}

TrajectoryMotionValidator::TrajectoryMotionValidator(
    const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const SteeringModel> model,
    std::shared_ptr<const KinodynamicValidityChecker> validity, int statesPerEdge)
    : ompl::base::MotionValidator(si),
      model_(std::move(model)),
      validity_(std::move(validity)),
      statesPerEdge_(statesPerEdge),
      order_(bisectionOrder(statesPerEdge)) {
  if (statesPerEdge < 1) {
    throw InputError(
        describeInput("--states-per-edge", "",
                      "must be a positive integer, got " + std::to_string(statesPerEdge)));
  }
}

bool TrajectoryMotionValidator::checkMotion(const ompl::base::State* s1,
                                            const ompl::base::State* s2) const {
  // Every rank of the bisection order: the same states, in the same order, as any nested
  // sequence of checkRanks calls covering [0, N). Counted as one motion.
  return checkRanks(s1, s2, 0, statesPerEdge_) == statesPerEdge_;
}

int TrajectoryMotionValidator::checkRanks(const ompl::base::State* s1, const ompl::base::State* s2,
                                          int begin, int end) const {
  return checkRanks(s1, s2, begin, end, order_);
}

int TrajectoryMotionValidator::checkRanks(const ompl::base::State* s1, const ompl::base::State* s2,
                                          int begin, int end, const std::vector<int>& order) const {
  const int statesPerEdge = static_cast<int>(order.size());
  begin = std::clamp(begin, 0, statesPerEdge);
  end = std::clamp(end, begin, statesPerEdge);
  if (begin == end) {
    return end;
  }
  const double* x0 = valuesOf(s1);
  const double* x1 = valuesOf(s2);
  const auto result = model_->solve(x0, x1);
  std::uint64_t checked = 0;
  int firstInvalid = end;
  if (result.tau <= 0.0) {
    // checkMotion checks s2 alone; the other ranks stand for the same state.
    if (begin == 0) {
      checked = 1;
      if (!validity_->isValid(x1)) firstInvalid = 0;
    }
  } else {
    // Per-thread scratch: building the trajectory into reused storage allocates nothing (the
    // validator is const and may be shared by threads).
    thread_local dynamics::Trajectory trajectory;
    thread_local std::vector<double> x;
    model_->trajectory(x0, x1, result, trajectory);
    x.resize(static_cast<std::size_t>(model_->stateDimension()));
    const double step = result.tau / statesPerEdge;
    for (int rank = begin; rank < end; ++rank) {
      ++checked;
      const int index = order[static_cast<std::size_t>(rank)];
      const double* state = x1;
      if (index != statesPerEdge) {
        trajectory.state(index * step, x.data());
        state = x.data();
      }
      if (!validity_->isValid(state)) {
        firstInvalid = rank;
        break;
      }
    }
  }
  stateChecks_.fetch_add(checked, std::memory_order_relaxed);
  // The edge is decided (an invalid state, or its last rank checked valid): one motion.
  if (firstInvalid < end || end == statesPerEdge) {
    motionChecks_.fetch_add(1, std::memory_order_relaxed);
    if (firstInvalid < end) {
      ++invalid_;
    } else {
      ++valid_;
    }
  }
  return firstInvalid;
}

bool TrajectoryMotionValidator::checkMotion(
    const ompl::base::State* s1, const ompl::base::State* s2,
    std::pair<ompl::base::State*, double>& lastValid) const {
  motionChecks_.fetch_add(1, std::memory_order_relaxed);
  const double* x0 = valuesOf(s1);
  const double* x1 = valuesOf(s2);
  const auto result = model_->solve(x0, x1);
  const auto trajectory = model_->trajectory(x0, x1, result);
  const int n = model_->stateDimension();
  std::vector<double> x(static_cast<std::size_t>(n));
  const int count = result.tau <= 0.0 ? 1 : statesPerEdge_;
  const double step = result.tau / count;
  std::uint64_t checked = 0;
  int firstInvalid = 0;
  for (int index = 1; index <= count; ++index) {
    ++checked;
    const double* state = x1;
    if (index != count) {
      trajectory.state(index * step, x.data());
      state = x.data();
    }
    if (!validity_->isValid(state)) {
      firstInvalid = index;
      break;
    }
  }
  stateChecks_.fetch_add(checked, std::memory_order_relaxed);
  if (firstInvalid == 0) {
    ++valid_;
    return true;
  }
  const int lastValidIndex = firstInvalid - 1;
  if (lastValid.first != nullptr) {
    double* out = lastValid.first->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    if (lastValidIndex == 0) {
      std::copy(x0, x0 + n, out);
    } else {
      trajectory.state(lastValidIndex * step, out);
    }
  }
  lastValid.second = static_cast<double>(lastValidIndex) / count;
  ++invalid_;
  return false;
}

}  // namespace btit::algorithms::kinodynamic
