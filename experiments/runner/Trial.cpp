#include "experiments/runner/Trial.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <thread>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/PlanningRun.h"
#include "algorithms/Problem.h"
#include "experiments/runner/Descriptor.h"

namespace btit::runner {

using nlohmann::json;

namespace {

// Set by SIGCONT: the process was stopped (SIGSTOP, Ctrl-Z) while it planned, so its budget
// measured time it did not run.
volatile std::sig_atomic_t gContinued = 0;

void onContinue(int) {
  gContinued = 1;
}

void emit(const json& event) {
  const std::string line = event.dump() + "\n";
  // One write per event: the parent reads whole lines.
  if (::write(kTrialEventFd, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
    std::_Exit(4);
  }
}

double sinceEpoch(std::chrono::steady_clock::time_point time) {
  return std::chrono::duration<double>(time.time_since_epoch()).count();
}

json costOrNull(double cost) {
  return std::isfinite(cost) ? json(cost) : json();
}

// BTIT_RUNNER_FAULT="KIND:LABEL:TRIAL[,...]" with KIND abort or hang: a test hook that makes one
// trial crash or overrun its budget, to check that the runner records it and goes on.
void injectFault(const std::string& label, long trial) {
  const char* text = std::getenv("BTIT_RUNNER_FAULT");
  if (text == nullptr) {
    return;
  }
  std::string all = text;
  std::size_t begin = 0;
  while (begin <= all.size()) {
    const std::size_t end = std::min(all.find(',', begin), all.size());
    const std::string item = all.substr(begin, end - begin);
    const auto first = item.find(':');
    const auto last = item.rfind(':');
    if (first != std::string::npos && last != first &&
        item.substr(first + 1, last - first - 1) == label &&
        item.substr(last + 1) == std::to_string(trial)) {
      const std::string kind = item.substr(0, first);
      if (kind == "abort") {
        std::abort();
      }
      if (kind == "hang") {
        for (;;) {
          std::this_thread::sleep_for(std::chrono::seconds(1));
        }
      }
    }
    begin = end + 1;
  }
}

}  // namespace

json progressToJson(const std::map<std::string, std::string>& properties) {
  json result = json::object();
  for (const auto& [name, text] : properties) {
    std::string key = name;
    std::string type;
    for (const char* suffix : {" DOUBLE", " REAL", " INTEGER", " BOOLEAN"}) {
      const std::string tail = suffix;
      if (key.size() > tail.size() &&
          key.compare(key.size() - tail.size(), tail.size(), tail) == 0) {
        key.resize(key.size() - tail.size());
        type = tail.substr(1);
        break;
      }
    }
    char* end = nullptr;
    if (type == "INTEGER") {
      const long long count = std::strtoll(text.c_str(), &end, 10);
      if (!text.empty() && end == text.c_str() + text.size()) {
        result[key] = count;
        continue;
      }
    }
    const double value = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size()) {
      result[key] = std::isfinite(value) ? json(value) : json();
    } else {
      result[key] = text;
    }
  }
  return result;
}

void runTrialChild(const Experiment& experiment, std::size_t configIndex, long trial,
                   std::uint32_t seed) {
  using Clock = std::chrono::steady_clock;
  // Monotonic clock readings shared with the parent: they split the runner's overhead into
  // process start, setup and reporting (README, "Overhead").
  const auto entered = Clock::now();
  // The child must not outlive a runner killed with -9 (a hung trial would run forever).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  struct sigaction continued {};
  continued.sa_handler = onContinue;
  sigemptyset(&continued.sa_mask);
  continued.sa_flags = SA_RESTART;
  ::sigaction(SIGCONT, &continued, nullptr);
  const PlannerConfig& config = experiment.configs.at(configIndex);
  const auto setupStart = Clock::now();
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  // The seed must be set before OMPL creates any random number generator.
  ompl::RNG::setSeed(seed);
  const algorithms::Problem problem = algorithms::parseProblem(
      trialProblem(experiment, trial), experiment.resolved.value("problem_source", "problem"), ".");
  algorithms::kinodynamic::KinodynamicSetup setup(problem, config.adapter);
  const auto planner =
      algorithms::makePlanner(config.planner, setup.spaceInformation(), config.parameters);
  const double setupTime = std::chrono::duration<double>(Clock::now() - setupStart).count();
  emit({{"event", "start"},
        {"parameters", algorithms::plannerParameters(*planner)},
        {"adapter", adapterToJson(setup.options(), true)},
        {"setup_time", setupTime},
        {"entered", sinceEpoch(entered)},
        {"planning_starts", sinceEpoch(Clock::now())}});
  injectFault(config.label, trial);

  const algorithms::RunOutcome outcome =
      algorithms::runPlanner(setup, planner, algorithms::deadlineIn(experiment.time));

  std::map<std::string, std::string> progress;
  for (const auto& [name, read] : planner->getPlannerProgressProperties()) {
    progress[name] = read();
  }
  json improvements = json::array();
  for (const auto& event : outcome.improvements) {
    improvements.push_back({{"time", event.time}, {"cost", costOrNull(event.cost)}});
  }
  const bool improved = !outcome.improvements.empty();
  json first;
  if (improved) {
    first = {{"time", outcome.improvements.front().time},
             {"cost", costOrNull(outcome.improvements.front().cost)}};
  }
  emit({{"event", "done"},
        {"solved", outcome.solved},
        {"improvements", improvements},
        {"first_solution", first},
        {"final_cost", improved ? costOrNull(outcome.improvements.back().cost) : json()},
        {"progress", progressToJson(progress)},
        {"counters",
         {{"steering_calls", outcome.steeringCalls},
          {"steering_solves", outcome.steeringSolves},
          {"motion_checks", outcome.motionChecks},
          {"state_checks", outcome.stateChecks}}},
        {"planning_time", outcome.planningTime},
        {"suspended", gContinued != 0},
        {"reported", sinceEpoch(Clock::now())}});
  // Everything is reported: skip tearing down the planner's graph, which can take longer than
  // the rest of the trial's overhead and measures nothing.
  std::_Exit(0);
}

}  // namespace btit::runner
