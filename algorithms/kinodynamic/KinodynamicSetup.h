// Builds OMPL's SpaceInformation and ProblemDefinition for a kinodynamic Problem.
#pragma once

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>

#include <functional>
#include <memory>

#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/HeuristicMode.h"
#include "algorithms/kinodynamic/KinodynamicObjective.h"
#include "algorithms/kinodynamic/KinodynamicStateSpace.h"
#include "algorithms/kinodynamic/StateValidity.h"
#include "algorithms/kinodynamic/SteeringModel.h"
#include "algorithms/kinodynamic/TrajectoryMotionValidator.h"
#include "environments/CollisionChecker.h"

namespace btit::algorithms::kinodynamic {

/// Options of the adapter; the defaults are the paper's.
struct AdapterOptions {
  /// Trajectory states checked per edge (the paper: 200).
  int statesPerEdge = 200;
  /// Check velocities, attitudes and rates against the state bounds, not only positions.
  bool checkStateBounds = true;
  /// Edge heuristic; the planner registry says which one each planner needs.
  HeuristicMode heuristic = HeuristicMode::Steering;
  /// Sampler options, the sampling distribution included.
  SamplerOptions sampler;
  /// Weight of the non-position coordinates in the neighbour distance (1: plain Euclidean).
  double distanceWeight = 1.0;
  /// Slots of the directed-edge steering cache (0 disables it); see SteeringModel.
  std::size_t steeringCacheSize = std::size_t{1} << 16;
  /// Check an edge's states in blocks with bounds proofs (false: one at a time, the reference
  /// the tests compare it with; the same decisions either way, issue 31).
  bool blockEdgeChecks = true;
};

/// Everything a planner needs for one problem, wired together: the state space with
/// steering interpolation, the validity checker, the trajectory motion validator, the
/// kinodynamic objective, and a problem definition with the start and the goal state.
class KinodynamicSetup {
 public:
  /// Builds and sets up the space information for problem with options.
  KinodynamicSetup(const Problem& problem, const AdapterOptions& options);

  /// The space information (set up).
  const ompl::base::SpaceInformationPtr& spaceInformation() const { return si_; }
  /// The problem definition: start, goal state, objective.
  const ompl::base::ProblemDefinitionPtr& problemDefinition() const { return pdef_; }
  /// The problem and steering function, with the steering-call counter.
  const std::shared_ptr<const SteeringModel>& model() const { return model_; }
  /// The collision checker (counts its checks).
  const std::shared_ptr<const environments::CollisionChecker>& collisionChecker() const {
    return collision_;
  }
  /// The state validity checker.
  const std::shared_ptr<const KinodynamicValidityChecker>& validityChecker() const {
    return validity_;
  }
  /// The motion validator (counts motions and states checked).
  const std::shared_ptr<const TrajectoryMotionValidator>& motionValidator() const {
    return motionValidator_;
  }
  /// The objective.
  const std::shared_ptr<KinodynamicObjective>& objective() const { return objective_; }
  /// The options this setup was built with, the sampling distribution resolved.
  const AdapterOptions& options() const { return options_; }

 private:
  AdapterOptions options_;
  std::shared_ptr<const SteeringModel> model_;
  std::shared_ptr<const environments::CollisionChecker> collision_;
  ompl::base::SpaceInformationPtr si_;
  std::shared_ptr<const KinodynamicValidityChecker> validity_;
  std::shared_ptr<const TrajectoryMotionValidator> motionValidator_;
  std::shared_ptr<KinodynamicObjective> objective_;
  ompl::base::ProblemDefinitionPtr pdef_;
};

}  // namespace btit::algorithms::kinodynamic
