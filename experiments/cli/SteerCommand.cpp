// `btit steer`: inspect one optimal steering edge.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/Error.h"
#include "dynamics/CheckedSteering.h"
#include "dynamics/Steering.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/cli/Parse.h"

namespace btit::cli {

namespace {

void printVector(std::ostream& out, const double* v, int n) {
  out << "[";
  for (int i = 0; i < n; ++i) out << (i ? ", " : "") << formatDouble(v[i]);
  out << "]";
}

constexpr const char* kSteerUsage =
    "usage: btit steer --system NAME --from X0 --to X1 [--at T]\n"
    "  prints {\"tau\": tau*, \"cost\": c*} of the optimal fixed-final-state,\n"
    "  free-final-time trajectory; --at T adds \"t\", \"state\" and \"control\".\n"
    "  X0, X1: comma-separated states.\n";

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
  const std::optional<double>& at = options.at;
  const dynamics::SteerResult result = dynamics::checkedSolve(
      steering, x0, x1, "--from " + options.fromText + " --to " + options.toText);

  std::ostringstream out;
  out << "{\"tau\": " << formatDouble(result.tau) << ", \"cost\": " << formatDouble(result.cost);
  if (at) {
    if (!(*at >= 0.0 && *at <= result.tau)) {
      throw InputError("--at: must be in [0, tau] = [0, " + formatDouble(result.tau) + "], got " +
                       formatDouble(*at));
    }
    const dynamics::TrajectoryPoint point = dynamics::checkedTrajectoryAt(
        steering, x0, x1, result, *at, "--from " + options.fromText + " --to " + options.toText);
    const Eigen::VectorXd& state = point.state;
    const Eigen::VectorXd& control = point.control;
    out << ", \"t\": " << formatDouble(*at) << ", \"state\": ";
    printVector(out, state.data(), static_cast<int>(state.size()));
    out << ", \"control\": ";
    printVector(out, control.data(), static_cast<int>(control.size()));
  }
  out << "}\n";
  std::cout << out.str();
  return 0;
}

}  // namespace btit::cli
