// `btit steer`: inspect one optimal steering edge.
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "common/Error.h"
#include "dynamics/CheckedSteering.h"
#include "dynamics/Steering.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/cli/Parse.h"

namespace btit::cli {

namespace {

constexpr const char* kSteerUsage =
    "usage: btit steer --system NAME|SYSTEM.json --from X0 --to X1 [--at T]\n"
    "       btit steer --problem PROBLEM.json [--from X0] [--to X1] [--at T]\n"
    "  prints {\"tau\": tau*, \"cost\": c*} of the optimal fixed-final-state,\n"
    "  free-final-time trajectory; --at T adds \"t\", \"state\" and \"control\".\n"
    "  X0, X1: comma-separated states. --system takes a built-in name (btit list systems)\n"
    "  or a file holding a system object (docs/ARCHITECTURE.md, \"System object\");\n"
    "  --problem takes a problem file's system, and its start and goal unless --from and\n"
    "  --to are given.\n";

}  // namespace

int runSteer(const Args& args) {
  const SteerOptions options = parseSteerOptions(args);
  if (options.help) {
    std::cout << kSteerUsage;
    return 0;
  }
  const dynamics::Steering steering(options.system);
  const Eigen::VectorXd& x0 = options.from;
  const Eigen::VectorXd& x1 = options.to;
  const std::string where = "--from " + options.fromText + " --to " + options.toText;
  const dynamics::SteerResult result = dynamics::checkedSolve(steering, x0, x1, where);

  // ordered_json keeps the fields in the order of the help text: tau, cost, then t, state, control.
  nlohmann::ordered_json out = {{"tau", result.tau}, {"cost", result.cost}};
  if (options.at) {
    const double at = *options.at;
    if (!(at >= 0.0 && at <= result.tau)) {
      throw InputError("--at: must be in [0, tau] = [0, " + formatDouble(result.tau) + "], got " +
                       formatDouble(at));
    }
    const dynamics::TrajectoryPoint point =
        dynamics::checkedTrajectoryAt(steering, x0, x1, result, at, where);
    out["t"] = at;
    out["state"] = std::vector<double>(point.state.data(), point.state.data() + point.state.size());
    out["control"] =
        std::vector<double>(point.control.data(), point.control.data() + point.control.size());
  }
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace btit::cli
