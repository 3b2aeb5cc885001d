// `btit steer`: inspect one optimal steering edge.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "common/Error.h"
#include "dynamics/Steering.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Parse.h"

namespace btit::cli {

int runSteer(const Args& args) {
  std::string systemName;
  std::string from;
  std::string to;
  std::optional<double> at;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& flag = args[k];
    if (flag == "--help" || flag == "-h") {
      std::cout << "usage: btit steer --system NAME --from X0 --to X1 [--at T]\n"
                   "  prints {\"tau\": tau*, \"cost\": c*} of the optimal fixed-final-state,\n"
                   "  free-final-time trajectory; --at T adds \"t\", \"state\" and \"control\".\n"
                   "  X0, X1: comma-separated states.\n";
      return 0;
    }
    if (flag == "--system") {
      systemName = requireValue(args, k, flag);
    } else if (flag == "--from") {
      from = requireValue(args, k, flag);
    } else if (flag == "--to") {
      to = requireValue(args, k, flag);
    } else if (flag == "--at") {
      at = parseDouble(requireValue(args, k, flag), flag);
    } else {
      throw InputError("unknown option '" + flag + "' (see btit steer --help)");
    }
  }
  if (systemName.empty()) throw InputError("--system: required (e.g. double_integrator_2d)");
  if (from.empty()) throw InputError("--from: required (comma-separated start state)");
  if (to.empty()) throw InputError("--to: required (comma-separated end state)");

  const dynamics::Steering steering(dynamics::makeSystem(systemName));
  const Eigen::VectorXd x0 = parseVector(from, "--from", steering.system().stateDimension());
  const Eigen::VectorXd x1 = parseVector(to, "--to", steering.system().stateDimension());
  const dynamics::SteerResult result = steering.solve(x0, x1);
  // Far apart or very fast states can take tau* or c* beyond double range; states that differ
  // below double resolution of the Gramian can come out as cost 0. Neither is an answer.
  if (!std::isfinite(result.tau) || !std::isfinite(result.cost)) {
    throw InputError("--from " + from + " --to " + to +
                     ": the optimal cost is beyond double precision (tau = " +
                     formatDouble(result.tau) + ", cost = " + formatDouble(result.cost) + ")");
  }
  if (x0 != x1 && !(result.cost > 0.0)) {
    throw InputError("--from " + from + " --to " + to +
                     ": the states differ by less than steering resolves (cost " +
                     formatDouble(result.cost) + ")");
  }

  // ordered_json keeps the fields in the order of the help text: tau, cost, then t, state, control.
  nlohmann::ordered_json out = {{"tau", result.tau}, {"cost", result.cost}};
  if (at) {
    if (!(*at >= 0.0 && *at <= result.tau)) {
      throw InputError("--at: must be in [0, tau] = [0, " + formatDouble(result.tau) + "], got " +
                       formatDouble(*at));
    }
    const dynamics::Trajectory trajectory = steering.trajectory(x0.data(), x1.data(), result);
    std::vector<double> state(steering.system().stateDimension());
    std::vector<double> control(steering.system().inputDimension());
    trajectory.state(*at, state.data());
    trajectory.control(*at, control.data());
    out["t"] = *at;
    out["state"] = state;
    out["control"] = control;
  }
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace btit::cli
