// BTIT* and EIT* as plain OMPL planners on geometric problems (no btit adapter): on fixed sample
// sets of R^2 and R^8 with the path length and a user's asymmetric objective their costs equal
// Dijkstra on the same graph; they honour the space's validity-checking resolution and a
// user's motion validator; they plan on SE(2); they declare parameters, report progress,
// honour the termination condition, report approximate solutions only when asked; and a
// problem they cannot handle ends in an OMPL error and a status, never a crash.
#include <gtest/gtest.h>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/MaximizeMinClearanceObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/planners/BTITstar.h"
#include "algorithms/planners/EITstar.h"
#include "algorithms/planners/MotionChecks.h"
#include "tests/planners/PlannerTestSupport.h"

namespace btit::planners {
namespace {

namespace ob = ompl::base;
using RealState = ob::RealVectorStateSpace::StateType;

const ob::PlannerTerminationCondition kNever([] { return false; });

// Uniform samples in the bounds from a generator of its own, so a sample set is fixed by the
// seed whatever ran before in this process.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed)
      : ob::StateSampler(space), random_(seed) {}
  void sampleUniform(ob::State* state) override {
    const auto& bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
    double* x = state->as<RealState>()->values;
    for (std::size_t i = 0; i < bounds.low.size(); ++i) {
      x[i] = random_.uniformReal(bounds.low[i], bounds.high[i]);
    }
  }
  void sampleUniformNear(ob::State*, const ob::State*, double) override {}
  void sampleGaussian(ob::State*, const ob::State*, double) override {}

 private:
  ompl::RNG random_;
};

// R^n whose default sampler (the one OMPL's informed samplers draw from) is seeded.
class SeededSpace : public ob::RealVectorStateSpace {
 public:
  SeededSpace(unsigned int dimension, std::uint32_t seed)
      : ob::RealVectorStateSpace(dimension), seed_(seed) {}
  ob::StateSamplerPtr allocDefaultStateSampler() const override {
    return std::make_shared<SeededSampler>(this, seed_ + 7919u * allocated_++);
  }

 private:
  std::uint32_t seed_;
  mutable std::uint32_t allocated_ = 0;
};

// A user's asymmetric objective: length plus a toll for climbing along coordinate 1,
// c(a, b) = |b - a| + toll max(0, b_1 - a_1); the length is an admissible, consistent
// heuristic of it in both directions.
class ClimbObjective : public ob::OptimizationObjective {
 public:
  ClimbObjective(const ob::SpaceInformationPtr& si, double toll)
      : ob::OptimizationObjective(si), toll_(toll) {
    description_ = "climb toll";
    setCostToGoHeuristic(ob::goalRegionCostToGo);
  }
  bool isSymmetric() const override { return false; }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    const double climb = b->as<RealState>()->values[1] - a->as<RealState>()->values[1];
    return ob::Cost(si_->distance(a, b) + toll_ * std::max(0.0, climb));
  }
  ob::Cost motionCostHeuristic(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(si_->distance(a, b));
  }

 private:
  double toll_;
};

// The unit cube [0, 1]^n with a box [0.35, 0.65]^n in its middle (in the first two
// coordinates only, so that it blocks the diagonal in every dimension), start near the
// origin and goal near the opposite corner.
struct Problem {
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
};

bool outsideBox(const ob::State* state) {
  const double* x = state->as<RealState>()->values;
  return !(x[0] > 0.35 && x[0] < 0.65 && x[1] > 0.3 && x[1] < 0.7);
}

Problem boxProblem(unsigned int dimension, std::uint32_t seed, bool climb) {
  auto space = std::make_shared<SeededSpace>(dimension, seed);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(outsideBox);
  si->setStateValidityCheckingResolution(0.01);
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  for (unsigned int i = 0; i < dimension; ++i) {
    start[i] = 0.1;
    goal[i] = 0.9;
  }
  pdef->setStartAndGoalStates(start, goal);
  if (climb) {
    pdef->setOptimizationObjective(std::make_shared<ClimbObjective>(si, 2.0));
  } else {
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  }
  return {si, pdef};
}

template <typename Planner>
std::shared_ptr<Planner> plannerFor(const Problem& problem,
                                    const std::map<std::string, std::string>& params) {
  auto planner = std::make_shared<Planner>(problem.si);
  for (const auto& [name, value] : params) {
    EXPECT_TRUE(planner->params().setParam(name, value)) << name << "=" << value;
  }
  planner->setProblemDefinition(problem.pdef);
  planner->setup();
  return planner;
}

// The tests that run both planners loop over which: BTIT* (0) and EIT* (1), not yet set up.
ob::PlannerPtr plannerOf(int which, const ob::SpaceInformationPtr& si) {
  if (which == 0) return std::make_shared<BTITstar>(si);
  return std::make_shared<EITstar>(si);
}

// plannerFor of BTIT* (which = 0) or EIT* (1): params set, problem set, set up.
ob::PlannerPtr plannerFor(int which, const Problem& problem,
                          const std::map<std::string, std::string>& params) {
  if (which == 0) return plannerFor<BTITstar>(problem, params);
  return plannerFor<EITstar>(problem, params);
}

// A problem on si (configured and set up by the caller) from start to goal (coordinates of
// the space's states, as ScopedState's operator[] numbers them), minimising path length.
Problem lengthProblem(const ob::SpaceInformationPtr& si, const std::vector<double>& startAt,
                      const std::vector<double>& goalAt) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  for (std::size_t i = 0; i < startAt.size(); ++i) start[i] = startAt[i];
  for (std::size_t i = 0; i < goalAt.size(); ++i) goal[i] = goalAt[i];
  pdef->setStartAndGoalStates(start, goal);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  return {si, pdef};
}

// Dijkstra on a planner's graph: its states, r-disc by si->distance within its last radius plus
// the root pair, arcs priced by the objective and checked by si->checkMotion; from -> to.
template <typename Planner>
double oracle(const Planner& planner, const Problem& problem, std::size_t from, std::size_t to,
              const std::function<bool(std::size_t)>& root) {
  const auto state = [&](std::size_t i) { return planner.vertexState(i); };
  const auto& objective = problem.pdef->getOptimizationObjective();
  return testing::plannerDijkstra(
             planner, root, problem.si, from, to,
             [&](std::size_t v, std::size_t y) {
               return objective->motionCost(state(v), state(y)).value();
             },
             [&](std::size_t v, std::size_t y) {
               return problem.si->checkMotion(state(v), state(y));
             })
      .cost;
}

struct OracleCase {
  unsigned int dimension;
  unsigned int samples;
  std::uint32_t seed;
  bool climb;
};

void PrintTo(const OracleCase& c, std::ostream* out) {
  *out << "R^" << c.dimension << (c.climb ? " climb toll" : " path length") << ", " << c.samples
       << " samples, seed " << c.seed;
}

class GeometricOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(GeometricOracle, BTITstarOnAFixedSampleSetEqualsDijkstraOnTheSameGraph) {
  const OracleCase& param = GetParam();
  const std::vector<std::string> soundPolicies = btitstar::soundTerminationPolicyNames();
  ASSERT_FALSE(soundPolicies.empty());
  for (const std::string& policy : soundPolicies) {
    SCOPED_TRACE(policy);
    const Problem problem = boxProblem(param.dimension, param.seed, param.climb);
    const auto planner =
        plannerFor<BTITstar>(problem, {{"termination", policy},
                                       {"samples_per_batch", std::to_string(param.samples)},
                                       {"max_batches", "1"}});
    ASSERT_TRUE(planner->isSetup());
    EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
    const auto root = [](std::size_t i) { return i < 2; };
    const double best = oracle(*planner, problem, 0, 1, root);
    // Not vacuous: the direct edge is blocked, the graph connects start and goal, and (climb)
    // the reverse trip costs something else, so direction matters.
    ASSERT_FALSE(problem.si->checkMotion(planner->vertexState(0), planner->vertexState(1)));
    ASSERT_TRUE(std::isfinite(best));
    if (param.climb) {
      EXPECT_GT(std::abs(oracle(*planner, problem, 1, 0, root) - best), 1e-3);
    }
    EXPECT_NEAR(planner->bestCost(), best, 1e-9 * best);
    const auto path = problem.pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    EXPECT_TRUE(path->check());
    EXPECT_NEAR(path->cost(problem.pdef->getOptimizationObjective()).value(), best, 1e-9 * best);
    std::printf("btitstar %s R^%u: %zu vertices, r = %.3f, oracle %.6f\n", policy.c_str(),
                param.dimension, planner->vertexCount(), planner->lastRadius(), best);
  }
}

TEST_P(GeometricOracle, EITstarOnAFixedSampleSetEqualsDijkstraOnTheSameGraph) {
  const OracleCase& param = GetParam();
  const Problem problem = boxProblem(param.dimension, param.seed, param.climb);
  const auto planner = plannerFor<EITstar>(problem, {{"batch_size", std::to_string(param.samples)},
                                                     {"max_batches", "1"},
                                                     {"use_k_nearest", "0"},
                                                     {"use_graph_pruning", "0"}});
  ASSERT_TRUE(planner->isSetup());
  EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
  const auto root = [&](std::size_t i) { return planner->isStart(i) || planner->isGoal(i); };
  const std::size_t start = 0, goal = 1;
  ASSERT_TRUE(planner->isStart(start) && planner->isGoal(goal));
  const double best = oracle(*planner, problem, start, goal, root);
  ASSERT_FALSE(problem.si->checkMotion(planner->vertexState(start), planner->vertexState(goal)));
  ASSERT_TRUE(std::isfinite(best));
  if (param.climb) {
    EXPECT_GT(std::abs(oracle(*planner, problem, goal, start, root) - best), 1e-3);
  }
  EXPECT_EQ(planner->batches(), 1u);
  EXPECT_NEAR(planner->bestCost(), best, 1e-9 * best);
  const auto path = problem.pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
  EXPECT_TRUE(path->check());
  EXPECT_NEAR(path->cost(problem.pdef->getOptimizationObjective()).value(), best, 1e-9 * best);
  std::printf("eitstar R^%u: %zu vertices, r = %.3f, oracle %.6f\n", param.dimension,
              planner->vertexCount(), planner->lastRadius(), best);
}

INSTANTIATE_TEST_SUITE_P(PathLengthAndClimbToll, GeometricOracle,
                         ::testing::Values(OracleCase{2, 200, 1, false},
                                           OracleCase{2, 200, 2, true},
                                           OracleCase{8, 150, 3, false},
                                           OracleCase{8, 150, 4, true}));

// R^2 with a thin wall x in [0.52, 0.53] across the square and start (0.1, 0.5), goal
// (0.9, 0.5); resolution r.
Problem thinWall(double resolution) {
  auto space = std::make_shared<SeededSpace>(2, 11);
  space->setBounds(0.0, 1.0);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) {
    const double* x = s->as<RealState>()->values;
    return !(x[0] >= 0.52 && x[0] <= 0.53 && x[1] > 0.1);
  });
  si->setStateValidityCheckingResolution(resolution);
  si->setup();
  return lengthProblem(si, {0.1, 0.5}, {0.9, 0.5});
}

TEST(GeometricResolution, EdgeChecksAreTheStatesOfOmplsDiscreteMotionValidator) {
  for (const double resolution : {0.05, 0.01, 0.002}) {
    const Problem problem = thinWall(resolution);
    MotionChecks checks(problem.si, 200);
    EXPECT_EQ(checks.statesPerEdge(), 0);
    auto sampler = problem.si->allocStateSampler();
    ob::State* a = problem.si->allocState();
    ob::State* b = problem.si->allocState();
    int invalid = 0, valid = 0;
    std::uint64_t expected = 0;
    for (int i = 0; i < 400; ++i) {
      sampler->sampleUniform(a);
      sampler->sampleUniform(b);
      const int n = checks.statesPerEdge(a, b);
      EXPECT_EQ(n, std::max(1u, problem.si->getStateSpace()->validSegmentCount(a, b)));
      const std::uint64_t before = checks.stateChecks();
      const bool accepted = checks.check(a, b, 0, n) == n;
      EXPECT_EQ(accepted, problem.si->checkMotion(a, b)) << "resolution " << resolution;
      if (accepted) expected += static_cast<std::uint64_t>(n);
      if (accepted) {
        EXPECT_EQ(checks.stateChecks() - before, static_cast<std::uint64_t>(n));
      }
      (accepted ? valid : invalid) += 1;
    }
    EXPECT_GT(valid, 0);
    EXPECT_GT(invalid, 0);
    EXPECT_GE(checks.stateChecks(), expected);
    problem.si->freeState(a);
    problem.si->freeState(b);
  }
}

TEST(GeometricResolution, PlannersCrossAThinWallExactlyWhenTheResolutionLetsOmplDoIt) {
  // At resolution 0.05 the direct edge's 12 states straddle the wall, so OMPL's own
  // checkMotion accepts it; at 0.002 it does not. With a fixed 200 states per edge (spacing
  // 0.004 < 0.01) the planners would refuse the direct edge at both resolutions.
  for (const double resolution : {0.05, 0.002}) {
    SCOPED_TRACE(resolution);
    for (int which = 0; which < 2; ++which) {
      const Problem problem = thinWall(resolution);
      const ob::State* start = problem.pdef->getStartState(0);
      const ob::State* goal = problem.pdef->getGoal()->as<ob::GoalState>()->getState();
      const bool directValid = problem.si->checkMotion(start, goal);
      EXPECT_EQ(directValid, resolution > 0.01);
      const ob::PlannerPtr planner = plannerFor(which, problem, {{"max_batches", "6"}});
      EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION) << planner->getName();
      const auto path = problem.pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
      EXPECT_TRUE(path->check()) << planner->getName();
      const double length = path->length();
      if (directValid) {
        EXPECT_NEAR(length, 0.8, 1e-9) << planner->getName();
      } else {
        EXPECT_GT(length, 0.9) << planner->getName();  // around the wall's end at y = 0.1
      }
    }
  }
}

// A user's motion validator: a motion may not cross the line x = 0.5 outside the gap
// 0.4 < y < 0.6 (exact segment test; every state is valid).
class GapLineValidator : public ob::MotionValidator {
 public:
  explicit GapLineValidator(const ob::SpaceInformationPtr& si) : ob::MotionValidator(si) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const double* p = a->as<RealState>()->values;
    const double* q = b->as<RealState>()->values;
    if ((p[0] - 0.5) * (q[0] - 0.5) > 0.0 || p[0] == q[0]) return true;
    const double y = p[1] + (q[1] - p[1]) * (0.5 - p[0]) / (q[0] - p[0]);
    return y > 0.4 && y < 0.6;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>&) const override {
    return checkMotion(a, b);
  }
};

TEST(GeometricResolution, AUsersMotionValidatorHasTheLastWord) {
  for (int which = 0; which < 2; ++which) {
    auto space = std::make_shared<SeededSpace>(2, 5);
    space->setBounds(0.0, 1.0);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State*) { return true; });
    si->setMotionValidator(std::make_shared<GapLineValidator>(si));
    si->setup();
    const Problem problem = lengthProblem(si, {0.1, 0.1}, {0.9, 0.1});
    const auto& pdef = problem.pdef;
    const ob::PlannerPtr planner = plannerFor(which, problem, {{"max_batches", "6"}});
    EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION) << planner->getName();
    const auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    for (std::size_t i = 1; i < path->getStateCount(); ++i) {
      EXPECT_TRUE(si->checkMotion(path->getState(i - 1), path->getState(i))) << planner->getName();
    }
    // Through the gap: at least 2 x hypot(0.4, 0.3) = 1.0.
    EXPECT_GT(path->length(), 1.0 - 1e-9) << planner->getName();
  }
}

TEST(GeometricSE2, BothPlannersFindValidPathsWhoseCostIsTheirLength) {
  for (int which = 0; which < 2; ++which) {
    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State* s) {
      const auto* x = s->as<ob::SE2StateSpace::StateType>();
      return !(x->getX() > 0.4 && x->getX() < 0.6 && x->getY() < 0.7);
    });
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
    start->setXY(0.1, 0.1);
    start->setYaw(0.0);
    goal->setXY(0.9, 0.1);
    goal->setYaw(3.0);
    pdef->setStartAndGoalStates(start, goal);
    const auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    pdef->setOptimizationObjective(objective);
    const ob::PlannerPtr planner = plannerOf(which, si);
    planner->params().setParam("max_batches", "10");
    planner->setProblemDefinition(pdef);
    planner->setup();
    ASSERT_TRUE(planner->isSetup()) << planner->getName();
    EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION) << planner->getName();
    const auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    EXPECT_TRUE(path->check()) << planner->getName();
    EXPECT_TRUE(si->equalStates(path->getState(path->getStateCount() - 1), goal.get()));
    EXPECT_NEAR(path->cost(objective).value(), path->length(), 1e-9);
    EXPECT_NEAR(pdef->getSolutionPath()->cost(objective).value(),
                std::stod(planner->getPlannerProgressProperties().at("best cost DOUBLE")()), 1e-4);
    EXPECT_GT(path->length(), 1.0);  // over the wall's top at y = 0.7
  }
}

TEST(GeometricOmplPlanner, ParametersProgressTerminationAndApproximateSolutions) {
  for (int which = 0; which < 2; ++which) {
    // The goal inside a closed box: no path, so only the condition ends solve().
    auto space = std::make_shared<SeededSpace>(2, 9);
    space->setBounds(0.0, 1.0);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State* s) {
      const double* x = s->as<RealState>()->values;
      const bool inWalls = std::max(std::abs(x[0] - 0.8), std::abs(x[1] - 0.8)) < 0.15 &&
                           std::max(std::abs(x[0] - 0.8), std::abs(x[1] - 0.8)) > 0.1;
      return !inWalls;
    });
    si->setup();
    const auto pdef = lengthProblem(si, {0.1, 0.1}, {0.8, 0.8}).pdef;
    ob::PlannerPtr planner;
    if (which == 0) {
      planner = std::make_shared<BTITstar>(si);
      for (const char* name : {"termination", "heuristic_update", "sampling", "connection",
                               "samples_per_batch", "rewire_factor", "prune", "max_batches"}) {
        EXPECT_TRUE(planner->params().hasParam(name)) << name;
      }
    } else {
      planner = std::make_shared<EITstar>(si);
      for (const char* name : {"batch_size", "rewire_factor", "use_k_nearest", "use_graph_pruning",
                               "find_approximate_solutions", "set_max_num_goals", "max_batches"}) {
        EXPECT_TRUE(planner->params().hasParam(name)) << name;
      }
      EXPECT_EQ(planner->params().getParams().at("find_approximate_solutions")->getValue(), "0");
    }
    planner->setProblemDefinition(pdef);
    planner->setup();
    // A condition that fires at its 2000th evaluation: solve returns soon after.
    int evaluations = 0, firedAt = -1;
    const ob::PlannerTerminationCondition counted([&] {
      ++evaluations;
      if (evaluations >= 2000 && firedAt < 0) firedAt = evaluations;
      return evaluations >= 2000;
    });
    EXPECT_EQ(planner->solve(counted), ob::PlannerStatus::TIMEOUT) << planner->getName();
    EXPECT_GT(firedAt, 0);
    EXPECT_LE(evaluations - firedAt, 10) << planner->getName();
    EXPECT_FALSE(pdef->hasSolution()) << planner->getName();  // no approximate one unasked
    for (const auto& [name, property] : planner->getPlannerProgressProperties()) {
      const std::string value = property();
      EXPECT_FALSE(value.empty()) << name;
      EXPECT_NO_THROW((void)std::stod(value)) << name << " = " << value;
    }
    EXPECT_GE(std::stod(planner->getPlannerProgressProperties().at("samples INTEGER")()), 1.0);
    if (which == 1) {
      // Asked for, EIT* reports the tree vertex nearest the goal.
      planner->params().setParam("find_approximate_solutions", "1");
      planner->params().setParam("max_batches", "2");
      planner->clear();
      EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::APPROXIMATE_SOLUTION);
      EXPECT_TRUE(pdef->hasApproximateSolution());
    }
  }
}

TEST(GeometricOmplPlanner, ASatisfiedObjectiveEndsSolveAsForOmplsPlanners) {
  for (int which = 0; which < 2; ++which) {
    const Problem problem = boxProblem(2, 21, false);
    problem.pdef->getOptimizationObjective()->setCostThreshold(ob::Cost(10.0));
    const ob::PlannerPtr planner = plannerFor(which, problem, {});
    // No batch limit, a condition that never fires: only the satisfied objective stops it.
    EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION) << planner->getName();
    EXPECT_TRUE(problem.pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>()->check());
  }
}

// Collects OMPL's messages of one level while alive.
class Messages : public ompl::msg::OutputHandler {
 public:
  Messages() : previous_(ompl::msg::getOutputHandler()) { ompl::msg::useOutputHandler(this); }
  ~Messages() override { ompl::msg::useOutputHandler(previous_); }
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    if (level >= ompl::msg::LOG_WARN) text_ += text + "\n";
  }
  const std::string& text() const { return text_; }

 private:
  ompl::msg::OutputHandler* previous_;
  std::string text_;
};

struct BadCase {
  std::string name;
  ob::PlannerStatus::StatusType status;  // what solve() returns
  std::string message;                   // a fragment of OMPL's error message
};

// Each bad problem, for BTIT* (which = 0) and EIT* (1).
void expectRefused(const std::function<Problem()>& make, int which, const BadCase& expected) {
  SCOPED_TRACE(expected.name + (which == 0 ? " (btitstar)" : " (eitstar)"));
  const Problem problem = make();
  const ob::PlannerPtr planner = plannerOf(which, problem.si);
  planner->setProblemDefinition(problem.pdef);
  Messages messages;
  planner->setup();
  const ob::PlannerStatus status = planner->solve(kNever);
  EXPECT_EQ(status, expected.status) << status.asString();
  EXPECT_NE(messages.text().find(expected.message), std::string::npos) << messages.text();
  EXPECT_FALSE(problem.pdef->hasSolution());
}

Problem plainR2(const std::function<void(ob::RealVectorStateSpace&)>& bounds) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  bounds(*space);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  return lengthProblem(si, {0.1, 0.1}, {0.9, 0.9});
}

const auto kUnitBounds = [](ob::RealVectorStateSpace& space) { space.setBounds(0.0, 1.0); };

// A goal region OMPL cannot sample: only a distance.
class DiscGoal : public ob::GoalRegion {
 public:
  explicit DiscGoal(const ob::SpaceInformationPtr& si) : ob::GoalRegion(si) { setThreshold(0.05); }
  double distanceGoal(const ob::State* s) const override {
    const double* x = s->as<RealState>()->values;
    return std::hypot(x[0] - 0.9, x[1] - 0.9);
  }
};

TEST(GeometricBadInput, ProblemsThePlannersCannotHandleEndInAnOmplErrorAndAStatus) {
  for (int which = 0; which < 2; ++which) {
    expectRefused(
        [] {
          return plainR2([](ob::RealVectorStateSpace& space) {
            ob::RealVectorBounds flat(2);
            flat.setLow(0.0);
            flat.setHigh(0, 1.0);  // [0, 1] x [0, 0]
            space.setBounds(flat);
          });
        },
        which, {"bounds of zero measure", ob::PlannerStatus::ABORT, "measure 0"});
    expectRefused(
        [] {
          return plainR2([](ob::RealVectorStateSpace& space) {
            space.setBounds(-std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity());
          });
        },
        which, {"infinite bounds", ob::PlannerStatus::ABORT, "measure inf"});
    expectRefused(
        [] {
          Problem p = plainR2(kUnitBounds);
          p.pdef->setGoal(std::make_shared<DiscGoal>(p.si));
          return p;
        },
        which,
        {"a goal that cannot be sampled", ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE, "goal"});
    expectRefused(
        [] {
          Problem p = plainR2(kUnitBounds);
          p.pdef->setOptimizationObjective(
              std::make_shared<ob::MaximizeMinClearanceObjective>(p.si));
          return p;
        },
        which, {"a clearance objective", ob::PlannerStatus::ABORT, "not a sum of motion costs"});
    expectRefused(
        [] {
          // The path length's direct informed sampler supports R^n, SE(2), SE(3), not SO(2).
          auto space = std::make_shared<ob::SO2StateSpace>();
          auto si = std::make_shared<ob::SpaceInformation>(space);
          si->setStateValidityChecker([](const ob::State*) { return true; });
          si->setup();
          return lengthProblem(si, {0.0}, {2.0});
        },
        which, {"no informed sampler for SO(2)", ob::PlannerStatus::ABORT, "cannot sample"});
    expectRefused(
        [] {
          Problem p = plainR2(kUnitBounds);
          p.si->setStateValidityChecker([](const ob::State* s) {
            return s->as<RealState>()->values[0] > 0.2;  // the start (x = 0.1) is in collision
          });
          return p;
        },
        which, {"an invalid start", ob::PlannerStatus::INVALID_START, "start"});
  }
}

TEST(GeometricBadInput, ASpaceWithoutBoundsIsRefusedBySpaceInformationSetup) {
  // OMPL's own error path, before any planner: the planner's setup() sets si up, which throws.
  for (int which = 0; which < 2; ++which) {
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State*) { return true; });
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space), goal(space);
    start[0] = 0.0, start[1] = 0.0, goal[0] = 0.0, goal[1] = 0.0;
    pdef->setStartAndGoalStates(start, goal);
    const ob::PlannerPtr planner = plannerOf(which, si);
    planner->setProblemDefinition(pdef);
    try {
      planner->setup();
      ADD_FAILURE() << planner->getName() << ": set up without bounds";
    } catch (const ompl::Exception& error) {
      EXPECT_NE(std::string(error.what()).find("must be positive"), std::string::npos)
          << error.what();
    }
    EXPECT_FALSE(planner->isSetup());
  }
}

TEST(GeometricBadInput, NoObjectiveWarnsAndOptimisesPathLengthAsOmplsPlannersDo) {
  for (int which = 0; which < 2; ++which) {
    Problem problem = plainR2(kUnitBounds);
    problem.pdef->setOptimizationObjective(nullptr);
    const ob::PlannerPtr planner = plannerOf(which, problem.si);
    planner->params().setParam("max_batches", "1");
    planner->setProblemDefinition(problem.pdef);
    Messages messages;
    planner->setup();
    EXPECT_NE(messages.text().find("no optimization objective"), std::string::npos);
    EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_NEAR(problem.pdef->getSolutionPath()->length(), std::hypot(0.8, 0.8), 1e-9);
  }
}

TEST(GeometricBadInput, BTITstarWithUniformSamplingPlansWhereNoInformedSamplerExists) {
  auto space = std::make_shared<ob::SO2StateSpace>();
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) {
    return std::abs(s->as<ob::SO2StateSpace::StateType>()->value - 1.0) > 0.2;
  });
  si->setup();
  const auto pdef = lengthProblem(si, {0.0}, {2.0}).pdef;
  auto planner = std::make_shared<BTITstar>(si);
  planner->params().setParam("sampling", "uniform");
  planner->params().setParam("max_batches", "3");
  planner->setProblemDefinition(pdef);
  planner->setup();
  ASSERT_TRUE(planner->isSetup());
  EXPECT_EQ(planner->solve(kNever), ob::PlannerStatus::EXACT_SOLUTION);
  // The short way (through 1.0) is blocked: around the circle, 2 pi - 2.
  EXPECT_NEAR(pdef->getSolutionPath()->length(), 2 * M_PI - 2.0, 1e-9);
  EXPECT_TRUE(pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>()->check());
}

}  // namespace
}  // namespace btit::planners
