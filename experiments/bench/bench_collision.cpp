// Cost of one state validity check (bounds + obstacles) for FCL and the fast path, on random
// positions in the empty, one-wall and 40-box worlds, 2D and 3D, and in the paper's labs
// (environments/worlds/lab_dir.json, lab_lq.json). Run:
//   build/bin/bench_collision --benchmark_min_time=0.5 --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "environments/CollisionChecker.h"
#include "environments/SyntheticWorlds.h"
#include "environments/World.h"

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

}  // namespace

int main(int argc, char** argv) {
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
