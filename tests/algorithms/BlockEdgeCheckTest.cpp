// The motion validator's block check (TrajectoryMotionValidator::checkTrajectory) against the
// same check one state at a time: whole seeded plans make the same decisions; on edges of the
// paper's labs, short and long, valid and invalid, whole and in nested rank ranges, with and
// without state bounds, for several numbers of states per edge, the first invalid rank and every
// counter (states checked, motions, collision checks) are the same; and the recorded edges of real
// runs keep their answers.
#include <gtest/gtest.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/PlanningRun.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "experiments/bench/EdgeRecords.h"
#include "tests/algorithms/TestSupport.h"

namespace btit::algorithms::kinodynamic {
namespace {

struct Counts {
  std::uint64_t states = 0;
  std::uint64_t motions = 0;
  std::uint64_t collisions = 0;
};

Counts countsOf(const KinodynamicSetup& setup) {
  return {setup.motionValidator()->stateChecks(), setup.motionValidator()->motionChecks(),
          setup.collisionChecker()->checks()};
}

// How many edges of each kind a run of compareOnRandomEdges saw.
struct Seen {
  int valid = 0;
  int invalidEarly = 0;  // first invalid rank below 8: decided one by one or in the first block
  int invalidLate = 0;   // first invalid rank 8 or later: decided after the bounds proofs
};

// Valid states (validSample below) and edges between them:
// half short (x1 = x0 moved by a random share of at most shortScale of each coordinate's
// range, clamped to the bounds), the rest between independent samples. Each edge is checked both
// ways over [0, N) and over three nested ranges; answers and counter increments must be equal.
Seen compareOnRandomEdges(const KinodynamicSetup& setup, int edges, std::uint64_t seed,
                          double shortScale = 0.15) {
  const auto& validator = *setup.motionValidator();
  const auto& steering = setup.model()->steering();
  const int n = setup.model()->stateDimension();
  const int statesPerEdge = validator.statesPerEdge();
  const std::vector<int>& order = validator.checkOrder();
  const auto& system = setup.model()->problem().system;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Positions uniform in their bounds, the other coordinates in the middle fifth of theirs
  // (nearer rest: more of the quadrotor's edges stay inside the state bounds), kept when valid.
  const int positions = setup.model()->positionDimension();
  const auto validSample = [&] {
    std::vector<double> x(n);
    do {
      for (int i = 0; i < n; ++i) {
        const double share = i < positions ? unit(rng) : 0.4 + 0.2 * unit(rng);
        x[i] = system.lower(i) + share * (system.upper(i) - system.lower(i));
      }
    } while (!setup.validityChecker()->isValid(x.data()));
    return x;
  };
  Seen seen;
  for (int edge = 0; edge < edges; ++edge) {
    const std::vector<double> x0 = validSample();
    std::vector<double> x1 = validSample();
    if (edge % 2 == 0) {
      const double scale = shortScale * unit(rng);
      for (int i = 0; i < n; ++i) {
        x1[i] =
            std::clamp(x0[i] + (2 * unit(rng) - 1) * scale * (system.upper(i) - system.lower(i)),
                       system.lower(i), system.upper(i));
      }
    }
    const auto result = steering.solve(x0.data(), x1.data());
    const auto check = [&](bool block, int begin, int end) {
      return block ? validator.checkTrajectory(x0.data(), x1.data(), result, begin, end, order)
                   : validator.checkTrajectoryOneByOne(x0.data(), x1.data(), result, begin, end,
                                                       order);
    };
    const Counts before = countsOf(setup);
    const int oneByOne = check(false, 0, statesPerEdge);
    const Counts middle = countsOf(setup);
    const int block = check(true, 0, statesPerEdge);
    const Counts after = countsOf(setup);
    EXPECT_EQ(block, oneByOne) << "edge " << edge;
    EXPECT_EQ(after.states - middle.states, middle.states - before.states) << "edge " << edge;
    EXPECT_EQ(after.motions - middle.motions, middle.motions - before.motions) << "edge " << edge;
    EXPECT_EQ(after.collisions - middle.collisions, middle.collisions - before.collisions)
        << "edge " << edge;
    if (oneByOne == statesPerEdge) {
      ++seen.valid;
    } else {
      ++(oneByOne < 8 ? seen.invalidEarly : seen.invalidLate);
    }
    // Nested ranges [0, a), [a, b), [b, N), as EIT*'s sparse checks make them.
    const int a = static_cast<int>(unit(rng) * statesPerEdge);
    const int b = a + static_cast<int>(unit(rng) * (statesPerEdge - a));
    for (const auto& [from, to] : {std::pair{0, a}, std::pair{a, b}, std::pair{b, statesPerEdge}}) {
      const Counts c0 = countsOf(setup);
      const int expected = check(false, from, to);
      const Counts c1 = countsOf(setup);
      EXPECT_EQ(check(true, from, to), expected)
          << "edge " << edge << " ranks " << from << ".." << to;
      const Counts c2 = countsOf(setup);
      EXPECT_EQ(c2.states - c1.states, c1.states - c0.states);
      EXPECT_EQ(c2.motions - c1.motions, c1.motions - c0.motions);
      EXPECT_EQ(c2.collisions - c1.collisions, c1.collisions - c0.collisions);
    }
  }
  return seen;
}

KinodynamicSetup labSetup(const std::string& lab, int statesPerEdge, bool checkStateBounds) {
  AdapterOptions options;
  options.statesPerEdge = statesPerEdge;
  options.checkStateBounds = checkStateBounds;
  return KinodynamicSetup(
      loadProblem(testing::sourcePath("environments/worlds/" + lab + ".problem.json")), options);
}

TEST(BlockEdgeCheck, EqualsOneByOneOnTheDiLab) {
  const Seen seen = compareOnRandomEdges(labSetup("lab_dir", 200, true), 1500, 51);
  // Not vacuous: every stage of the block check decides some edges.
  EXPECT_GT(seen.valid, 300);
  EXPECT_GT(seen.invalidEarly, 500);
  EXPECT_GT(seen.invalidLate, 10);
}

TEST(BlockEdgeCheck, EqualsOneByOneOnTheQuadrotorLab) {
  const Seen seen = compareOnRandomEdges(labSetup("lab_lq", 200, true), 600, 52, 0.05);
  EXPECT_GT(seen.valid, 100);
  EXPECT_GT(seen.invalidEarly, 100);
  EXPECT_GT(seen.invalidLate, 2);
}

TEST(BlockEdgeCheck, EqualsOneByOneWithoutStateBounds) {
  const Seen dir = compareOnRandomEdges(labSetup("lab_dir", 200, false), 400, 53);
  const Seen lq = compareOnRandomEdges(labSetup("lab_lq", 200, false), 200, 54);
  EXPECT_GT(dir.valid, 50);
  EXPECT_GT(lq.valid, 50);
  EXPECT_GT(dir.invalidLate + lq.invalidLate, 10);
}

TEST(BlockEdgeCheck, EqualsOneByOneForOtherStatesPerEdge) {
  for (int statesPerEdge : {1, 2, 7, 33, 1000}) {
    const Seen seen = compareOnRandomEdges(labSetup("lab_dir", statesPerEdge, true), 150, 55);
    EXPECT_GT(seen.valid, 5) << statesPerEdge;
  }
}

// The recorded edges of real runs (experiments/bench/data, the edge-check benchmarks' input)
// keep the answers checked one state at a time when they were recorded.
TEST(BlockEdgeCheck, RecordedEdgesKeepTheirAnswers) {
  for (const char* lab : {"lab_dir", "lab_lq"}) {
    const auto records = bench::loadEdgeRecords(
        testing::sourcePath(std::string("experiments/bench/data/") + lab + ".edges.json"));
    const KinodynamicSetup setup = labSetup(lab, records.statesPerEdge, /*checkStateBounds=*/true);
    const auto& validator = *setup.motionValidator();
    int valid = 0;
    for (std::size_t e = 0; e < records.size(); ++e) {
      const auto result = setup.model()->steering().solve(records.from(e), records.to(e));
      const int rank = validator.checkTrajectory(records.from(e), records.to(e), result, 0,
                                                 records.statesPerEdge, validator.checkOrder());
      ASSERT_EQ(rank, records.firstInvalid[e]) << lab << " edge " << e;
      valid += rank == records.statesPerEdge;
    }
    EXPECT_GT(valid, 10) << lab;
    EXPECT_GT(static_cast<int>(records.size()) - valid, 500) << lab;
  }
}

// Whole seeded plans: BTIT* and EIT* (their samples drawn from the sampler's own seed, so two
// runs in one process are the same run) plan on both labs with block checks and again one
// state at a time, to the same budget of motion checks (or of steering solves, should a
// converged run stop checking motions). The decisions must be the same: the
// same solution states bit for bit, the same improvements at the same motion checks, the same
// counts of motions, states, collision checks and steering solves.
TEST(BlockEdgeCheck, SeededPlansAreThoseOfTheOneByOneCheck) {
  struct Case {
    const char* lab;
    std::uint64_t motionBudget;
    std::uint32_t seed;
  };
  int solved = 0;
  int improvements = 0;
  for (const Case& c : {Case{"lab_dir", 12000, 11}, Case{"lab_lq", 12000, 1}}) {
    for (const char* name : {"btitstar", "eitstar"}) {
      const Problem problem = loadProblem(
          testing::sourcePath(std::string("environments/worlds/") + c.lab + ".problem.json"));
      RunOutcome outcomes[2];
      for (const bool block : {true, false}) {
        AdapterOptions options;
        options.heuristic = findPlanner(name).heuristic;
        options.sampler.seed = c.seed;
        options.blockEdgeChecks = block;
        KinodynamicSetup setup(problem, options);
        const auto planner = makePlanner(name, setup.spaceInformation(), {});
        const auto validator = setup.motionValidator();
        const auto model = setup.model();
        const ompl::base::PlannerTerminationCondition limit([&] {
          return validator->motionChecks() >= c.motionBudget ||
                 model->steeringSolves() >= 100 * c.motionBudget;
        });
        outcomes[block ? 0 : 1] = runPlanner(setup, planner, limit);
      }
      const RunOutcome& b = outcomes[0];
      const RunOutcome& o = outcomes[1];
      const std::string what = std::string(name) + " on " + c.lab;
      EXPECT_EQ(b.solved, o.solved) << what;
      EXPECT_EQ(b.motionChecks, o.motionChecks) << what;
      EXPECT_EQ(b.stateChecks, o.stateChecks) << what;
      EXPECT_EQ(b.collisionChecks, o.collisionChecks) << what;
      EXPECT_EQ(b.steeringSolves, o.steeringSolves) << what;
      ASSERT_EQ(b.improvements.size(), o.improvements.size()) << what;
      for (std::size_t i = 0; i < b.improvements.size(); ++i) {
        EXPECT_EQ(b.improvements[i].cost, o.improvements[i].cost) << what << " improvement " << i;
        EXPECT_EQ(b.improvements[i].motionChecks, o.improvements[i].motionChecks)
            << what << " improvement " << i;
      }
      ASSERT_EQ(b.waypoints.size(), o.waypoints.size()) << what;
      for (std::size_t i = 0; i < b.waypoints.size(); ++i) {
        EXPECT_TRUE(b.waypoints[i] == o.waypoints[i]) << what << " waypoint " << i;
      }
      std::cout << what << ": solved " << b.solved << ", " << b.improvements.size()
                << " improvements, " << b.motionChecks << " motion checks\n";
      solved += b.solved;
      improvements += static_cast<int>(b.improvements.size());
    }
  }
  // Not vacuous: on lab_dir both planners find and improve solutions (on lab_lq neither finds
  // one within the budget: there the counters of 12000 motion checks are what is compared).
  EXPECT_GE(solved, 2);
  EXPECT_GE(improvements, 10);
}

}  // namespace
}  // namespace btit::algorithms::kinodynamic
