// Records the edges a real planning run checks, for bench_collision's whole-edge benchmarks
// (experiments/bench/data/*.edges.json). The run is `btit plan`'s: the problem's adapter with
// the paper's defaults, a planner from the registry with its defaults and the --set parameters,
// a fixed seed and (through --set) a batch limit. Every directed edge whose check starts (the
// motion validator's edge observer) is kept once, by value; an evenly spaced subset of them is
// written, each state rounded to 10 significant digits, with its answer checked one state at a
// time on the rounded states (TrajectoryMotionValidator::checkTrajectoryOneByOne): the rank of
// its first invalid state in bisection order, N when it is valid.
// Run: build/bin/bench_record_edges --problem environments/worlds/lab_dir.problem.json
//        --planner btitstar --seed 1 --set max_batches=10 --edges 1000
//        --out experiments/bench/data/lab_dir.edges.json
#include <ompl/util/RandomNumbers.h>

#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <unordered_set>
#include <vector>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/PlanningRun.h"
#include "algorithms/Problem.h"
#include "common/Error.h"
#include "experiments/bench/EdgeRecords.h"
#include "experiments/bench/LabGraph.h"

namespace {

struct Options {
  std::string problem = "environments/worlds/lab_dir.problem.json";
  std::string planner = "btitstar";
  std::uint32_t seed = 1;
  std::map<std::string, std::string> params;
  std::size_t edges = 1000;
  double seconds = 60.0;
  std::string out;
};

unsigned long parseCount(const std::string& flag, const std::string& value) {
  std::size_t used = 0;
  unsigned long parsed = 0;
  try {
    parsed = std::stoul(value, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used != value.size() || value.empty() || value[0] == '-') {
    throw btit::InputError(flag + ": expected a non-negative integer, got \"" + value + "\"");
  }
  return parsed;
}

Options parseOptions(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw btit::InputError(flag + ": missing value");
    const std::string value = argv[++i];
    if (flag == "--problem") {
      options.problem = value;
    } else if (flag == "--planner") {
      options.planner = value;
    } else if (flag == "--seed") {
      options.seed = static_cast<std::uint32_t>(parseCount(flag, value));
    } else if (flag == "--set") {
      const auto equals = value.find('=');
      if (equals == std::string::npos || equals == 0) {
        throw btit::InputError("--set: expected KEY=VALUE, got \"" + value + "\"");
      }
      options.params[value.substr(0, equals)] = value.substr(equals + 1);
    } else if (flag == "--edges") {
      options.edges = parseCount(flag, value);
      if (options.edges == 0) throw btit::InputError("--edges: must be at least 1");
    } else if (flag == "--out") {
      options.out = value;
    } else {
      throw btit::InputError("unknown option " + flag);
    }
  }
  if (options.out.empty()) throw btit::InputError("--out: required");
  return options;
}

int run(int argc, char** argv) {
  const Options options = parseOptions(argc, argv);
  // As `btit plan --seed`: before OMPL creates any random number generator.
  ompl::RNG::setSeed(options.seed);
  namespace kd = btit::algorithms::kinodynamic;
  const btit::algorithms::Problem problem =
      btit::algorithms::loadProblem(btit::bench::sourcePath(options.problem));
  const auto& entry = btit::algorithms::findPlanner(options.planner);
  kd::AdapterOptions adapter;
  adapter.heuristic = entry.heuristic;
  adapter.sampler.distribution = kd::defaultSampling(problem.system);
  kd::KinodynamicSetup setup(problem, adapter);
  const int n = setup.model()->stateDimension();

  std::unordered_set<std::string> seen;
  std::vector<double> started;  // x0, x1 of each distinct edge, in the order checks started
  setup.motionValidator()->setEdgeObserver([&](const double* x0, const double* x1) {
    std::string key(2 * n * sizeof(double), '\0');
    std::memcpy(key.data(), x0, n * sizeof(double));
    std::memcpy(key.data() + n * sizeof(double), x1, n * sizeof(double));
    if (seen.insert(std::move(key)).second) {
      started.insert(started.end(), x0, x0 + n);
      started.insert(started.end(), x1, x1 + n);
    }
  });
  const auto planner =
      btit::algorithms::makePlanner(options.planner, setup.spaceInformation(), options.params);
  const auto outcome =
      btit::algorithms::runPlanner(setup, planner, btit::algorithms::deadlineIn(options.seconds));
  setup.motionValidator()->setEdgeObserver({});

  btit::bench::EdgeRecords records;
  records.problem = options.problem;
  records.run = options.planner + " --seed " + std::to_string(options.seed);
  for (const auto& [key, value] : options.params) records.run += " --set " + key + "=" + value;
  records.statesPerEdge = setup.motionValidator()->statesPerEdge();
  records.stateDimension = n;
  records.edgesInRun = started.size() / (2 * n);
  const std::size_t keep = std::min(options.edges, records.edgesInRun);
  const auto& validator = *setup.motionValidator();
  const auto& steering = setup.model()->steering();
  std::size_t valid = 0;
  for (std::size_t r = 0; r < keep; ++r) {
    const std::size_t e = r * records.edgesInRun / keep;
    for (int i = 0; i < 2 * n; ++i) {
      records.states.push_back(btit::bench::recordedValue(started[2 * e * n + i]));
    }
    const double* x0 = records.from(r);
    const double* x1 = records.to(r);
    const int first = validator.checkTrajectoryOneByOne(
        x0, x1, steering.solve(x0, x1), 0, records.statesPerEdge, validator.checkOrder());
    records.firstInvalid.push_back(first);
    valid += first == records.statesPerEdge;
  }
  btit::bench::saveEdgeRecords(records, options.out);
  std::cerr << options.problem << " (" << records.run << "): " << records.edgesInRun
            << " edges checked, solved " << outcome.solved << "; kept " << keep << ", " << valid
            << " valid\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const btit::InputError& e) {
    std::cerr << "bench_record_edges: error: " << e.what() << "\n";
    return 2;
  }
}
