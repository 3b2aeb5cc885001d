// The command-line parsers of experiments/cli/Options.h, moved out of the commands so that they
// can be called (and fuzzed) without running anything.
#include "experiments/cli/Options.h"

#include <cmath>
#include <iostream>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/Problem.h"
#include "algorithms/SystemJson.h"
#include "common/Error.h"
#include "environments/WorldFamilies.h"
#include "experiments/cli/Parse.h"
#include "experiments/runner/Shard.h"

namespace btit::cli {

bool wantsHelp(const Args& args) {
  for (const auto& arg : args) {
    if (arg == "--help" || arg == "-h") {
      return true;
    }
  }
  return false;
}

SteerOptions parseSteerOptions(const Args& args) {
  SteerOptions options;
  std::string systemName;
  std::string problemPath;
  std::string& from = options.fromText;
  std::string& to = options.toText;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& flag = args[k];
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      return options;
    }
    if (flag == "--system") {
      systemName = requireValue(args, k, flag);
    } else if (flag == "--problem") {
      problemPath = requireValue(args, k, flag);
    } else if (flag == "--from") {
      from = requireValue(args, k, flag);
    } else if (flag == "--to") {
      to = requireValue(args, k, flag);
    } else if (flag == "--at") {
      options.at = parseDouble(requireValue(args, k, flag), flag);
    } else {
      throw InputError("unknown option '" + flag + "' (see btit steer --help)");
    }
  }
  if (!systemName.empty() && !problemPath.empty()) {
    throw InputError("--system and --problem: give one of them, not both");
  }
  if (systemName.empty() && problemPath.empty()) {
    throw InputError(
        "--system or --problem: required (e.g. --system double_integrator_2d, --system "
        "SYSTEM.json or --problem PROBLEM.json)");
  }
  if (!problemPath.empty()) {
    // The problem's system; its start and goal unless --from and --to say otherwise.
    const algorithms::Problem problem = algorithms::loadProblem(problemPath);
    options.system = problem.system;
    const auto text = [](const Eigen::VectorXd& x) {
      std::string out;
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        if (i > 0) out += ',';
        out += formatDouble(x(i));
      }
      return out;
    };
    if (from.empty()) from = text(problem.start);
    if (to.empty()) to = text(problem.goal);
  } else {
    options.system = algorithms::resolveSystem(nlohmann::json(systemName), "--system", ".").system;
  }
  if (from.empty()) throw InputError("--from: required (comma-separated start state)");
  if (to.empty()) throw InputError("--to: required (comma-separated end state)");
  options.from = parseVector(from, "--from", options.system.stateDimension());
  options.to = parseVector(to, "--to", options.system.stateDimension());
  return options;
}

PlanOptions parsePlanOptions(const Args& args) {
  PlanOptions options;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& flag = args[k];
    if (flag == "--planner") {
      options.planner = requireValue(args, k, flag);
    } else if (flag == "--time") {
      options.timeLimit = parseDouble(requireValue(args, k, flag), flag);
      // Above the bound the deadline (now + limit on the steady clock) would overflow.
      if (!(options.timeLimit > 0.0 && options.timeLimit <= kMaxTimeLimit)) {
        throw InputError(describeInput(
            flag, "", "must be in (0, " + formatDouble(kMaxTimeLimit) + "] s, got " + args[k]));
      }
    } else if (flag == "--seed") {
      // OMPL refuses seed 0 (it would silently use 1 and report another seed).
      options.seed = static_cast<std::uint32_t>(
          parseInteger(requireValue(args, k, flag), flag, 1, 4294967295L));
    } else if (flag == "--out") {
      options.out = requireValue(args, k, flag);
    } else if (flag == "--record") {
      options.record = requireValue(args, k, flag);
    } else if (flag == "--set") {
      const std::string& assignment = requireValue(args, k, flag);
      const auto equals = assignment.find('=');
      if (equals == std::string::npos || equals == 0) {
        throw InputError(describeInput(flag, "", "expects NAME=VALUE, got '" + assignment + "'"));
      }
      options.params[assignment.substr(0, equals)] = assignment.substr(equals + 1);
    } else if (flag == "--states-per-edge") {
      options.statesPerEdge =
          static_cast<int>(parseInteger(requireValue(args, k, flag), flag, 1, 1000000));
    } else if (flag == "--no-state-bounds") {
      options.checkStateBounds = false;
    } else if (flag == "--list-params") {
      options.listParams = true;

    } else if (flag == "--sampler-full-share") {
      options.fullShare = parseDouble(requireValue(args, k, flag), flag);
      if (!(*options.fullShare > 0.0 && *options.fullShare <= 1.0)) {
        throw InputError(describeInput(flag, "", "must be in (0, 1], got " + args[k]));
      }
    } else if (flag == "--sampler-rest-fraction") {
      options.restFraction = parseDouble(requireValue(args, k, flag), flag);
      if (!(*options.restFraction > 0.0 && *options.restFraction <= 1.0)) {
        throw InputError(describeInput(flag, "", "must be in (0, 1], got " + args[k]));
      }
    } else if (flag == "--distance-weight") {
      options.distanceWeight = parseDouble(requireValue(args, k, flag), flag);
      if (!(options.distanceWeight > 0.0 && std::isfinite(options.distanceWeight))) {
        throw InputError(describeInput(flag, "", "must be positive, got " + args[k]));
      }
    } else if (flag == "--no-steering-cache") {
      options.steeringCache = false;
    } else if (flag == "--verbose") {
      options.verbose = true;
    } else if (flag == "--teardown") {
      options.teardown = true;
    } else if (!flag.empty() && flag[0] == '-') {
      throw InputError("unknown option '" + flag + "' (see btit plan --help)");
    } else if (options.problemPath.empty()) {
      options.problemPath = flag;
    } else {
      throw InputError("unexpected argument '" + flag + "': one problem file only");
    }
  }
  if (options.planner.empty()) {
    std::string names;
    for (const auto& name : algorithms::plannerNames()) {
      names += (names.empty() ? "" : ", ") + name;
    }
    throw InputError("--planner: required (one of " + names + ")");
  }
  if (!options.listParams && options.problemPath.empty()) {
    throw InputError("PROBLEM.json: required (see btit plan --help)");
  }
  algorithms::findPlanner(options.planner);  // throws for an unknown name
  return options;
}

ExperimentArgs parseExperimentArgs(const Args& args, bool running) {
  ExperimentArgs parsed;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& flag = args[k];
    if (flag == "--trials") {
      parsed.overrides.trials = parseInteger(requireValue(args, k, flag), flag, 1, 100000000);
    } else if (flag == "--time") {
      const double time = parseDouble(requireValue(args, k, flag), flag);
      if (!(time > 0.0)) {
        throw InputError(describeInput(flag, "", "must be positive, got " + args[k]));
      }
      parsed.overrides.time = time;
    } else if (running && flag == "--out") {
      parsed.run.out = requireValue(args, k, flag);
    } else if (running && flag == "--jobs") {
      parsed.run.jobs = parseInteger(requireValue(args, k, flag), flag, 1, 4096);
      parsed.jobsGiven = true;
    } else if (running && flag == "--shard") {
      parsed.run.shard = runner::parseShard(requireValue(args, k, flag));
    } else if (running && flag == "--progress") {
      parsed.progress = requireValue(args, k, flag);
      if (parsed.progress != "auto" && parsed.progress != "bar" && parsed.progress != "lines") {
        throw InputError(
            describeInput(flag, "", "expects auto, bar or lines, got '" + parsed.progress + "'"));
      }
    } else if (!flag.empty() && flag[0] == '-') {
      throw InputError("unknown option '" + flag + "' (see btit " + (running ? "run" : "validate") +
                       " --help)");
    } else if (parsed.descriptor.empty()) {
      parsed.descriptor = flag;
    } else {
      throw InputError("unexpected argument '" + flag + "': one descriptor only");
    }
  }
  if (parsed.descriptor.empty()) {
    throw InputError(std::string("DESCRIPTOR.json: required (see btit ") +
                     (running ? "run" : "validate") + " --help)");
  }
  if (running && parsed.run.out.empty()) {
    throw InputError("--out: required (the results directory)");
  }
  return parsed;
}

MergeArgs parseMergeArgs(const Args& args) {
  MergeArgs parsed;
  std::vector<std::string>& directories = parsed.directories;
  std::string& out = parsed.out;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--out" || args[k] == "-o") {
      out = requireValue(args, k, args[k]);
    } else if (args[k] == "--allow-mixed") {
      parsed.allowMixed = true;
    } else if (!args[k].empty() && args[k][0] == '-') {
      throw InputError("unknown option '" + args[k] + "' (see btit merge --help)");
    } else {
      directories.push_back(args[k]);
    }
  }
  if (out.empty()) {
    throw InputError("--out: required (the merged results directory)");
  }
  if (directories.empty()) {
    throw InputError("DIR: at least one results directory required");
  }
  return parsed;
}

StatusArgs parseStatusArgs(const Args& args) {
  StatusArgs parsed;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--shard") {
      parsed.shard = runner::parseShard(requireValue(args, k, args[k]));
    } else if (!args[k].empty() && args[k][0] == '-') {
      throw InputError("unknown option '" + args[k] + "' (see btit status --help)");
    } else {
      parsed.directories.push_back(args[k]);
    }
  }
  if (parsed.directories.empty()) {
    throw InputError("DIR: at least one results directory required");
  }
  if (parsed.shard && parsed.directories.size() > 1) {
    throw InputError(describeInput(
        "--shard", "",
        "applies to one directory only, got " + std::to_string(parsed.directories.size())));
  }
  return parsed;
}

ViewArgs parseViewArgs(const Args& args) {
  ViewArgs parsed;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "-o" || args[k] == "--out") {
      parsed.out = requireValue(args, k, args[k]);
    } else if (args[k] == "--title") {
      parsed.title = requireValue(args, k, args[k]);
    } else if (!args[k].empty() && args[k][0] == '-') {
      throw InputError("unknown option '" + args[k] + "' (see btit view --help)");
    } else {
      parsed.recordings.push_back(args[k]);
    }
  }
  if (parsed.recordings.empty()) {
    throw InputError("RECORDING: required (a file of btit plan --record)");
  }
  if (parsed.recordings.size() > kMaxViewRecordings) {
    throw InputError("RECORDING: at most " + std::to_string(kMaxViewRecordings) +
                     " recordings on one page, got " + std::to_string(parsed.recordings.size()));
  }
  if (parsed.out.empty()) {
    throw InputError("-o: required (the HTML page to write)");
  }
  return parsed;
}

ExportArgs parseExportArgs(const Args& args) {
  ExportArgs parsed;
  std::string& directory = parsed.directory;
  std::string& out = parsed.out;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "-o" || args[k] == "--out") {
      out = requireValue(args, k, args[k]);
    } else if (!args[k].empty() && args[k][0] == '-') {
      throw InputError("unknown option '" + args[k] + "' (see btit export-ompl --help)");
    } else if (directory.empty()) {
      directory = args[k];
    } else {
      throw InputError("unexpected argument '" + args[k] + "': one results directory only");
    }
  }
  if (directory.empty()) {
    throw InputError("DIR: required (a results directory)");
  }
  if (out.empty()) {
    throw InputError("-o: required (the OMPL log file to write)");
  }
  return parsed;
}

WorldOptions parseWorldOptions(const Args& args) {
  WorldOptions options;
  bool parameterGiven = false;
  bool seedGiven = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& flag = args[k];
    if (flag == "--list") {
      options.list = true;
    } else if (flag == "--family") {
      options.family = requireValue(args, k, flag);
    } else if (flag == "--parameter") {
      options.parameter = parseDouble(requireValue(args, k, flag), flag);
      parameterGiven = true;
    } else if (flag == "--seed") {
      options.seed = static_cast<std::uint64_t>(parseInteger(
          requireValue(args, k, flag), flag, 0, static_cast<long>(environments::kMaxFamilySeed)));
      seedGiven = true;
    } else if (flag == "--dimension") {
      options.dimension = static_cast<int>(parseInteger(requireValue(args, k, flag), flag, 2, 3));
    } else if (flag == "--system") {
      options.system = requireValue(args, k, flag);
    } else if (flag == "-o" || flag == "--out") {
      options.out = requireValue(args, k, flag);
    } else {
      throw InputError("unknown option '" + flag + "' (see btit world --help)");
    }
  }
  if (options.list) {
    return options;
  }
  if (options.family.empty()) {
    throw InputError("--family: required (btit world --list names them)");
  }
  environments::findFamily(options.family, "--family");
  if (!parameterGiven) throw InputError("--parameter: required (the family's parameter value)");
  if (!seedGiven) throw InputError("--seed: required (an integer, e.g. 1)");
  if (options.out.empty()) throw InputError("-o: required (the world file to write)");
  if (options.system.empty()) {
    options.system = options.dimension == 2 ? "double_integrator_2d" : "linearized_quadrotor";
  }
  return options;
}

}  // namespace btit::cli
