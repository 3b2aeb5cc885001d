// BTIT*, EIT* and OMPL's BIT*, ABIT*, AIT* on geometric problems through ompl::tools::Benchmark:
// the unit hypercube [0, 1]^d with a central box across the diagonal and random axis-aligned
// boxes (a fixed world per seed), start at 0.1 and goal at 0.9 in every coordinate, path length,
// r-disc neighbours for every planner.
//   btit_geometric_bench --dimension D [--boxes B] [--trials N] [--time S] [--world-seed K]
//                        [--seed S] LOG
// --seed fixes OMPL's global seed (the planners' samples); without it OMPL picks one, which the
// log records.
// The log is OMPL's benchmark format (ompl_benchmark_statistics LOG -d DB); the progress
// properties are sampled every 2 ms, so the first solution time is known to that resolution.
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include <iostream>
#include <string>
#include <vector>

#include "algorithms/BenchmarkConsole.h"
#include "algorithms/planners/BTITstar.h"
#include "algorithms/planners/EITstar.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL 1.5.2's BIT* and ABIT* count their graph for two progress properties by walking
// nearest-neighbour structures that are not thread-safe, while Benchmark reads the properties
// from a thread of its own during solve(): it can crash (seen with BIT*). Without those two
// properties the benchmark reads only counters and the best cost.
template <typename Planner>
struct WithoutGraphCounts : Planner {
  explicit WithoutGraphCounts(const ompl::base::SpaceInformationPtr& si) : Planner(si) {
    this->plannerProgressProperties_.erase("current free states INTEGER");
    this->plannerProgressProperties_.erase("current graph vertices INTEGER");
  }
};

struct Box {
  std::vector<double> low, high;
};

bool inside(const Box& box, const double* x) {
  for (std::size_t i = 0; i < box.low.size(); ++i) {
    if (x[i] < box.low[i] || x[i] > box.high[i]) return false;
  }
  return true;
}

// The command line (see the file comment).
struct Options {
  unsigned int dimension = 4, boxes = 0, trials = 50, worldSeed = 1, seed = 0;
  double seconds = 0.3;
  std::string log;
};

// The options of argv; false (after a message) on an unknown or incomplete option or a
// missing or impossible value.
bool parseOptions(int argc, char** argv, Options& options) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool value = i + 1 < argc;
    if (arg == "--dimension" && value)
      options.dimension = static_cast<unsigned int>(std::stoul(argv[++i]));
    else if (arg == "--boxes" && value)
      options.boxes = static_cast<unsigned int>(std::stoul(argv[++i]));
    else if (arg == "--trials" && value)
      options.trials = static_cast<unsigned int>(std::stoul(argv[++i]));
    else if (arg == "--time" && value)
      options.seconds = std::stod(argv[++i]);
    else if (arg == "--seed" && value)
      options.seed = static_cast<unsigned int>(std::stoul(argv[++i]));
    else if (arg == "--world-seed" && value)
      options.worldSeed = static_cast<unsigned int>(std::stoul(argv[++i]));
    else if (!arg.empty() && arg[0] != '-')
      options.log = arg;
    else {
      std::cerr << "btit_geometric_bench: error: unknown or incomplete option '" << arg << "'\n";
      return false;
    }
  }
  if (options.log.empty() || options.dimension < 2 || options.trials == 0 ||
      !(options.seconds > 0.0)) {
    std::cerr << "usage: btit_geometric_bench --dimension D [--boxes B] [--trials N] [--time S] "
                 "[--world-seed K] [--seed S] LOG\n";
    return false;
  }
  if (options.boxes == 0) options.boxes = 4 * options.dimension;
  return true;
}

// The world: a central box [0.3, 0.7]^2 x [0, 1]^(D - 2), which blocks the diagonal from start
// to goal in every dimension, and `boxes` random boxes with sides uniform in [0.1, 0.3], none
// containing the start or the goal.
std::vector<Box> makeWorld(unsigned int dimension, unsigned int boxes, unsigned int worldSeed,
                           const std::vector<double>& start, const std::vector<double>& goal) {
  ompl::RNG world(worldSeed);
  Box central{std::vector<double>(dimension, 0.0), std::vector<double>(dimension, 1.0)};
  central.low[0] = central.low[1] = 0.3;
  central.high[0] = central.high[1] = 0.7;
  std::vector<Box> obstacles{central};
  while (obstacles.size() < boxes + 1) {
    Box box;
    for (unsigned int i = 0; i < dimension; ++i) {
      const double side = world.uniformReal(0.1, 0.3);
      const double low = world.uniformReal(0.0, 1.0 - side);
      box.low.push_back(low);
      box.high.push_back(low + side);
    }
    if (!inside(box, start.data()) && !inside(box, goal.data())) obstacles.push_back(box);
  }
  return obstacles;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parseOptions(argc, argv, options)) return 2;
  if (options.seed != 0) ompl::RNG::setSeed(options.seed);
  const unsigned int dimension = options.dimension;
  const std::vector<double> start(dimension, 0.1), goal(dimension, 0.9);
  const std::vector<Box> obstacles =
      makeWorld(dimension, options.boxes, options.worldSeed, start, goal);

  auto space = std::make_shared<ob::RealVectorStateSpace>(dimension);
  space->setBounds(0.0, 1.0);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([obstacles](const ob::State* state) {
    const double* x = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (const Box& box : obstacles) {
      if (inside(box, x)) return false;
    }
    return true;
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.005);
  ob::ScopedState<> from(space), to(space);
  for (unsigned int i = 0; i < dimension; ++i) from[i] = start[i], to[i] = goal[i];
  ss.setStartAndGoalStates(from, to);
  const auto si = ss.getSpaceInformation();
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  // ompl_benchmark_statistics keeps the experiment name's last word only: no spaces.
  ompl::tools::Benchmark benchmark(ss, "hypercube_R" + std::to_string(dimension) + "_central_box_" +
                                           std::to_string(options.boxes) +
                                           "_random_boxes_world_seed_" +
                                           std::to_string(options.worldSeed));
  const std::vector<ob::PlannerPtr> planners = {
      std::make_shared<btit::planners::BTITstar>(si), std::make_shared<btit::planners::EITstar>(si),
      std::make_shared<WithoutGraphCounts<og::BITstar>>(si),
      std::make_shared<WithoutGraphCounts<og::ABITstar>>(si), std::make_shared<og::AITstar>(si)};
  // r-disc and 100 samples per batch for every planner (OMPL's batch size; BTIT*'s own default
  // is the paper's 200).
  for (const auto& planner : planners) {
    if (planner->params().hasParam("use_k_nearest"))
      planner->params().setParam("use_k_nearest", "0");
    for (const char* batch : {"samples_per_batch", "batch_size"}) {
      if (planner->params().hasParam(batch)) planner->params().setParam(batch, "100");
    }
    benchmark.addPlanner(planner);
  }
  ompl::tools::Benchmark::Request request(options.seconds, 4096.0, options.trials);
  request.displayProgress = false;
  request.timeBetweenUpdates = 0.002;
  benchmark.benchmark(request);
  if (!benchmark.saveResultsToFile(options.log.c_str())) return 1;
  // OMPL leaves the runs' messages in the working directory; they go beside the log.
  btit::algorithms::moveBenchmarkConsole(benchmark, options.log);
  return 0;
}
