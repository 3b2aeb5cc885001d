// SteeringModel's cache of directed edges: every answer is the uncached solve's, bit for bit;
// only misses are solved; slots shared by several edges never answer for another edge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "algorithms/kinodynamic/SteeringModel.h"
#include "dynamics/LtiSystem.h"

namespace btit::algorithms::kinodynamic {
namespace {

Problem problemOf(const std::string& system) {
  Problem problem;
  problem.system = dynamics::makeSystem(system);
  return problem;
}

// count random edges (x0, x1), both states uniform in [-2, 2]^n.
std::vector<std::vector<double>> randomEdges(int n, int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0);
  std::vector<std::vector<double>> edges(static_cast<std::size_t>(count));
  for (auto& edge : edges) {
    edge.resize(2 * static_cast<std::size_t>(n));
    for (double& value : edge) value = coordinate(rng);
  }
  return edges;
}

void expectSameResult(const dynamics::SteerResult& cached, const dynamics::SteerResult& solved) {
  EXPECT_EQ(cached.tau, solved.tau);
  EXPECT_EQ(cached.cost, solved.cost);
}

class SteeringCache : public ::testing::TestWithParam<std::string> {};

TEST_P(SteeringCache, EveryAnswerIsTheUncachedSolveAndOnlyMissesAreSolved) {
  // 8 slots for 300 edges: most slots are shared, so a re-ask of an old edge usually finds
  // another edge in its slot and must solve; an immediate re-ask must hit.
  const SteeringModel model(problemOf(GetParam()), 8);
  const int n = model.stateDimension();
  const auto edges = randomEdges(n, 300, 7);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> earlier;
  std::uint64_t immediateHits = 0;
  std::uint64_t oldMisses = 0;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const double* x0 = edges[k].data();
    const double* x1 = x0 + n;
    const auto solved = model.steering().solve(x0, x1);
    std::uint64_t before = model.steeringSolves();
    expectSameResult(model.solve(x0, x1), solved);
    EXPECT_EQ(model.steeringSolves(), before + 1) << "a new edge is solved";
    before = model.steeringSolves();
    expectSameResult(model.solve(x0, x1), solved);
    immediateHits += model.steeringSolves() == before ? 1 : 0;
    // An earlier edge: answered right whether its slot still holds it or not.
    const std::size_t j = earlier(rng) % (k + 1);
    const double* y0 = edges[j].data();
    before = model.steeringSolves();
    expectSameResult(model.solve(y0, y0 + n), model.steering().solve(y0, y0 + n));
    oldMisses += model.steeringSolves() - before;
  }
  EXPECT_EQ(immediateHits, edges.size());
  EXPECT_GT(oldMisses, edges.size() / 2) << "too few slot collisions to test them";
  EXPECT_EQ(model.steeringCalls(), 3 * edges.size());
}

TEST_P(SteeringCache, EdgesThatDifferInTheLastCoordinateOnlyAreTwoEdges) {
  // Each coordinate of x0 and x1 is part of the key: an edge that differs from the cached one
  // in one value, by one ulp, is solved, and the cached edge is still answered exactly.
  const SteeringModel model(problemOf(GetParam()), 1);
  const int n = model.stateDimension();
  int solvedAgain = 0;
  for (int i = 0; i < 2 * n; ++i) {
    auto edge = randomEdges(n, 1, 20 + static_cast<std::uint32_t>(i)).front();
    auto other = edge;
    other[static_cast<std::size_t>(i)] = std::nextafter(edge[static_cast<std::size_t>(i)], 10.0);
    model.solve(edge.data(), edge.data() + n);
    const std::uint64_t before = model.steeringSolves();
    expectSameResult(model.solve(other.data(), other.data() + n),
                     model.steering().solve(other.data(), other.data() + n));
    solvedAgain += model.steeringSolves() == before + 1 ? 1 : 0;
  }
  EXPECT_EQ(solvedAgain, 2 * n);
}

TEST_P(SteeringCache, WithoutACacheEveryCallIsSolved) {
  const SteeringModel model(problemOf(GetParam()), 0);
  const int n = model.stateDimension();
  const auto edge = randomEdges(n, 1, 3).front();
  for (int k = 0; k < 3; ++k) {
    expectSameResult(model.solve(edge.data(), edge.data() + n),
                     model.steering().solve(edge.data(), edge.data() + n));
  }
  EXPECT_EQ(model.steeringSolves(), 3u);
  EXPECT_EQ(model.steeringCalls(), 3u);
}

INSTANTIATE_TEST_SUITE_P(Systems, SteeringCache,
                         ::testing::Values("double_integrator_2d", "linearized_quadrotor"));

}  // namespace
}  // namespace btit::algorithms::kinodynamic
