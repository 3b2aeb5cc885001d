// The command-line parsers of the btit subcommands, separate from running them: each turns the
// arguments after the subcommand's name into its options, or throws InputError naming the
// option and the value. Nothing here plans, reads a results directory or writes a file (the
// cli fuzz target, tests/fuzz/CliFuzz.cpp, calls them on arbitrary argument lists).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/LtiSystem.h"
#include "experiments/cli/Commands.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Runner.h"

namespace btit::cli {

/// True when an argument is --help or -h.
bool wantsHelp(const Args& args);

/// `btit steer` options.
struct SteerOptions {
  /// --help or -h came before any bad option: print the usage, nothing else is set.
  bool help = false;
  /// The --system model (a built-in name or a system file) or the --problem file's system.
  dynamics::LtiSystem system;
  /// --from and --to as given (for messages) and parsed (the system's dimension each).
  std::string fromText, toText;
  Eigen::VectorXd from, to;
  /// --at T, checked against tau* only once it is known.
  std::optional<double> at;
};
/// Parses `btit steer` arguments; the states are checked for length and finiteness.
SteerOptions parseSteerOptions(const Args& args);

/// `btit plan` options (see its --help).
struct PlanOptions {
  std::string problemPath;                    ///< PROBLEM.json (empty only with --list-params).
  std::string planner;                        ///< --planner, a registry name.
  double timeLimit = 2.0;                     ///< --time (s), in (0, kMaxTimeLimit].
  std::optional<std::uint32_t> seed;          ///< --seed, >= 1.
  std::string out;                            ///< --out FILE, empty for none.
  std::string record;                         ///< --record FILE, empty for none.
  std::map<std::string, std::string> params;  ///< --set NAME=VALUE, checked by the planner.
  int statesPerEdge = 200;                    ///< --states-per-edge.
  bool checkStateBounds = true;               ///< false with --no-state-bounds.
  bool listParams = false;                    ///< --list-params.
  bool verbose = false;                       ///< --verbose.
  bool steeringCache = true;                  ///< false with --no-steering-cache.
  bool teardown = false;                      ///< --teardown.
  std::optional<double> fullShare;     ///< --sampler-full-share; unset: the system's default.
  std::optional<double> restFraction;  ///< --sampler-rest-fraction; unset: the default.
  double distanceWeight = 1.0;         ///< --distance-weight.
};
/// Longest --time of `btit plan` (s): about 11.6 days, far below the steady clock's range.
inline constexpr double kMaxTimeLimit = 1e6;
/// Parses `btit plan` arguments (without --help and --list-planners, which runPlan answers
/// first); the planner name is looked up in the registry.
PlanOptions parsePlanOptions(const Args& args);

/// `btit view` arguments.
struct ViewArgs {
  std::vector<std::string> recordings;  ///< RECORDING... (1 to kMaxViewRecordings).
  std::string out;                      ///< -o PAGE.html.
  std::string title;                    ///< --title, empty for the default.
};
/// The most recordings one page shows.
inline constexpr std::size_t kMaxViewRecordings = 4;
/// Parses `btit view` arguments (without --help).
ViewArgs parseViewArgs(const Args& args);

/// `btit run` and `btit validate` arguments.
struct ExperimentArgs {
  std::string descriptor;         ///< DESCRIPTOR.json.
  runner::Overrides overrides;    ///< --trials, --time.
  runner::RunOptions run;         ///< --out, --jobs, --shard (run only).
  std::string progress = "auto";  ///< --progress auto|bar|lines (run only).
  bool jobsGiven = false;         ///< --jobs was given.
};
/// Parses `btit run` (running) or `btit validate` arguments.
ExperimentArgs parseExperimentArgs(const Args& args, bool running);

/// `btit merge DIR... --out OUT` arguments.
struct MergeArgs {
  std::vector<std::string> directories;  ///< The results directories to join (at least one).
  std::string out;                       ///< The merged directory.
  bool allowMixed = false;               ///< --allow-mixed: different CPU models are fine.
};
/// Parses `btit merge` arguments.
MergeArgs parseMergeArgs(const Args& args);

/// `btit status DIR... [--shard I/N]` arguments.
struct StatusArgs {
  std::vector<std::string> directories;  ///< Results directories of one experiment.
  std::optional<runner::Shard> shard;    ///< --shard: the one directory's part.
};
/// Parses `btit status` arguments.
StatusArgs parseStatusArgs(const Args& args);

/// `btit export-ompl DIR -o LOG` arguments.
struct ExportArgs {
  std::string directory;  ///< The results directory.
  std::string out;        ///< The OMPL log file to write.
};
/// Parses `btit export-ompl` arguments.
ExportArgs parseExportArgs(const Args& args);

/// `btit world --family NAME --parameter X --seed S [--dimension 2|3] [--system NAME] -o FILE`.
struct WorldOptions {
  bool list = false;       ///< --list: print the families, nothing else.
  std::string family;      ///< --family, a known family.
  double parameter = 0.0;  ///< --parameter (checked against the family's range when drawn).
  std::uint64_t seed = 0;  ///< --seed, in [0, kMaxFamilySeed].
  int dimension = 2;       ///< --dimension, 2 or 3.
  std::string system;      ///< --system; default double_integrator_2d (2D), linearized_quadrotor.
  std::string out;         ///< -o FILE: the world; the problem goes beside it.
};
/// Parses `btit world` arguments (without --help).
WorldOptions parseWorldOptions(const Args& args);

}  // namespace btit::cli
