#include "algorithms/planners/MotionChecks.h"

#include <ompl/base/DiscreteMotionValidator.h>

#include <algorithm>
#include <string>

#include "algorithms/kinodynamic/TrajectoryMotionValidator.h"
#include "common/Error.h"

namespace btit::planners {

namespace ob = ompl::base;
using algorithms::kinodynamic::TrajectoryMotionValidator;

MotionChecks::MotionChecks(ob::SpaceInformationPtr si, int statesPerEdge, bool allowFastPath)
    : si_(std::move(si)), statesPerEdge_(statesPerEdge) {
  if (statesPerEdge < 1) {
    throw InputError("MotionChecks: states per edge must be >= 1, got " +
                     std::to_string(statesPerEdge));
  }
  const ob::MotionValidator* motionValidator = si_->getMotionValidator().get();
  const auto* validator = dynamic_cast<const TrajectoryMotionValidator*>(motionValidator);
  if (allowFastPath && validator != nullptr) {
    validator_ = validator;
    if (validator->statesPerEdge() != statesPerEdge) {
      order_ = algorithms::kinodynamic::bisectionOrder(statesPerEdge);
    }
    return;
  }
  scratch_ = si_->allocState();
  if (validator != nullptr) {
    order_ = algorithms::kinodynamic::bisectionOrder(statesPerEdge);
    return;
  }
  // Not btit's adapter: the space's resolution decides N per edge, as for OMPL's planners.
  statesPerEdge_ = 0;
  userValidator_ = dynamic_cast<const ob::DiscreteMotionValidator*>(motionValidator) == nullptr;
}

MotionChecks::~MotionChecks() {
  if (scratch_ != nullptr) si_->freeState(scratch_);
}

int MotionChecks::statesPerEdgeOf(const ob::SpaceInformationPtr& si, int fallback) {
  const auto* validator =
      dynamic_cast<const TrajectoryMotionValidator*>(si->getMotionValidator().get());
  return validator != nullptr ? validator->statesPerEdge() : fallback;
}

int MotionChecks::statesPerEdgeOf(const ob::SpaceInformationPtr& si, const ob::State* from,
                                  const ob::State* to) {
  const auto* validator =
      dynamic_cast<const TrajectoryMotionValidator*>(si->getMotionValidator().get());
  if (validator != nullptr) return validator->statesPerEdge();
  return std::max(1, static_cast<int>(si->getStateSpace()->validSegmentCount(from, to)));
}

int MotionChecks::statesPerEdge(const ob::State* from, const ob::State* to) const {
  if (statesPerEdge_ > 0) return statesPerEdge_;
  return std::max(1, static_cast<int>(si_->getStateSpace()->validSegmentCount(from, to)));
}

int MotionChecks::check(const ob::State* from, const ob::State* to, int begin, int end) {
  const int n = statesPerEdge(from, to);
  begin = std::clamp(begin, 0, n);
  end = std::clamp(end, begin, n);
  if (begin == end) return end;
  if (validator_ != nullptr) {
    const std::uint64_t before = validator_->stateChecks();
    const int result = order_.empty() ? validator_->checkRanks(from, to, begin, end)
                                      : validator_->checkRanks(from, to, begin, end, order_);
    stateChecks_ += validator_->stateChecks() - before;
    return result;
  }
  const std::vector<int>* order = &order_;
  if (statesPerEdge_ == 0) {
    auto found = orders_.find(n);
    if (found == orders_.end()) {
      found = orders_.emplace(n, algorithms::kinodynamic::bisectionOrder(n)).first;
    }
    order = &found->second;
  }
  const auto* space = si_->getStateSpace().get();
  for (int rank = begin; rank < end; ++rank) {
    ++stateChecks_;
    const int index = (*order)[static_cast<std::size_t>(rank)];
    const ob::State* state = to;
    if (index != n) {
      space->interpolate(from, to, static_cast<double>(index) / n, scratch_);
      state = scratch_;
    }
    if (!si_->isValid(state)) return rank;
  }
  // Every state of the edge is valid: a user's motion validator has the last word.
  if (end == n && userValidator_ && !si_->checkMotion(from, to)) return n - 1;
  return end;
}

}  // namespace btit::planners
