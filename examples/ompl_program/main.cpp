// A plain OMPL program with btit's planners: BTIT* through SimpleSetup on R^2 (a wall with a
// gap, path length), then ompl::tools::Benchmark with BTIT*, EIT* and OMPL's BIT*, ABIT*, AIT*,
// whose log ompl_benchmark_statistics reads.
// With --problem, BTIT* also plans on a btit problem file (a kinodynamic system in a world)
// through btit::loadSetup, the loader of the package.
//   ompl_program [LOG] [--time SECONDS] [--runs N] [--problem FILE.problem.json]
//   (defaults: ompl_program.log, 1 s, 10 runs)
// Exit status 0 when BTIT* found valid paths and the log was written.
#include <btit/btit.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include <iostream>
#include <string>

namespace ob = ompl::base;
namespace og = ompl::geometric;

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

int main(int argc, char** argv) {
  std::string log = "ompl_program.log";
  double seconds = 1.0;
  unsigned int runs = 10;
  std::string problemFile;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--time" && i + 1 < argc) {
      seconds = std::stod(argv[++i]);
    } else if (arg == "--problem" && i + 1 < argc) {
      problemFile = argv[++i];
    } else if (arg == "--runs" && i + 1 < argc) {
      runs = static_cast<unsigned int>(std::stoul(argv[++i]));
    } else {
      log = arg;
    }
  }
  ompl::RNG::setSeed(1);

  // The unit square with a wall at x in [0.45, 0.55], open only for y in [0.45, 0.55].
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([](const ob::State* state) {
    const double* x = state->as<ob::RealVectorStateSpace::StateType>()->values;
    return !(x[0] > 0.45 && x[0] < 0.55 && (x[1] < 0.45 || x[1] > 0.55));
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.005);
  ob::ScopedState<> start(space), goal(space);
  start[0] = 0.1, start[1] = 0.1;
  goal[0] = 0.9, goal[1] = 0.1;
  ss.setStartAndGoalStates(start, goal);
  const auto si = ss.getSpaceInformation();
  const auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  ss.setOptimizationObjective(objective);

  // BTIT* like any OMPL planner.
  ss.setPlanner(std::make_shared<btit::planners::BTITstar>(si));
  const ob::PlannerStatus status = ss.solve(seconds);
  const bool valid = status == ob::PlannerStatus::EXACT_SOLUTION && ss.getSolutionPath().check();
  std::cout << "BTIT*: " << status.asString() << ", cost "
            << ss.getSolutionPath().cost(objective).value() << ", "
            << ss.getSolutionPath().getStateCount() << " states, path "
            << (valid ? "valid" : "INVALID") << "\n";
  if (!valid) return 1;

  // A btit problem file: OMPL's SpaceInformation and ProblemDefinition with btit's steering,
  // validity checking and objective.
  if (!problemFile.empty()) {
    const auto setup = btit::loadSetup(problemFile);
    auto planner = std::make_shared<btit::planners::BTITstar>(setup->spaceInformation());
    planner->setProblemDefinition(setup->problemDefinition());
    const ob::PlannerStatus solved = planner->solve(seconds);
    const auto& pdef = setup->problemDefinition();
    const bool ok = solved == ob::PlannerStatus::EXACT_SOLUTION &&
                    pdef->getSolutionPath()->as<og::PathGeometric>()->check();
    std::cout << problemFile << ": " << solved.asString() << ", cost "
              << (ok ? pdef->getSolutionPath()->cost(pdef->getOptimizationObjective()).value()
                     : 0.0)
              << ", path " << (ok ? "valid" : "INVALID") << "\n";
    if (!ok) return 1;
  }

  // Side by side with OMPL's informed trees.
  ompl::tools::Benchmark benchmark(
      ss, "btit_example_R2_wall_with_a_gap");  // no spaces: see the log reader
  benchmark.addPlanner(std::make_shared<btit::planners::BTITstar>(si));
  benchmark.addPlanner(std::make_shared<btit::planners::EITstar>(si));
  // BIT* and ABIT* with r-disc neighbours, as in their papers (OMPL 1.5.2 defaults to k-nearest).
  auto bitstar = std::make_shared<WithoutGraphCounts<og::BITstar>>(si);
  bitstar->setUseKNearest(false);
  benchmark.addPlanner(bitstar);
  auto abitstar = std::make_shared<WithoutGraphCounts<og::ABITstar>>(si);
  abitstar->setUseKNearest(false);
  benchmark.addPlanner(abitstar);
  benchmark.addPlanner(std::make_shared<og::AITstar>(si));
  ompl::tools::Benchmark::Request request(seconds, 4096.0, runs);
  request.displayProgress = false;
  benchmark.benchmark(request);
  if (!benchmark.saveResultsToFile(log.c_str())) return 1;
  // OMPL leaves the runs' messages in the working directory; they go beside the log.
  const std::string console = btit::algorithms::moveBenchmarkConsole(benchmark, log);
  std::cout << "benchmark log: " << log << ", messages: " << (console.empty() ? "none" : console)
            << " (btit " << btit::kPackageVersion << ")\n";
  return 0;
}
