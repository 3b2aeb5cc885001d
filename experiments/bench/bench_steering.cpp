// Steering microbenchmarks: cost and tau* per state pair, and one trajectory state, for each
// model over random pairs within the paper's bounds. Run: build/bin/bench_steering
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "dynamics/Steering.h"

namespace {

using btit::dynamics::Steering;

struct Pairs {
  int n = 0;
  std::vector<double> from;
  std::vector<double> to;
  std::size_t count = 0;
};

Pairs makePairs(const btit::dynamics::LtiSystem& system, std::size_t count) {
  std::mt19937_64 rng(2024);
  Pairs pairs;
  pairs.n = system.stateDimension();
  pairs.count = count;
  for (std::size_t k = 0; k < count; ++k) {
    for (int i = 0; i < pairs.n; ++i) {
      std::uniform_real_distribution<double> coordinate(system.lower(i), system.upper(i));
      pairs.from.push_back(coordinate(rng));
    }
    for (int i = 0; i < pairs.n; ++i) {
      std::uniform_real_distribution<double> coordinate(system.lower(i), system.upper(i));
      pairs.to.push_back(coordinate(rng));
    }
  }
  return pairs;
}

void BM_SteerCostAndTau(benchmark::State& state, const char* name) {
  const Steering steering(btit::dynamics::makeSystem(name));
  const Pairs pairs = makePairs(steering.system(), 4096);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto result = steering.solve(&pairs.from[k * pairs.n], &pairs.to[k * pairs.n]);
    benchmark::DoNotOptimize(result);
    k = (k + 1) % pairs.count;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_SteerByRootIsolation(benchmark::State& state, const char* name) {
  // The generic method alone, for comparison with the specialised quartic solver.
  const Steering steering(btit::dynamics::makeSystem(name));
  const Pairs pairs = makePairs(steering.system(), 4096);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto result =
        steering.solveByRootIsolation(&pairs.from[k * pairs.n], &pairs.to[k * pairs.n]);
    benchmark::DoNotOptimize(result);
    k = (k + 1) % pairs.count;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_TrajectoryState(benchmark::State& state, const char* name) {
  // One trajectory state at a known tau*: builds the trajectory polynomials and evaluates x(t).
  const Steering steering(btit::dynamics::makeSystem(name));
  const Pairs pairs = makePairs(steering.system(), 4096);
  std::vector<btit::dynamics::SteerResult> results;
  for (std::size_t k = 0; k < pairs.count; ++k) {
    results.push_back(steering.solve(&pairs.from[k * pairs.n], &pairs.to[k * pairs.n]));
  }
  std::vector<double> x(pairs.n);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto trajectory =
        steering.trajectory(&pairs.from[k * pairs.n], &pairs.to[k * pairs.n], results[k]);
    trajectory.state(0.37 * results[k].tau, x.data());
    benchmark::DoNotOptimize(x.data());
    k = (k + 1) % pairs.count;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_TrajectoryStateEvaluation(benchmark::State& state, const char* name) {
  // x(t) on an already built trajectory: the per-state cost of collision checking an edge.
  const Steering steering(btit::dynamics::makeSystem(name));
  const Pairs pairs = makePairs(steering.system(), 1);
  const auto trajectory = steering.trajectory(pairs.from.data(), pairs.to.data());
  std::vector<double> x(pairs.n);
  double t = 0.0;
  const double dt = trajectory.duration() / 200.0;
  for (auto _ : state) {
    trajectory.state(t, x.data());
    benchmark::DoNotOptimize(x.data());
    t = t + dt > trajectory.duration() ? 0.0 : t + dt;
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK_CAPTURE(BM_SteerCostAndTau, double_integrator_2d, "double_integrator_2d");
BENCHMARK_CAPTURE(BM_SteerCostAndTau, double_integrator_3d, "double_integrator_3d");
BENCHMARK_CAPTURE(BM_SteerCostAndTau, linearized_quadrotor, "linearized_quadrotor");
BENCHMARK_CAPTURE(BM_SteerByRootIsolation, double_integrator_2d, "double_integrator_2d");
BENCHMARK_CAPTURE(BM_TrajectoryState, double_integrator_2d, "double_integrator_2d");
BENCHMARK_CAPTURE(BM_TrajectoryState, linearized_quadrotor, "linearized_quadrotor");
BENCHMARK_CAPTURE(BM_TrajectoryStateEvaluation, double_integrator_2d, "double_integrator_2d");
BENCHMARK_CAPTURE(BM_TrajectoryStateEvaluation, linearized_quadrotor, "linearized_quadrotor");

BENCHMARK_MAIN();
