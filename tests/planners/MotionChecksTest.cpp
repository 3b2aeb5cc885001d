// Nested edge checks by rank: the adapter's fast path checks exactly the states of
// TrajectoryMotionValidator::checkMotion, nested levels check each state once, and the
// interpolate + isValid fallback agrees with the fast path.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/RandomNumbers.h>

#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/MotionChecks.h"
#include "tests/algorithms/TestSupport.h"

namespace btit::planners {
namespace {

namespace ob = ompl::base;
using algorithms::kinodynamic::AdapterOptions;
using algorithms::kinodynamic::KinodynamicSetup;

// Random pairs of valid lab_dir states, the second near the first (so that some edges are valid
// and some collide or leave the bounds).
std::vector<std::pair<ob::State*, ob::State*>> randomEdges(const ob::SpaceInformationPtr& si,
                                                           int count, std::uint32_t seed) {
  ompl::RNG rng(seed);
  auto sampler = si->allocStateSampler();
  std::vector<std::pair<ob::State*, ob::State*>> edges;
  while (static_cast<int>(edges.size()) < count) {
    ob::State* a = si->allocState();
    ob::State* b = si->allocState();
    sampler->sampleUniform(a);
    sampler->sampleUniformNear(b, a, 3.0);
    si->enforceBounds(b);
    if (si->isValid(a) && si->isValid(b)) {
      edges.push_back({a, b});
    } else {
      si->freeState(a);
      si->freeState(b);
    }
  }
  return edges;
}

class MotionChecksTest : public ::testing::Test {
 protected:
  MotionChecksTest()
      : problem_(algorithms::loadProblem(
            algorithms::testing::sourcePath("environments/worlds/lab_dir.problem.json"))),
        setup_(problem_, AdapterOptions{}) {}
  ~MotionChecksTest() override {
    for (auto& [a, b] : edges_) {
      setup_.spaceInformation()->freeState(a);
      setup_.spaceInformation()->freeState(b);
    }
  }
  algorithms::Problem problem_;
  KinodynamicSetup setup_;
  std::vector<std::pair<ob::State*, ob::State*>> edges_;
};

TEST_F(MotionChecksTest, AllRanksValidIsExactlyCheckMotionOnRandomEdges) {
  const auto& si = setup_.spaceInformation();
  edges_ = randomEdges(si, 400, 11);
  MotionChecks checks(si, setup_.options().statesPerEdge);
  ASSERT_TRUE(checks.usesTrajectoryValidator());
  const int n = checks.statesPerEdge();
  int valid = 0;
  for (const auto& [a, b] : edges_) {
    const bool whole = checks.check(a, b, 0, n) == n;
    EXPECT_EQ(whole, si->checkMotion(a, b));
    valid += whole ? 1 : 0;
  }
  // Both verdicts occur: the comparison is not vacuous.
  EXPECT_GT(valid, 40);
  EXPECT_LT(valid, 360);
}

TEST_F(MotionChecksTest, NestedSparseLevelsCheckEveryStateOnceAndFindTheSameFirstInvalidRank) {
  const auto& si = setup_.spaceInformation();
  edges_ = randomEdges(si, 200, 12);
  const int n = setup_.options().statesPerEdge;
  MotionChecks nested(si, n);
  MotionChecks whole(si, n);
  for (const auto& [a, b] : edges_) {
    const int expected = whole.check(a, b, 0, n);
    // Levels 1, 3, 7, 15, ... then the rest (full validation), as EIT* checks an edge.
    int done = 0, found = n;
    for (int level = 1; done < n; level = 2 * level + 1) {
      const int end = std::min(level, n);
      const int result = nested.check(a, b, done, end);
      if (result < end) {
        found = result;
        break;
      }
      done = end;
    }
    EXPECT_EQ(found, expected);
  }
  // Each state of an edge was checked once: the nested checker did exactly the whole one's work.
  EXPECT_EQ(nested.stateChecks(), whole.stateChecks());
}

TEST_F(MotionChecksTest, RanksAreClampedToTheEdge) {
  const auto& si = setup_.spaceInformation();
  edges_ = randomEdges(si, 20, 13);
  const int n = setup_.options().statesPerEdge;
  MotionChecks checks(si, n);
  for (const auto& [a, b] : edges_) {
    EXPECT_EQ(checks.check(a, b, n, 3 * n), n);  // nothing past the last rank
    EXPECT_LE(checks.check(a, b, -5, 2 * n), n);
  }
  EXPECT_LE(checks.stateChecks(), static_cast<std::uint64_t>(20 * n));
}

TEST_F(MotionChecksTest, InterpolationFallbackAgreesWithTheValidatorFastPath) {
  const auto& si = setup_.spaceInformation();
  edges_ = randomEdges(si, 300, 14);
  const int n = setup_.options().statesPerEdge;
  MotionChecks fast(si, n);
  MotionChecks fallback(si, n, /*allowFastPath=*/false);
  ASSERT_FALSE(fallback.usesTrajectoryValidator());
  for (const auto& [a, b] : edges_) {
    EXPECT_EQ(fast.check(a, b, 0, n), fallback.check(a, b, 0, n));
  }
}

TEST_F(MotionChecksTest, AnotherResolutionUsesTheFastPathAndAgreesWithTheFallback) {
  // A planner's own states-per-edge (37, 311) differs from the validator's (200): the fast path
  // checks the same trajectory states at t_k = k / N as the interpolation fallback.
  const auto& si = setup_.spaceInformation();
  edges_ = randomEdges(si, 300, 15);
  for (const int n : {37, 311}) {
    MotionChecks fast(si, n);
    MotionChecks fallback(si, n, /*allowFastPath=*/false);
    ASSERT_TRUE(fast.usesTrajectoryValidator());
    int invalid = 0;
    for (const auto& [a, b] : edges_) {
      const int rank = fast.check(a, b, 0, n);
      EXPECT_EQ(rank, fallback.check(a, b, 0, n)) << "N = " << n;
      invalid += rank < n;
    }
    EXPECT_EQ(fast.stateChecks(), fallback.stateChecks());
    EXPECT_GT(invalid, 0);  // both outcomes occur, so the comparison is not vacuous
    EXPECT_LT(invalid, static_cast<int>(edges_.size()));
  }
}

}  // namespace
}  // namespace btit::planners
