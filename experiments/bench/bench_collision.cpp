// Cost of one state validity check (bounds + obstacles) for FCL and the fast path, on random
// positions in the empty, one-wall and 40-box worlds, 2D and 3D, and in the paper's labs
// (environments/worlds/lab_dir.json, lab_lq.json); and of whole edge checks (EdgeCheck/...):
// the trajectory states, state bounds and collision of edges recorded from real runs of the
// labs (experiments/bench/data/*.edges.json, bench_record_edges), by the motion validator's
// block check and one state at a time. Run:
//   build/bin/bench_collision --benchmark_min_time=0.5 --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "environments/CollisionChecker.h"
#include "environments/SyntheticWorlds.h"
#include "environments/World.h"
#include "experiments/bench/EdgeRecords.h"

namespace {

using btit::environments::CollisionBackend;
using btit::environments::CollisionChecker;
using btit::environments::World;

/// Random positions in the world's bounds, stored flat (dimension values per state); enough of
/// them that the benchmark does not just replay a few cached answers.
std::vector<double> randomPositions(const World& world, std::size_t count) {
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> positions(count * world.dimension);
  for (std::size_t s = 0; s < count; ++s) {
    for (int i = 0; i < world.dimension; ++i) {
      positions[s * world.dimension + i] =
          world.lower[i] + unit(random) * (world.upper[i] - world.lower[i]);
    }
  }
  return positions;
}

void benchIsValid(benchmark::State& state, const World& world, CollisionBackend backend) {
  const CollisionChecker checker(world, backend);
  constexpr std::size_t kStates = 1 << 14;
  const std::vector<double> positions = randomPositions(world, kStates);
  std::size_t s = 0;
  std::int64_t valid = 0;
  for (auto _ : state) {
    const bool ok = checker.isValid(&positions[s * world.dimension]);
    benchmark::DoNotOptimize(ok);
    valid += ok;
    s = (s + 1) % kStates;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["ns_per_check"] =
      benchmark::Counter(static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["valid_share"] =
      static_cast<double>(valid) / static_cast<double>(state.iterations());
}

/// A lab's recorded edges with the adapter they were recorded with (the paper's defaults) and
/// each edge's steering result, solved once: an edge check is timed without its solve.
struct RecordedLab {
  std::string name;
  btit::bench::EdgeRecords records;
  std::unique_ptr<btit::algorithms::kinodynamic::KinodynamicSetup> setup;
  std::vector<btit::dynamics::SteerResult> results;
};

std::shared_ptr<const RecordedLab> loadRecordedLab(const std::string& name) {
  auto lab = std::make_shared<RecordedLab>();
  lab->name = name;
  lab->records = btit::bench::loadEdgeRecords(std::string(BTIT_SOURCE_DIR) +
                                              "/experiments/bench/data/" + name + ".edges.json");
  btit::algorithms::kinodynamic::AdapterOptions adapter;
  adapter.statesPerEdge = lab->records.statesPerEdge;
  lab->setup = std::make_unique<btit::algorithms::kinodynamic::KinodynamicSetup>(
      btit::algorithms::loadProblem(std::string(BTIT_SOURCE_DIR) + "/" + lab->records.problem),
      adapter);
  const auto& steering = lab->setup->model()->steering();
  for (std::size_t e = 0; e < lab->records.size(); ++e) {
    lab->results.push_back(steering.solve(lab->records.from(e), lab->records.to(e)));
  }
  return lab;
}

enum class EdgeMix { All, Valid, Invalid };

/// One iteration checks one recorded edge wholly (ranks 0..N, up to its first invalid state),
/// the edges of the mix in turn; a check whose answer differs from the recorded one (checked
/// one state at a time when recorded) ends the benchmark with an error. Counters: states
/// checked per edge (as the validator counts them), and the share of valid edges.
void benchEdgeCheck(benchmark::State& state, std::shared_ptr<const RecordedLab> lab, EdgeMix mix,
                    bool block) {
  const auto& records = lab->records;
  const int n = records.statesPerEdge;
  std::vector<std::size_t> edges;
  for (std::size_t e = 0; e < records.size(); ++e) {
    const bool valid = records.firstInvalid[e] == n;
    if (mix == EdgeMix::All || valid == (mix == EdgeMix::Valid)) edges.push_back(e);
  }
  if (edges.empty()) {
    state.SkipWithError("no recorded edge of this kind");
    return;
  }
  const auto& validator = *lab->setup->motionValidator();
  const std::vector<int>& order = validator.checkOrder();
  std::size_t next = 0;
  std::int64_t states = 0;
  std::int64_t valid = 0;
  for (auto _ : state) {
    const std::size_t e = edges[next];
    const double* x0 = records.from(e);
    const double* x1 = records.to(e);
    const int rank = block
                         ? validator.checkTrajectory(x0, x1, lab->results[e], 0, n, order)
                         : validator.checkTrajectoryOneByOne(x0, x1, lab->results[e], 0, n, order);
    if (rank != records.firstInvalid[e]) {
      state.SkipWithError("an edge's answer differs from the recorded one");
      break;
    }
    states += rank == n ? n : rank + 1;
    valid += rank == n;
    next = next + 1 == edges.size() ? 0 : next + 1;
  }
  state.counters["states_per_edge"] =
      benchmark::Counter(static_cast<double>(states), benchmark::Counter::kAvgIterations);
  state.counters["valid_share"] =
      benchmark::Counter(static_cast<double>(valid), benchmark::Counter::kAvgIterations);
  state.counters["ns_per_state"] =
      benchmark::Counter(static_cast<double>(states) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"lab_dir", "lab_lq"}) {
    const auto lab = loadRecordedLab(name);
    for (const auto& [mix, mixName] :
         {std::pair{EdgeMix::All, "all"}, std::pair{EdgeMix::Valid, "valid"},
          std::pair{EdgeMix::Invalid, "invalid"}}) {
      for (const bool block : {true, false}) {
        const std::string benchmarkName = std::string("EdgeCheck/") + name + "/" + mixName + "/" +
                                          (block ? "block" : "one-by-one");
        benchmark::RegisterBenchmark(benchmarkName.c_str(), benchEdgeCheck, lab, mix, block);
      }
    }
  }
  for (int dimension : {2, 3}) {
    const std::vector<World> worlds = {
        btit::environments::emptyWorld(dimension), btit::environments::oneWallWorld(dimension),
        btit::environments::clutteredWorld(dimension, 40, 1),
        btit::environments::loadWorld(std::string(BTIT_SOURCE_DIR) + "/environments/worlds/" +
                                      (dimension == 2 ? "lab_dir.json" : "lab_lq.json"))};
    for (const World& world : worlds) {
      for (CollisionBackend backend : {CollisionBackend::Fcl, CollisionBackend::Fast}) {
        const std::string name =
            "isValid/" + world.name + "/" + (backend == CollisionBackend::Fcl ? "fcl" : "fast");
        benchmark::RegisterBenchmark(name.c_str(), benchIsValid, world, backend);
      }
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
