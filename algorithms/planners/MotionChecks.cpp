#include "algorithms/planners/MotionChecks.h"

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
  const auto* validator =
      dynamic_cast<const TrajectoryMotionValidator*>(si_->getMotionValidator().get());
  if (allowFastPath && validator != nullptr) {
    validator_ = validator;
    if (validator->statesPerEdge() != statesPerEdge) {
      order_ = algorithms::kinodynamic::bisectionOrder(statesPerEdge);
    }
  } else {
    order_ = algorithms::kinodynamic::bisectionOrder(statesPerEdge);
    scratch_ = si_->allocState();
  }
}

MotionChecks::~MotionChecks() {
  if (scratch_ != nullptr) si_->freeState(scratch_);
}

int MotionChecks::statesPerEdgeOf(const ob::SpaceInformationPtr& si, int fallback) {
  const auto* validator =
      dynamic_cast<const TrajectoryMotionValidator*>(si->getMotionValidator().get());
  return validator != nullptr ? validator->statesPerEdge() : fallback;
}

int MotionChecks::check(const ob::State* from, const ob::State* to, int begin, int end) {
  begin = std::clamp(begin, 0, statesPerEdge_);
  end = std::clamp(end, begin, statesPerEdge_);
  if (begin == end) return end;
  if (validator_ != nullptr) {
    const std::uint64_t before = validator_->stateChecks();
    const int result = order_.empty() ? validator_->checkRanks(from, to, begin, end)
                                      : validator_->checkRanks(from, to, begin, end, order_);
    stateChecks_ += validator_->stateChecks() - before;
    return result;
  }
  const auto* space = si_->getStateSpace().get();
  for (int rank = begin; rank < end; ++rank) {
    ++stateChecks_;
    const int index = order_[static_cast<std::size_t>(rank)];
    const ob::State* state = to;
    if (index != statesPerEdge_) {
      space->interpolate(from, to, static_cast<double>(index) / statesPerEdge_, scratch_);
      state = scratch_;
    }
    if (!si_->isValid(state)) return rank;
  }
  return end;
}

}  // namespace btit::planners
