// The solution file of `btit plan` (docs/ARCHITECTURE.md, "Solution file"): waypoints, re-steered
// segments and a dense trajectory.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "dynamics/Steering.h"

namespace btit::cli {

/// The contract's keys for a solution through waypoints: "system" (its name),
/// "system_definition" (its system object), "state_bounds", "cost", "duration", "waypoints",
/// "segments" [{duration, cost}] and "trajectory" [{t, x}]. Every segment is
/// re-steered with steering (costs are not taken from the planner) and sampled at
/// statesPerSegment + 1 states including both ends (the join appears once). The caller adds
/// "planner" and any extra keys.
/// The most trajectory states per segment a solution file holds: a file at states_per_edge =
/// 1e6 would hold gigabytes (the planner still checks every one of its states).
inline constexpr int kMaxTrajectoryStatesPerSegment = 10000;

nlohmann::json solutionToJson(const dynamics::Steering& steering,
                              const std::vector<Eigen::VectorXd>& waypoints, int statesPerSegment);

}  // namespace btit::cli
