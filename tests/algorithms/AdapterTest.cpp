// The kinodynamic OMPL adapter: interpolation, motion validation along steering trajectories,
// the informed sampler and the symmetric position bound.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "algorithms/kinodynamic/InformedSteeringSampler.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/kinodynamic/PositionLowerBound.h"
#include "common/Error.h"
#include "tests/algorithms/TestSupport.h"

namespace btit::algorithms::kinodynamic {
namespace {

using testing::emptyWorld2d;
using testing::makeProblem;

ompl::base::ScopedState<> stateOf(const KinodynamicSetup& setup, const Eigen::VectorXd& x) {
  ompl::base::ScopedState<> state(setup.spaceInformation()->getStateSpace());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    state[static_cast<unsigned int>(i)] = x(i);
  }
  return state;
}

Eigen::VectorXd valuesOf(const ompl::base::State* state, int n) {
  return Eigen::Map<const Eigen::VectorXd>(
      state->as<ompl::base::RealVectorStateSpace::StateType>()->values, n);
}

// A straight rest-to-rest edge along y = 5 in an empty 10 x 10 world, and its trajectory.
struct StraightEdge {
  Eigen::VectorXd from = Eigen::Vector4d(1.0, 5.0, 0.0, 0.0);
  Eigen::VectorXd to = Eigen::Vector4d(9.0, 5.0, 0.0, 0.0);
};

// A thin wall across y = 5 placed between the 4th and 5th of 10 equally timed samples of the
// edge: missed at 10 states per edge, hit at 200.
environments::World grazingWorld(const StraightEdge& edge) {
  const dynamics::Steering steering(dynamics::makeSystem("double_integrator_2d"));
  const auto result = steering.solve(edge.from, edge.to);
  const auto trajectory = steering.trajectory(edge.from, edge.to);
  const double x4 = trajectory.state(0.4 * result.tau)(0);
  const double x5 = trajectory.state(0.5 * result.tau)(0);
  environments::World world = emptyWorld2d(10.0, 10.0);
  environments::Box wall;
  wall.center = Eigen::Vector3d(0.5 * (x4 + x5), 5.0, 0.0);
  wall.size = Eigen::Vector3d(0.1, 1.0, environments::kPlanarBoxHeight);
  world.boxes.push_back(wall);
  // The premise of the test: the 10 samples straddle the wall with room to spare, and the
  // sample spacing at 200 states is below the wall's thickness.
  EXPECT_GT(x5 - x4, 0.5);
  EXPECT_LT(trajectory.state(0.45 * result.tau)(0) - trajectory.state(0.445 * result.tau)(0), 0.1);
  return world;
}

TEST(StateSpace, InterpolateEndpointsAreTheStates) {
  const StraightEdge edge;
  const Eigen::Vector4d from(1.0, 2.0, 0.5, -0.3);
  const Eigen::Vector4d to(7.0, 6.0, -1.0, 1.2);
  KinodynamicSetup setup(makeProblem("double_integrator_2d", emptyWorld2d(10, 10), from, to), {});
  const auto a = stateOf(setup, from);
  const auto b = stateOf(setup, to);
  ompl::base::ScopedState<> out(setup.spaceInformation()->getStateSpace());
  const auto& space = setup.spaceInformation()->getStateSpace();
  space->interpolate(a.get(), b.get(), 0.0, out.get());
  EXPECT_EQ(valuesOf(out.get(), 4), from);
  space->interpolate(a.get(), b.get(), 1.0, out.get());
  EXPECT_EQ(valuesOf(out.get(), 4), to);
}

TEST(StateSpace, InterpolateFollowsTheSteeringTrajectory) {
  const Eigen::Vector4d from(1.0, 2.0, 0.5, -0.3);
  const Eigen::Vector4d to(7.0, 6.0, -1.0, 1.2);
  KinodynamicSetup setup(makeProblem("double_integrator_2d", emptyWorld2d(10, 10), from, to), {});
  const auto a = stateOf(setup, from);
  const auto b = stateOf(setup, to);
  ompl::base::ScopedState<> out(setup.spaceInformation()->getStateSpace());
  setup.spaceInformation()->getStateSpace()->interpolate(a.get(), b.get(), 0.3, out.get());
  const auto& steering = setup.model()->steering();
  const auto expected = steering.trajectory(from, to).state(0.3 * steering.solve(from, to).tau);
  EXPECT_LT((valuesOf(out.get(), 4) - expected).norm(), 1e-12);
}

TEST(StateSpace, DistanceIsEuclideanOverTheFullState) {
  const Eigen::Vector4d from(1.0, 2.0, 0.5, -0.3);
  const Eigen::Vector4d to(7.0, 6.0, -1.0, 1.2);
  KinodynamicSetup setup(makeProblem("double_integrator_2d", emptyWorld2d(10, 10), from, to), {});
  EXPECT_NEAR(
      setup.spaceInformation()->distance(stateOf(setup, from).get(), stateOf(setup, to).get()),
      (to - from).norm(), 1e-12);
  EXPECT_TRUE(setup.spaceInformation()->getStateSpace()->isMetricSpace());
}

TEST(BisectionOrder, VisitsEveryIndexOnceEndFirstThenMidpoints) {
  const auto order = bisectionOrder(200);
  ASSERT_EQ(order.size(), 200u);
  EXPECT_EQ(order[0], 200);
  EXPECT_EQ(order[1], 100);
  EXPECT_EQ(order[2], 50);
  EXPECT_EQ(order[3], 150);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(sorted[static_cast<std::size_t>(i)], i + 1);
  }
}

TEST(MotionValidator, GrazingEdgeRejectedAt200StatesAcceptedAt10) {
  const StraightEdge edge;
  const auto problem = makeProblem("double_integrator_2d", grazingWorld(edge), edge.from, edge.to);
  AdapterOptions coarse;
  coarse.statesPerEdge = 10;
  KinodynamicSetup coarseSetup(problem, coarse);
  KinodynamicSetup fineSetup(problem, AdapterOptions{});
  EXPECT_TRUE(coarseSetup.spaceInformation()->checkMotion(stateOf(coarseSetup, edge.from).get(),
                                                          stateOf(coarseSetup, edge.to).get()));
  EXPECT_FALSE(fineSetup.spaceInformation()->checkMotion(stateOf(fineSetup, edge.from).get(),
                                                         stateOf(fineSetup, edge.to).get()));
  EXPECT_EQ(coarseSetup.motionValidator()->stateChecks(), 10u);
}

TEST(MotionValidator, VelocityBoundViolationRejectedUnlessBoundsAreOff) {
  // Rest to rest over 18 m: the optimal trajectory peaks at about 2.6 m/s, above the 2 m/s bound.
  const Eigen::Vector4d from(1.0, 5.0, 0.0, 0.0);
  const Eigen::Vector4d to(19.0, 5.0, 0.0, 0.0);
  const auto problem = makeProblem("double_integrator_2d", emptyWorld2d(20.0, 10.0), from, to);
  KinodynamicSetup bounded(problem, AdapterOptions{});
  AdapterOptions positionsOnly;
  positionsOnly.checkStateBounds = false;
  KinodynamicSetup unbounded(problem, positionsOnly);
  EXPECT_FALSE(bounded.spaceInformation()->checkMotion(stateOf(bounded, from).get(),
                                                       stateOf(bounded, to).get()));
  EXPECT_TRUE(unbounded.spaceInformation()->checkMotion(stateOf(unbounded, from).get(),
                                                        stateOf(unbounded, to).get()));
}

TEST(MotionValidator, ValidEdgeInEmptyWorldPassesBothOverloads) {
  const StraightEdge edge;
  KinodynamicSetup setup(
      makeProblem("double_integrator_2d", emptyWorld2d(10, 10), edge.from, edge.to), {});
  const auto a = stateOf(setup, edge.from);
  const auto b = stateOf(setup, edge.to);
  EXPECT_TRUE(setup.spaceInformation()->checkMotion(a.get(), b.get()));
  std::pair<ompl::base::State*, double> lastValid{nullptr, -1.0};
  EXPECT_TRUE(setup.motionValidator()->checkMotion(a.get(), b.get(), lastValid));
}

TEST(MotionValidator, LastValidIsTheStateBeforeTheFirstCollision) {
  const StraightEdge edge;
  const auto problem = makeProblem("double_integrator_2d", grazingWorld(edge), edge.from, edge.to);
  KinodynamicSetup setup(problem, AdapterOptions{});
  const auto a = stateOf(setup, edge.from);
  const auto b = stateOf(setup, edge.to);
  ompl::base::ScopedState<> last(setup.spaceInformation()->getStateSpace());
  std::pair<ompl::base::State*, double> lastValid{last.get(), -1.0};
  ASSERT_FALSE(setup.motionValidator()->checkMotion(a.get(), b.get(), lastValid));
  // The wall lies between 40% and 50% of the duration.
  EXPECT_GT(lastValid.second, 0.4);
  EXPECT_LT(lastValid.second, 0.5);
  const auto& steering = setup.model()->steering();
  const double tau = steering.solve(edge.from, edge.to).tau;
  const auto trajectory = steering.trajectory(edge.from, edge.to);
  EXPECT_LT((valuesOf(last.get(), 4) - trajectory.state(lastValid.second * tau)).norm(), 1e-12);
  EXPECT_TRUE(setup.validityChecker()->isValid(last.get()));
  const double nextFraction = lastValid.second + 1.0 / 200.0;
  EXPECT_FALSE(setup.validityChecker()->isValid(trajectory.state(nextFraction * tau).data()));
}

TEST(MotionValidator, CountsSteeringEvaluations) {
  const StraightEdge edge;
  KinodynamicSetup setup(
      makeProblem("double_integrator_2d", emptyWorld2d(10, 10), edge.from, edge.to), {});
  const auto before = setup.model()->steeringCalls();
  setup.spaceInformation()->checkMotion(stateOf(setup, edge.from).get(),
                                        stateOf(setup, edge.to).get());
  EXPECT_EQ(setup.model()->steeringCalls(), before + 1);
  EXPECT_EQ(setup.motionValidator()->motionChecks(), 1u);
}

// The sampler of a DI problem in an empty 10 x 10 world from (1, 1) to (9, 9), at rest.
// Default adapter options unless given (a test of exact counts uses the plain uniform draws).
struct SamplerFixture {
  explicit SamplerFixture(const AdapterOptions& options = {})
      : setup(makeProblem("double_integrator_2d", emptyWorld2d(10, 10), start, goal), options) {}
  Eigen::VectorXd start = Eigen::Vector4d(1.0, 1.0, 0.0, 0.0);
  Eigen::VectorXd goal = Eigen::Vector4d(9.0, 9.0, 0.0, 0.0);
  KinodynamicSetup setup;
  double minimumCost = setup.model()->steering().solve(start, goal).cost;
  ompl::base::InformedSamplerPtr sampler =
      setup.objective()->allocInformedStateSampler(setup.problemDefinition(), 50);
  ompl::base::ScopedState<> state{setup.spaceInformation()->getStateSpace()};

  double solutionCostThrough(const ompl::base::State* s) const {
    const Eigen::VectorXd x = valuesOf(s, 4);
    const auto& steering = setup.model()->steering();
    return steering.solve(start, x).cost + steering.solve(x, goal).cost;
  }
};

TEST(InformedSampler, EverySampleBeatsTheCost) {
  SamplerFixture f;
  const ompl::base::Cost maxCost(1.2 * f.minimumCost);
  int accepted = 0;
  for (int i = 0; i < 300; ++i) {
    if (!f.sampler->sampleUniform(f.state.get(), maxCost)) {
      continue;
    }
    ++accepted;
    EXPECT_LT(f.solutionCostThrough(f.state.get()), maxCost.value());
    EXPECT_TRUE(f.setup.spaceInformation()->satisfiesBounds(f.state.get()));
  }
  EXPECT_GT(accepted, 50);
}

TEST(InformedSampler, IntervalSamplesLieBetweenTheCosts) {
  SamplerFixture f;
  const ompl::base::Cost minCost(1.1 * f.minimumCost);
  const ompl::base::Cost maxCost(1.4 * f.minimumCost);
  int accepted = 0;
  for (int i = 0; i < 300; ++i) {
    if (!f.sampler->sampleUniform(f.state.get(), minCost, maxCost)) {
      continue;
    }
    ++accepted;
    const double cost = f.solutionCostThrough(f.state.get());
    EXPECT_GE(cost, minCost.value());
    EXPECT_LT(cost, maxCost.value());
  }
  EXPECT_GT(accepted, 20);
}

AdapterOptions uniformSampling() {
  AdapterOptions options;
  options.sampler.distribution = SamplingDistribution{1.0, 1.0};
  return options;
}

TEST(InformedSampler, TinyInformedSetGivesUpAfterBoundedAttempts) {
  SamplerFixture f(uniformSampling());
  const auto* sampler = dynamic_cast<const InformedSteeringSampler*>(f.sampler.get());
  ASSERT_NE(sampler, nullptr);
  const ompl::base::Cost maxCost(f.minimumCost * (1.0 + 1e-9));
  for (int call = 1; call <= 10; ++call) {
    EXPECT_FALSE(f.sampler->sampleUniform(f.state.get(), maxCost));
    EXPECT_EQ(sampler->draws(), static_cast<std::uint64_t>(50 * call));
  }
  // Laplace-smoothed acceptance rate: (0 + 1) / (500 + 2) of the full measure.
  const double full = f.setup.spaceInformation()->getSpaceMeasure();
  EXPECT_NEAR(f.sampler->getInformedMeasure(maxCost), full / 502.0, 1e-9 * full);
}

TEST(InformedSampler, InfiniteCostSamplesUniformly) {
  SamplerFixture f;
  const ompl::base::Cost infinite(std::numeric_limits<double>::infinity());
  EXPECT_TRUE(f.sampler->sampleUniform(f.state.get(), infinite));
  EXPECT_DOUBLE_EQ(f.sampler->getInformedMeasure(infinite),
                   f.setup.spaceInformation()->getSpaceMeasure());
}

TEST(InformedSampler, StopConditionEndsSamplingAfterOneUniformDraw) {
  SamplerFixture f;
  f.setup.objective()->setSamplingStop([] { return true; });
  const auto* sampler = dynamic_cast<const InformedSteeringSampler*>(f.sampler.get());
  const auto stepsBefore = f.setup.model()->steeringCalls();
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(f.sampler->sampleUniform(f.state.get(), ompl::base::Cost(2.0 * f.minimumCost)));
    EXPECT_TRUE(f.setup.spaceInformation()->satisfiesBounds(f.state.get()));
  }
  EXPECT_EQ(sampler->draws(), 100u);
  EXPECT_EQ(f.setup.model()->steeringCalls(), stepsBefore);
}

TEST(InformedSampler, SameSeedGivesTheSameSamples) {
  SamplerFixture f;
  AdapterOptions seeded;
  seeded.sampler.seed = 11;
  const auto problem = f.setup.model()->problem();
  KinodynamicSetup first(problem, seeded);
  KinodynamicSetup second(problem, seeded);
  const auto a = first.objective()->allocInformedStateSampler(first.problemDefinition(), 50);
  const auto b = second.objective()->allocInformedStateSampler(second.problemDefinition(), 50);
  ompl::base::ScopedState<> x(first.spaceInformation()->getStateSpace());
  ompl::base::ScopedState<> y(second.spaceInformation()->getStateSpace());
  const ompl::base::Cost maxCost(1.5 * f.minimumCost);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(a->sampleUniform(x.get(), maxCost), b->sampleUniform(y.get(), maxCost));
    EXPECT_EQ(valuesOf(x.get(), 4), valuesOf(y.get(), 4));
  }
}

TEST(InformedSampler, MeasureShrinksWithTheCost) {
  SamplerFixture f;
  const ompl::base::Cost loose(3.0 * f.minimumCost);
  const ompl::base::Cost tight(1.1 * f.minimumCost);
  for (int i = 0; i < 200; ++i) {
    f.sampler->sampleUniform(f.state.get(), loose);
  }
  const double looseMeasure = f.sampler->getInformedMeasure(loose);
  for (int i = 0; i < 200; ++i) {
    f.sampler->sampleUniform(f.state.get(), tight);
  }
  EXPECT_LT(f.sampler->getInformedMeasure(tight), looseMeasure);
  EXPECT_LE(looseMeasure, f.setup.spaceInformation()->getSpaceMeasure());
}

TEST(PositionLowerBound, AdmissibleSymmetricAndConsistentOnRandomStates) {
  const auto system = dynamics::makeSystem("double_integrator_2d");
  const PositionLowerBound bound(system);
  ASSERT_TRUE(bound.informative());
  const dynamics::Steering steering(system);
  ompl::RNG rng(7);
  const auto randomState = [&] {
    Eigen::VectorXd x(4);
    for (int i = 0; i < 4; ++i) {
      x(i) = rng.uniformReal(system.lower(i), system.upper(i));
    }
    return x;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::VectorXd a = randomState();
    const Eigen::VectorXd b = randomState();
    const Eigen::VectorXd c = randomState();
    const double hab = bound(a.data(), b.data());
    EXPECT_LE(hab, steering.solve(a, b).cost * (1.0 + 1e-12));
    EXPECT_LE(hab, steering.solve(b, a).cost * (1.0 + 1e-12));
    EXPECT_DOUBLE_EQ(hab, bound(b.data(), a.data()));
    EXPECT_LE(bound(a.data(), c.data()), hab + bound(b.data(), c.data()) + 1e-9);
  }
  EXPECT_EQ(bound.ofDistance(0.0), 0.0);
  EXPECT_GT(bound.ofDistance(5.0), 0.0);
}

TEST(PositionLowerBound, QuadrotorBoundUsesTheZAxisAndIsAdmissible) {
  const auto system = dynamics::makeSystem("linearized_quadrotor");
  const PositionLowerBound bound(system);
  ASSERT_TRUE(bound.informative());
  EXPECT_EQ(bound.axisCount(), 1);
  const dynamics::Steering steering(system);
  ompl::RNG rng(5);
  const auto randomState = [&] {
    Eigen::VectorXd x(10);
    for (int i = 0; i < 10; ++i) {
      x(i) = rng.uniformReal(system.lower(i), system.upper(i));
    }
    return x;
  };
  int positive = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::VectorXd a = randomState();
    Eigen::VectorXd b = randomState();
    const double h = bound(a.data(), b.data());
    positive += h > 0.0 ? 1 : 0;
    EXPECT_LE(h, steering.solve(a, b).cost * (1.0 + 1e-12));
    EXPECT_LE(h, steering.solve(b, a).cost * (1.0 + 1e-12));
    EXPECT_DOUBLE_EQ(h, bound(b.data(), a.data()));
    // Only the z distance matters.
    b(0) = a(0);
    b(1) = a(1);
    EXPECT_DOUBLE_EQ(h, bound(a.data(), b.data()));
  }
  EXPECT_GT(positive, 900);
}

TEST(PositionLowerBound, IsZeroWithoutADoubleIntegratorAxis) {
  // A 1D triple integrator: the third derivative of p is u.
  dynamics::LtiSystem system;
  system.name = "triple_integrator";
  system.A = Eigen::Matrix3d::Zero();
  system.A(0, 1) = 1.0;
  system.A(1, 2) = 1.0;
  system.B = Eigen::Vector3d(0.0, 0.0, 1.0);
  system.c = Eigen::Vector3d::Zero();
  system.R = Eigen::Matrix<double, 1, 1>::Identity();
  system.lower = Eigen::Vector3d(0.0, -1.0, -1.0);
  system.upper = Eigen::Vector3d(10.0, 1.0, 1.0);
  system.stateNames = {"p", "v", "a"};
  system.positionDimension = 1;
  const PositionLowerBound bound(system);
  EXPECT_FALSE(bound.informative());
  const Eigen::Vector3d a(1.0, 0.0, 0.0);
  const Eigen::Vector3d b(9.0, 0.0, 0.0);
  EXPECT_EQ(bound(a.data(), b.data()), 0.0);
}

TEST(Objective, HeuristicModes) {
  const Eigen::Vector4d from(1.0, 2.0, 0.5, -0.3);
  const Eigen::Vector4d to(7.0, 6.0, -1.0, 1.2);
  const auto problem = makeProblem("double_integrator_2d", emptyWorld2d(10, 10), from, to);
  KinodynamicSetup steeringSetup(problem, {});
  AdapterOptions symmetric;
  symmetric.heuristic = HeuristicMode::SymmetricPositionBound;
  KinodynamicSetup symmetricSetup(problem, symmetric);
  const auto a = stateOf(steeringSetup, from);
  const auto b = stateOf(steeringSetup, to);
  const double cost = steeringSetup.objective()->motionCost(a.get(), b.get()).value();
  EXPECT_DOUBLE_EQ(cost, steeringSetup.model()->steering().solve(from, to).cost);
  EXPECT_DOUBLE_EQ(steeringSetup.objective()->motionCostHeuristic(a.get(), b.get()).value(), cost);
  const double h = symmetricSetup.objective()->motionCostHeuristic(a.get(), b.get()).value();
  EXPECT_LT(h, cost);
  EXPECT_DOUBLE_EQ(h, symmetricSetup.objective()->motionCostHeuristic(b.get(), a.get()).value());
  EXPECT_DOUBLE_EQ(symmetricSetup.objective()->motionCost(a.get(), b.get()).value(), cost);
}

TEST(Objective, SymmetricSteeringIsTheSmallerDirectionAndBoundsThePositionBoundFromAbove) {
  // min(c*(a, b), c*(b, a)): symmetric, admissible in both directions (it equals one of them),
  // at least the position bound, and strictly tighter than it on most random pairs; the
  // cost-to-go heuristic is the same function against the goal.
  const Eigen::Vector4d from(1.0, 2.0, 0.5, -0.3);
  const Eigen::Vector4d to(7.0, 6.0, -1.0, 1.2);
  const auto problem = makeProblem("double_integrator_2d", emptyWorld2d(10, 10), from, to);
  AdapterOptions steeringMin;
  steeringMin.heuristic = HeuristicMode::SymmetricSteering;
  AdapterOptions positionBound;
  positionBound.heuristic = HeuristicMode::SymmetricPositionBound;
  KinodynamicSetup minSetup(problem, steeringMin);
  KinodynamicSetup boundSetup(problem, positionBound);
  const auto& objective = *minSetup.objective();
  const auto& steering = minSetup.model()->steering();
  const auto& system = minSetup.model()->problem().system;
  ompl::RNG rng(17);
  const auto randomState = [&] {
    Eigen::Vector4d x;
    for (int i = 0; i < 4; ++i) x(i) = rng.uniformReal(system.lower(i), system.upper(i));
    return x;
  };
  int tighter = 0;
  int reversedSmaller = 0;
  const int pairs = 500;
  for (int trial = 0; trial < pairs; ++trial) {
    const Eigen::Vector4d x = randomState();
    const Eigen::Vector4d y = randomState();
    const auto a = stateOf(minSetup, x);
    const auto b = stateOf(minSetup, y);
    const double forward = steering.solve(x, y).cost;
    const double backward = steering.solve(y, x).cost;
    const double h = objective.motionCostHeuristic(a.get(), b.get()).value();
    EXPECT_EQ(h, objective.motionCostHeuristic(b.get(), a.get()).value());
    EXPECT_LE(h, forward);
    EXPECT_LE(h, backward);
    EXPECT_EQ(h, std::min(forward, backward));
    const double bound = boundSetup.objective()->motionCostHeuristic(a.get(), b.get()).value();
    EXPECT_GE(h, bound);
    tighter += h > 1.01 * bound ? 1 : 0;
    reversedSmaller += backward < forward ? 1 : 0;
    const double toGo =
        objective.costToGo(a.get(), minSetup.problemDefinition()->getGoal().get()).value();
    EXPECT_EQ(toGo, std::min(steering.solve(x, to).cost, steering.solve(to, x).cost));
  }
  // Not vacuous: both directions are the smaller one for many pairs, and the position bound
  // is beaten by more than 1% almost everywhere.
  EXPECT_GT(reversedSmaller, pairs / 10);
  EXPECT_LT(reversedSmaller, pairs - pairs / 10);
  EXPECT_GT(tighter, pairs * 9 / 10);
}

// The quadrotor of empty_lq (10D), with the given options.
KinodynamicSetup quadrotorSetup(const AdapterOptions& options) {
  return KinodynamicSetup(
      loadProblem(testing::sourcePath("environments/worlds/empty_lq.problem.json")), options);
}

TEST(SamplingDistribution, MixtureKeepsFullSupportAndDrawsMostlyNearRest) {
  AdapterOptions options;
  options.sampler.distribution = SamplingDistribution{0.1, 0.2};
  options.sampler.seed = 5;
  const auto setup = quadrotorSetup(options);
  const auto& si = setup.spaceInformation();
  const auto* space = dynamic_cast<const KinodynamicStateSpace*>(si->getStateSpace().get());
  ASSERT_NE(space, nullptr);
  const auto& system = setup.model()->problem().system;
  const auto sampler = si->allocStateSampler();
  ompl::base::ScopedState<> state(si->getStateSpace());
  const int n = 20000;
  int nearRest = 0;
  double weights = 0.0;
  double meanX = 0.0;
  for (int k = 0; k < n; ++k) {
    sampler->sampleUniform(state.get());
    const Eigen::VectorXd x = valuesOf(state.get(), 10);
    ASSERT_TRUE(si->satisfiesBounds(state.get()));
    bool inside = true;
    for (int i = 3; i < 10; ++i) {
      inside = inside && x(i) >= 0.2 * system.lower(i) && x(i) <= 0.2 * system.upper(i);
    }
    nearRest += inside ? 1 : 0;
    weights += space->uniformWeight(x.data());
    meanX += x(0) / n;
  }
  // 0.9 + 0.1 * 0.2^7 of the draws are near rest; the others cover the whole box.
  EXPECT_NEAR(nearRest / static_cast<double>(n), 0.9, 0.01);
  // Importance weights have mean 1 under the mixture (they turn counts into uniform measure).
  EXPECT_NEAR(weights / n, 1.0, 0.1);
  EXPECT_NEAR(meanX, 0.5 * (system.lower(0) + system.upper(0)), 0.1);
}

TEST(SamplingDistribution, DefaultIsTheMixtureForTheQuadrotorOnlyAndIsReported) {
  const auto quadrotor = quadrotorSetup({});
  ASSERT_TRUE(quadrotor.options().sampler.distribution);
  EXPECT_EQ(quadrotor.options().sampler.distribution->fullShare, 0.1);
  EXPECT_EQ(quadrotor.options().sampler.distribution->restFraction, 0.2);
  SamplerFixture di;
  ASSERT_TRUE(di.setup.options().sampler.distribution);
  EXPECT_TRUE(di.setup.options().sampler.distribution->uniform());
}

TEST(SamplingDistribution, PlainUniformHasUnitWeights) {
  const auto setup = quadrotorSetup(uniformSampling());
  const auto* space =
      dynamic_cast<const KinodynamicStateSpace*>(setup.spaceInformation()->getStateSpace().get());
  const Eigen::VectorXd x = setup.model()->problem().system.upper;
  EXPECT_DOUBLE_EQ(space->uniformWeight(x.data()), 1.0);
}

TEST(SamplingDistribution, OutOfRangeValuesAreInputErrorsNamingThem) {
  for (const auto& [distribution, field] :
       {std::pair<SamplingDistribution, std::string>{{0.0, 0.2}, "full_share"},
        {{1.5, 0.2}, "full_share"},
        {{0.1, 0.0}, "rest_fraction"},
        {{0.1, 2.0}, "rest_fraction"}}) {
    try {
      distribution.validate();
      FAIL() << field << ": no error";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  }
  EXPECT_NO_THROW((SamplingDistribution{1.0, 1.0}.validate()));
}

TEST(StateSpace, WeightedDistanceIsAMetricAndMeasureUsesItsUnits) {
  AdapterOptions options;
  options.distanceWeight = 0.25;
  const auto setup = quadrotorSetup(options);
  const auto& si = setup.spaceInformation();
  const auto& system = setup.model()->problem().system;
  ompl::RNG rng(3);
  const auto draw = [&] {
    Eigen::VectorXd x(10);
    for (int i = 0; i < 10; ++i) x(i) = rng.uniformReal(system.lower(i), system.upper(i));
    return x;
  };
  for (int k = 0; k < 500; ++k) {
    const Eigen::VectorXd a = draw();
    const Eigen::VectorXd b = draw();
    const Eigen::VectorXd c = draw();
    Eigen::VectorXd scaled = b - a;
    scaled.tail(7) *= 0.25;
    const auto sa = stateOf(setup, a);
    const auto sb = stateOf(setup, b);
    const auto sc = stateOf(setup, c);
    EXPECT_NEAR(si->distance(sa.get(), sb.get()), scaled.norm(), 1e-12);
    EXPECT_DOUBLE_EQ(si->distance(sa.get(), sb.get()), si->distance(sb.get(), sa.get()));
    EXPECT_LE(si->distance(sa.get(), sc.get()),
              si->distance(sa.get(), sb.get()) + si->distance(sb.get(), sc.get()) + 1e-12);
  }
  Eigen::VectorXd widths = system.upper - system.lower;
  widths.tail(7) *= 0.25;
  EXPECT_NEAR(si->getSpaceMeasure(), widths.prod(), 1e-9 * widths.prod());
  EXPECT_NEAR(si->getMaximumExtent(), widths.norm(), 1e-12);
  EXPECT_TRUE(si->getStateSpace()->isMetricSpace());
}

TEST(StateSpace, NonPositiveDistanceWeightIsAnInputError) {
  AdapterOptions options;
  options.distanceWeight = 0.0;
  EXPECT_THROW(quadrotorSetup(options), InputError);
}

}  // namespace
}  // namespace btit::algorithms::kinodynamic
