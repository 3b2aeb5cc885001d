#include "experiments/cli/SolutionWriter.h"

#include "algorithms/SystemJson.h"

namespace btit::cli {

namespace {

nlohmann::json toJson(const Eigen::VectorXd& x) {
  return nlohmann::json(std::vector<double>(x.data(), x.data() + x.size()));
}

}  // namespace

nlohmann::json solutionToJson(const dynamics::Steering& steering,
                              const std::vector<Eigen::VectorXd>& waypoints, int statesPerSegment) {
  nlohmann::json solution;
  solution["system"] = steering.system().name;
  // The whole model and the bounds it was planned in, so that a reader (worldcheck.py,
  // render.py) can follow any system, built in or not.
  solution["system_definition"] = algorithms::systemToJson(steering.system());
  const auto values = [](const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  solution["state_bounds"] = {{"lower", values(steering.system().lower)},
                              {"upper", values(steering.system().upper)}};
  nlohmann::json points = nlohmann::json::array();
  nlohmann::json segments = nlohmann::json::array();
  nlohmann::json trajectory = nlohmann::json::array();
  double cost = 0.0;
  double time = 0.0;
  for (const auto& waypoint : waypoints) {
    points.push_back(toJson(waypoint));
  }
  if (!waypoints.empty()) {
    trajectory.push_back({{"t", 0.0}, {"x", toJson(waypoints.front())}});
  }
  Eigen::VectorXd x(steering.system().stateDimension());
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const auto& from = waypoints[i];
    const auto& to = waypoints[i + 1];
    const auto result = steering.solve(from, to);
    segments.push_back({{"duration", result.tau}, {"cost", result.cost}});
    cost += result.cost;
    if (result.tau > 0.0) {
      const auto segment = steering.trajectory(from.data(), to.data(), result);
      for (int k = 1; k < statesPerSegment; ++k) {
        const double t = result.tau * k / statesPerSegment;
        segment.state(t, x.data());
        trajectory.push_back({{"t", time + t}, {"x", toJson(x)}});
      }
    }
    time += result.tau;
    // The segment's end is written as the exact waypoint, not a polynomial evaluation.
    trajectory.push_back({{"t", time}, {"x", toJson(to)}});
  }
  solution["cost"] = cost;
  solution["duration"] = time;
  solution["waypoints"] = points;
  solution["segments"] = segments;
  solution["trajectory"] = trajectory;
  return solution;
}

}  // namespace btit::cli
