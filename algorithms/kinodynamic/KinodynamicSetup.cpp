#include "algorithms/kinodynamic/KinodynamicSetup.h"

#include <ompl/base/ScopedState.h>

#include <limits>

namespace btit::algorithms::kinodynamic {

namespace {

AdapterOptions resolved(AdapterOptions options, const Problem& problem) {
  if (!options.sampler.distribution) {
    options.sampler.distribution = defaultSampling(problem.system);
  }
  return options;
}

}  // namespace

KinodynamicSetup::KinodynamicSetup(const Problem& problem, const AdapterOptions& options)
    : options_(resolved(options, problem)),
      model_(std::make_shared<const SteeringModel>(problem, options.steeringCacheSize)),
      collision_(std::make_shared<const environments::CollisionChecker>(problem.world)) {
  auto space = std::make_shared<KinodynamicStateSpace>(
      model_, *options_.sampler.distribution, options.distanceWeight, options.sampler.seed);
  si_ = std::make_shared<ompl::base::SpaceInformation>(space);
  validity_ = std::make_shared<const KinodynamicValidityChecker>(si_, model_, collision_,
                                                                 options.checkStateBounds);
  // OMPL takes non-const pointers; the checkers are immutable apart from atomic counters.
  si_->setStateValidityChecker(std::const_pointer_cast<KinodynamicValidityChecker>(validity_));
  motionValidator_ = std::make_shared<const TrajectoryMotionValidator>(
      si_, model_, validity_, options.statesPerEdge, options.blockEdgeChecks);
  si_->setMotionValidator(std::const_pointer_cast<TrajectoryMotionValidator>(motionValidator_));
  si_->setup();

  objective_ =
      std::make_shared<KinodynamicObjective>(si_, model_, options.heuristic, options.sampler);
  pdef_ = std::make_shared<ompl::base::ProblemDefinition>(si_);
  ompl::base::ScopedState<> start(space);
  ompl::base::ScopedState<> goal(space);
  for (int i = 0; i < model_->stateDimension(); ++i) {
    start[static_cast<unsigned int>(i)] = problem.start(i);
    goal[static_cast<unsigned int>(i)] = problem.goal(i);
  }
  // The goal is the exact goal state (a goal region would need a final steering edge that the
  // planners do not add). GoalRegion::isSatisfied tests distance < threshold, so threshold 0
  // would accept nothing: planners that recognise the goal by isSatisfied (RRT*, which copies
  // the goal state from goal-biased samples) never found it. The smallest positive double
  // accepts the goal state itself and nothing else.
  pdef_->setStartAndGoalStates(start, goal, std::numeric_limits<double>::denorm_min());
  pdef_->setOptimizationObjective(objective_);
}

}  // namespace btit::algorithms::kinodynamic
