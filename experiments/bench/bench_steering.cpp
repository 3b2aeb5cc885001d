// Steering microbenchmarks: cost and tau* per state pair, and one trajectory state, for each
// model over random pairs within the paper's bounds; and the authors' method on the same pairs
// (SteerAuthorsMethod/: the stationarity polynomial's roots as the eigenvalues of its companion
// matrix, through Eigen's polynomial solver, and the smallest non-negative real one taken as
// tau*; docs/BTIT_REFERENCE.md). Run: build/bin/bench_steering
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <unsupported/Eigen/Polynomials>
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

// The authors' steering: cost'(tau) tau^D = sum_k (1 - k) p_k tau^(D - k) (p from the same
// cost polynomial btit minimises), its roots from the companion matrix's eigenvalues (Eigen's
// PolynomialSolver), the smallest real non-negative one as tau* (the first stationary point, not
// always the minimiser: docs/ARCHITECTURE.md, "Optimal steering"), and the cost there.
btit::dynamics::SteerResult authorsSteering(const Steering& steering, const double* x0,
                                            const double* x1,
                                            Eigen::PolynomialSolver<double, Eigen::Dynamic>& solver,
                                            Eigen::VectorXd& coefficients) {
  double p[Steering::kMaxCostCoefficients];
  int degree = steering.costPolynomial(x0, x1, p);
  while (degree > 1 && p[degree] == 0.0) --degree;
  coefficients.resize(degree + 1);
  for (int k = 0; k <= degree; ++k) coefficients[degree - k] = (1.0 - k) * p[k];
  solver.compute(coefficients);
  double tau = std::numeric_limits<double>::infinity();
  for (const auto& root : solver.roots()) {
    if (std::abs(root.imag()) <= 1e-9 * std::abs(root) && root.real() >= 0.0) {
      tau = std::min(tau, root.real());
    }
  }
  double cost = 0.0;
  for (int k = degree; k >= 0; --k) cost = cost / tau + p[k];
  return {tau, cost * tau};
}

void BM_SteerAuthorsMethod(benchmark::State& state, const char* name) {
  const Steering steering(btit::dynamics::makeSystem(name));
  const Pairs pairs = makePairs(steering.system(), 4096);
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver;
  Eigen::VectorXd coefficients;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto result = authorsSteering(steering, &pairs.from[k * pairs.n], &pairs.to[k * pairs.n],
                                        solver, coefficients);
    benchmark::DoNotOptimize(result);
    k = (k + 1) % pairs.count;
  }
  state.SetItemsProcessed(state.iterations());
  // How often the first stationary point is not btit's optimum on these pairs (cost 1e-9
  // relative above it), as a check that the method is the one described.
  int worse = 0;
  for (std::size_t j = 0; j < pairs.count; ++j) {
    const double* x0 = &pairs.from[j * pairs.n];
    const double* x1 = &pairs.to[j * pairs.n];
    worse += authorsSteering(steering, x0, x1, solver, coefficients).cost >
             steering.solve(x0, x1).cost * (1.0 + 1e-9);
  }
  state.counters["share_not_optimal"] = static_cast<double>(worse) / pairs.count;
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
BENCHMARK_CAPTURE(BM_SteerAuthorsMethod, double_integrator_2d, "double_integrator_2d");
BENCHMARK_CAPTURE(BM_SteerAuthorsMethod, double_integrator_3d, "double_integrator_3d");
BENCHMARK_CAPTURE(BM_SteerAuthorsMethod, linearized_quadrotor, "linearized_quadrotor");
BENCHMARK_CAPTURE(BM_TrajectoryState, double_integrator_2d, "double_integrator_2d");
BENCHMARK_CAPTURE(BM_TrajectoryState, linearized_quadrotor, "linearized_quadrotor");
BENCHMARK_CAPTURE(BM_TrajectoryStateEvaluation, double_integrator_2d, "double_integrator_2d");
BENCHMARK_CAPTURE(BM_TrajectoryStateEvaluation, linearized_quadrotor, "linearized_quadrotor");

BENCHMARK_MAIN();
