// Steering of systems given in problem files: an inline system whose matrices equal a built-in
// model's against that model (the same method must cost the same), and systems that are not
// graded (the general method). Run: build/bin/bench_systems (experiments/bench/README.md).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "algorithms/Problem.h"
#include "algorithms/SystemJson.h"
#include "dynamics/Steering.h"

namespace {

using btit::dynamics::LtiSystem;
using btit::dynamics::Steering;

struct Pairs {
  int n = 0;
  std::vector<double> from;
  std::vector<double> to;
  std::size_t count = 0;
};

// The same pairs for the same bounds: uniform in the state bounds, seed 2024 (as
// bench_steering).
Pairs makePairs(const LtiSystem& system, std::size_t count) {
  std::mt19937_64 rng(2024);
  Pairs pairs;
  pairs.n = system.stateDimension();
  pairs.count = count;
  for (std::size_t k = 0; k < count; ++k) {
    for (auto* side : {&pairs.from, &pairs.to}) {
      for (int i = 0; i < pairs.n; ++i) {
        side->push_back(
            std::uniform_real_distribution<double>(system.lower(i), system.upper(i))(rng));
      }
    }
  }
  return pairs;
}

void steer(benchmark::State& state, const LtiSystem& system) {
  const Steering steering(system);
  const Pairs pairs = makePairs(system, 4096);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(steering.solve(&pairs.from[k * pairs.n], &pairs.to[k * pairs.n]));
    k = (k + 1) % pairs.count;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(steering.graded() ? "exact (graded)" : "general");
}

// The built-in model, and the same matrices read back from a system object as a problem file
// gives them (another name, so that nothing can tell them apart but their numbers).
LtiSystem builtin(const char* name) {
  return btit::dynamics::makeSystem(name);
}
LtiSystem inlineCopy(const char* name) {
  const LtiSystem model = builtin(name);
  nlohmann::json object = btit::algorithms::systemToJson(model);
  object["name"] = std::string(name) + "_inline";
  LtiSystem system = btit::algorithms::parseSystemObject(object, "bench");
  system.lower = model.lower;
  system.upper = model.upper;
  return system;
}

// A problem file's system with its resolved bounds.
LtiSystem fromProblem(const char* relative) {
  return btit::algorithms::loadProblem(std::string(BTIT_SOURCE_DIR) + "/" + relative).system;
}

// Two damped oscillators (omega 2 and 1; R = diag(0.5, 2)), the hardest of the general
// method's cases: a local minimum of cost(tau) every half period.
LtiSystem springs() {
  LtiSystem s = builtin("double_integrator_2d");
  s.name = "springs";
  s.A(2, 0) = -4.0;
  s.A(2, 2) = -0.2;
  s.A(3, 1) = -1.0;
  s.A(3, 3) = -0.1;
  s.R = Eigen::Vector2d(0.5, 2.0).asDiagonal();
  s.lower = Eigen::Vector4d(-2, -2, -2, -2);
  s.upper = Eigen::Vector4d(2, 2, 2, 2);
  return s;
}

void trajectoryStates(benchmark::State& state, const LtiSystem& system) {
  // One edge as the motion validator checks it: the trajectory, then 200 states along it.
  const Steering steering(system);
  const Pairs pairs = makePairs(system, 256);
  std::vector<btit::dynamics::SteerResult> results;
  for (std::size_t k = 0; k < pairs.count; ++k) {
    results.push_back(steering.solve(&pairs.from[k * pairs.n], &pairs.to[k * pairs.n]));
  }
  btit::dynamics::Trajectory trajectory;
  std::vector<double> x(static_cast<std::size_t>(pairs.n));
  std::size_t k = 0;
  for (auto _ : state) {
    steering.trajectory(&pairs.from[k * pairs.n], &pairs.to[k * pairs.n], results[k], trajectory);
    for (int s = 1; s < 200; ++s) {
      trajectory.state(results[k].tau * s / 200.0, x.data());
      benchmark::DoNotOptimize(x.data());
    }
    k = (k + 1) % pairs.count;
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK_CAPTURE(steer, builtin / double_integrator_2d, builtin("double_integrator_2d"));
BENCHMARK_CAPTURE(steer, inline / double_integrator_2d, inlineCopy("double_integrator_2d"));
BENCHMARK_CAPTURE(steer, builtin / double_integrator_3d, builtin("double_integrator_3d"));
BENCHMARK_CAPTURE(steer, inline / double_integrator_3d, inlineCopy("double_integrator_3d"));
BENCHMARK_CAPTURE(steer, builtin / linearized_quadrotor, builtin("linearized_quadrotor"));
BENCHMARK_CAPTURE(steer, inline / linearized_quadrotor, inlineCopy("linearized_quadrotor"));
BENCHMARK_CAPTURE(steer, problem / triple_integrator_2d,
                  fromProblem("environments/systems/triple_integrator_2d.problem.json"));
BENCHMARK_CAPTURE(steer, problem / double_integrator_r01,
                  fromProblem("environments/systems/double_integrator_r01.problem.json"));
BENCHMARK_CAPTURE(steer, problem / drag_2d,
                  fromProblem("environments/systems/drag_2d.problem.json"));
BENCHMARK_CAPTURE(steer, code / springs, springs());
BENCHMARK_CAPTURE(trajectoryStates, builtin / double_integrator_2d,
                  builtin("double_integrator_2d"));
BENCHMARK_CAPTURE(trajectoryStates, problem / drag_2d,
                  fromProblem("environments/systems/drag_2d.problem.json"));

BENCHMARK_MAIN();
