// `btit plan`: run one planner on one problem descriptor and write the solution file.
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/PlanningRun.h"
#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/BTITstar.h"
#include "algorithms/planners/EITstar.h"
#include "algorithms/recording/Recorder.h"
#include "common/Error.h"
#include "common/Files.h"
#include "common/JsonFile.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/cli/Parse.h"
#include "experiments/cli/RecordingFile.h"
#include "experiments/cli/SolutionWriter.h"
#include "experiments/runner/ResultsDirectory.h"

namespace btit::cli {

namespace {

constexpr const char* kUsage =
    "usage: btit plan PROBLEM.json --planner NAME [--time SECONDS] [--seed N] [--out FILE]\n"
    "                 [--set NAME=VALUE ...] [--states-per-edge N] [--no-state-bounds]\n"
    "                 [--no-steering-cache] [--sampler-full-share P] [--sampler-rest-fraction F]\n"
    "                 [--distance-weight W] [--record FILE] [--teardown] [--verbose]\n"
    "       btit plan --planner NAME --list-params\n"
    "       btit plan --list-planners\n"
    "  Runs one planner on a problem descriptor for at most --time seconds (default 2) and\n"
    "  prints the first and final solution cost and time. --out writes the solution file\n"
    "  (docs/ARCHITECTURE.md) with the seed and every planner parameter. --record writes a\n"
    "  recording of the search for `btit view` (docs/RECORDING.md), solved or not. --set sets a "
    "planner\n"
    "  parameter by its OMPL name (see --list-params). --states-per-edge: collision-check states\n"
    "  per edge (default 200). --no-state-bounds checks positions only. --no-steering-cache\n"
    "  solves every steering request afresh (for measurements). Samples are uniform in the state\n"
    "  bounds with probability --sampler-full-share, else the non-position coordinates are\n"
    "  uniform in --sampler-rest-fraction of their ranges around rest (defaults: 0.1 and 0.2 for\n"
    "  systems deeper than a double integrator, such as the quadrotor; 1 and 1, plain uniform,\n"
    "  otherwise). --distance-weight\n"
    "  scales the non-position coordinates in the neighbour distance (default 1). After the\n"
    "  output is written the process exits without destroying the planner (its wall time is the\n"
    "  budget plus milliseconds); --teardown destroys it first (for leak checkers such as\n"
    "  valgrind; sanitizer builds always do). Exit status: 0 solved, 1 no solution within the\n"
    "  time limit, 2 bad input.\n";

/// Refuses a path of option (--out, --record) that cannot be written, or that is one of the
/// run's inputs (the problem file, its world file), before any planning time is spent.
void checkWritable(const std::string& path, const std::string& option,
                   const std::string& problemPath) {
  std::vector<std::string> inputs = {problemPath};
  try {
    const nlohmann::json problem =
        readJsonFile(problemPath, "cannot open the problem file", "malformed JSON");
    if (problem.is_object() && problem.contains("world") && problem.at("world").is_string()) {
      const std::string world = problem.at("world").get<std::string>();
      inputs.push_back(!world.empty() && world[0] == '/' ? world
                                                         : parentFolder(problemPath) + "/" + world);
    }
  } catch (const InputError&) {
    // The problem's own errors are reported when it is loaded.
  }
  try {
    runner::refuseOutputOverInput(path, option, "", inputs);
    checkOutputPath(path, option == "--record" ? "recording" : "solution file");
  } catch (const InputError& error) {
    throw InputError(option + ": " + error.what());
  }
}

int listParams(const std::string& planner) {
  std::cout << "parameters of " << planner << " (name = default  [range suggestion]):\n";
  for (const auto& param : algorithms::declaredParameters(planner)) {
    std::cout << "  " << param.name << " = " << param.value;
    if (!param.range.empty()) std::cout << "  [" << param.range << "]";
    std::cout << "\n";
  }
  return 0;
}

// Ends a `btit plan` that ran a planner: flushes what was written and exits without tearing
// the planner down, so that the run's wall time is its budget plus milliseconds (a 30 s BTIT*
// run on lab_lq spent 1.5 s in destructors after printing its result, freeing a graph that
// the exit frees anyway). With --teardown, and always in a sanitizer build, it returns
// instead: every `btit plan` of the sanitizer test suite then tears down normally and
// LeakSanitizer checks that teardown at exit; valgrind --leak-check needs --teardown.
int exitWithoutTeardown(int status, bool teardown) {
  if (teardown) {
    return status;
  }
#if defined(__SANITIZE_ADDRESS__)
  return status;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return status;
#endif
#endif
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(status);
}

// The adapter of a `btit plan` run: the options' checks and sampling over the system's defaults.
algorithms::kinodynamic::AdapterOptions adapterFor(const PlanOptions& options,
                                                   const algorithms::PlannerEntry& entry,
                                                   const algorithms::Problem& problem) {
  algorithms::kinodynamic::AdapterOptions adapter;
  adapter.statesPerEdge = options.statesPerEdge;
  adapter.checkStateBounds = options.checkStateBounds;
  adapter.heuristic = entry.heuristic;
  auto sampling = algorithms::kinodynamic::defaultSampling(problem.system);
  sampling.fullShare = options.fullShare.value_or(sampling.fullShare);
  sampling.restFraction = options.restFraction.value_or(sampling.restFraction);
  adapter.sampler.distribution = sampling;
  adapter.distanceWeight = options.distanceWeight;
  if (!options.steeringCache) {
    adapter.steeringCacheSize = 0;
  }
  return adapter;
}

// The run's summary on standard output: budget, counters, first and final solution.
void printOutcome(const PlanOptions& options, std::uint32_t seed,
                  const algorithms::RunOutcome& outcome) {
  std::cout << std::setprecision(6);
  std::cout << options.planner << " on " << options.problemPath << " (seed " << seed << ", limit "
            << options.timeLimit << " s): planned for " << outcome.planningTime << " s\n";
  const double rate =
      outcome.planningTime > 0.0 ? outcome.steeringCalls / outcome.planningTime : 0.0;
  std::cout << "steering calls: " << outcome.steeringCalls << " (" << std::setprecision(3) << rate
            << " per second; " << outcome.steeringSolves
            << " solved, the rest cached), motions checked: " << outcome.motionChecks
            << ", states checked: " << outcome.stateChecks << std::setprecision(6) << "\n";
  if (!outcome.solved) {
    std::cout << "no solution found\n";
    return;
  }
  if (!outcome.improvements.empty()) {
    const auto& first = outcome.improvements.front();
    const auto& last = outcome.improvements.back();
    std::cout << "first solution: cost " << first.cost << " at " << first.time << " s\n";
    std::cout << "final solution: cost " << last.cost << " at " << last.time << " s ("
              << outcome.improvements.size() << " improvements)\n";
  }
}

// The solution file (docs/ARCHITECTURE.md, "Solution file") with what `btit plan` adds: the
// seed, the budget, every planner parameter, the adapter, the improvements and the counters.
void writeSolutionFile(const PlanOptions& options, std::uint32_t seed,
                       const ompl::base::Planner& planner,
                       const algorithms::kinodynamic::AdapterOptions& adapter,
                       const algorithms::RunOutcome& outcome, int fileStates,
                       nlohmann::json solution) {
  // adapterFor always sets the distribution (the system's default with the options over it).
  const auto& sampling = adapter.sampler.distribution.value();
  solution["planner"] = options.planner;
  solution["problem"] = options.problemPath;
  solution["seed"] = seed;
  solution["time_limit"] = options.timeLimit;
  solution["planning_time"] = outcome.planningTime;
  solution["trajectory_states_per_segment"] = fileStates;
  solution["parameters"] = algorithms::plannerParameters(planner);
  solution["adapter"] = {{"states_per_edge", adapter.statesPerEdge},
                         {"check_state_bounds", adapter.checkStateBounds},
                         {"heuristic", algorithms::kinodynamic::toString(adapter.heuristic)},
                         {"sampler_attempts_per_call", adapter.sampler.attemptsPerCall},
                         {"steering_cache_size", adapter.steeringCacheSize},
                         {"sampler_full_share", sampling.fullShare},
                         {"sampler_rest_fraction", sampling.restFraction},
                         {"distance_weight", adapter.distanceWeight}};
  nlohmann::json improvements = nlohmann::json::array();
  for (const auto& event : outcome.improvements) {
    improvements.push_back({{"t", event.time}, {"cost", event.cost}});
  }
  solution["improvements"] = improvements;
  solution["counters"] = {{"steering_calls", outcome.steeringCalls},
                          {"steering_solves", outcome.steeringSolves},
                          {"motion_checks", outcome.motionChecks},
                          {"state_checks", outcome.stateChecks},
                          {"collision_checks", outcome.collisionChecks}};
  writeFileAtomically(options.out, solution.dump(1) + "\n", "solution file");
  std::cout << "wrote " << options.out << "\n";
}

// What the page draws the world and the states with: the problem, resolved (world inlined,
// boxes with their rotations, state bounds), whatever file it came from.
nlohmann::json problemToJson(const algorithms::Problem& problem) {
  const auto vector = [](const Eigen::VectorXd& x) {
    return std::vector<double>(x.data(), x.data() + x.size());
  };
  nlohmann::json boxes = nlohmann::json::array();
  for (const auto& box : problem.world.boxes) {
    std::vector<double> rotation;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) rotation.push_back(box.rotation(r, c));
    }
    boxes.push_back({{"center", {box.center.x(), box.center.y(), box.center.z()}},
                     {"size", {box.size.x(), box.size.y(), box.size.z()}},
                     {"rotation", rotation}});
  }
  return {
      {"system", problem.system.name},
      {"state_names", problem.system.stateNames},
      {"state_dimension", problem.system.stateDimension()},
      {"position_dimension", problem.world.dimension},
      {"state_lower", vector(problem.system.lower)},
      {"state_upper", vector(problem.system.upper)},
      {"start", vector(problem.start)},
      {"goal", vector(problem.goal)},
      {"robot_radius", problem.world.robotRadius},
      {"bounds", {{"lower", vector(problem.world.lower)}, {"upper", vector(problem.world.upper)}}},
      {"boxes", boxes},
      {"world", environments::worldToJson(problem.world)}};
}

// The recording file (docs/RECORDING.md): the recorder's events behind a header with the
// problem, the planner, the outcome and each incumbent's re-steered trajectory (positions).
void writeRecording(const PlanOptions& options, std::uint32_t seed,
                    const algorithms::Problem& problem,
                    algorithms::kinodynamic::KinodynamicSetup& setup,
                    const ompl::base::Planner& planner, const algorithms::RunOutcome& outcome,
                    const recording::Recorder& recorder) {
  nlohmann::json improvements = nlohmann::json::array();
  for (const auto& event : outcome.improvements) {
    improvements.push_back({{"t", event.time}, {"cost", event.cost}});
  }
  // btit's planners report their searches; any other planner's graph is recorded in snapshots.
  const bool ownEvents = dynamic_cast<const planners::BTITstar*>(&planner) != nullptr ||
                         dynamic_cast<const planners::EITstar*>(&planner) != nullptr;
  nlohmann::json trajectories = nlohmann::json::array();
  const int positions = problem.world.dimension;
  for (const auto& incumbent : recorder.incumbents()) {
    std::vector<Eigen::VectorXd> waypoints;
    for (VertexId v : incumbent.path) {
      const std::vector<double>& x = recorder.state(v);
      waypoints.emplace_back(Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()));
    }
    nlohmann::json line = nlohmann::json::array();
    if (waypoints.size() >= 2) {
      const nlohmann::json solution = solutionToJson(setup.model()->steering(), waypoints, 16);
      for (const auto& state : solution["trajectory"]) {
        std::vector<double> x = state["x"].get<std::vector<double>>();
        x.resize(static_cast<std::size_t>(positions));
        line.push_back(x);
      }
    }
    trajectories.push_back({{"cost", incumbent.cost}, {"positions", line}});
  }
  nlohmann::json header = {{"planner", options.planner},
                           {"parameters", algorithms::plannerParameters(planner)},
                           {"seed", seed},
                           {"time_limit", options.timeLimit},
                           {"problem_file", options.problemPath},
                           {"problem", problemToJson(problem)},
                           {"recorded_as", ownEvents ? "search" : "snapshots"},
                           {"outcome",
                            {{"solved", outcome.solved},
                             {"planning_time", outcome.planningTime},
                             {"improvements", improvements},
                             {"steering_calls", outcome.steeringCalls},
                             {"motion_checks", outcome.motionChecks}}},
                           {"trajectories", trajectories}};
  writeGzipFile(options.record, recorder.serialize(std::move(header)));
  std::cout << "wrote " << options.record << " (" << recorder.eventCount() << " events, "
            << recorder.vertexCount() << " vertices" << (recorder.truncated() ? ", TRUNCATED" : "")
            << ")\n";
}

}  // namespace

int runPlan(const Args& args) {
  for (const auto& arg : args) {
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--list-planners") {
      for (const auto& name : algorithms::plannerNames()) std::cout << name << "\n";
      return 0;
    }
  }
  const PlanOptions options = parsePlanOptions(args);
  if (!options.out.empty()) {
    checkWritable(options.out, "--out", options.problemPath);
  }
  if (!options.record.empty()) {
    checkWritable(options.record, "--record", options.problemPath);
  }
  if (!options.verbose) {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  }
  const auto& entry = algorithms::findPlanner(options.planner);
  if (options.listParams) {
    return listParams(options.planner);
  }

  // The seed must be set before OMPL creates any random number generator.
  if (options.seed) {
    ompl::RNG::setSeed(*options.seed);
  }
  const std::uint32_t seed = static_cast<std::uint32_t>(ompl::RNG::getSeed());

  const algorithms::Problem problem = algorithms::loadProblem(options.problemPath);
  const auto adapter = adapterFor(options, entry, problem);
  algorithms::kinodynamic::KinodynamicSetup setup(problem, adapter);
  const auto planner =
      algorithms::makePlanner(options.planner, setup.spaceInformation(), options.params);

  std::optional<recording::Recorder> recorder;
  if (!options.record.empty()) recorder.emplace();
  const algorithms::RunOutcome outcome = algorithms::runPlanner(
      setup, planner, algorithms::deadlineIn(options.timeLimit), recorder ? &*recorder : nullptr);
  printOutcome(options, seed, outcome);
  if (recorder) {
    writeRecording(options, seed, problem, setup, *planner, outcome, *recorder);
  }
  if (!outcome.solved) {
    return exitWithoutTeardown(1, options.teardown);
  }

  // The dense trajectory is for the file only: without --out the segments alone are re-steered.
  const int fileStates =
      options.out.empty() ? 1 : std::min(options.statesPerEdge, kMaxTrajectoryStatesPerSegment);
  nlohmann::json solution =
      solutionToJson(setup.model()->steering(), outcome.waypoints, fileStates);
  std::cout << "re-steered solution: cost " << solution["cost"].get<double>() << ", duration "
            << solution["duration"].get<double>() << " s, " << outcome.waypoints.size() - 1
            << " segments\n";
  if (!options.out.empty()) {
    writeSolutionFile(options, seed, *planner, adapter, outcome, fileStates, std::move(solution));
  }
  return exitWithoutTeardown(0, options.teardown);
}

}  // namespace btit::cli
