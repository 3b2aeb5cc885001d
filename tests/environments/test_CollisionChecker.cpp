// Collision semantics against hand-computed cases (both backends), the fast path against FCL
// on random states, and concurrent use.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "environments/CollisionChecker.h"
#include "environments/SyntheticWorlds.h"

namespace btit::environments {
namespace {

World square2d(double radius) {
  World w;
  w.name = "square";
  w.dimension = 2;
  w.lower = Eigen::Vector2d(0, 0);
  w.upper = Eigen::Vector2d(10, 10);
  w.robotRadius = radius;
  return w;
}

World cube3d(double radius) {
  World w;
  w.name = "cube";
  w.dimension = 3;
  w.lower = Eigen::Vector3d(0, 0, 0);
  w.upper = Eigen::Vector3d(10, 10, 10);
  w.robotRadius = radius;
  return w;
}

/// Box centred at (5, 5) spanning [4, 6] x [4, 6], optionally turned by yaw.
Box unitBox2d(double yaw = 0.0) {
  Box b;
  b.center = Eigen::Vector3d(5, 5, 0);
  b.size = Eigen::Vector3d(2, 2, kPlanarBoxHeight);
  if (yaw != 0.0) {
    b.rotation = rotationFromYaw(yaw);
  }
  return b;
}

class CollisionSemantics : public ::testing::TestWithParam<CollisionBackend> {
 protected:
  CollisionChecker make(World w) const { return CollisionChecker(std::move(w), GetParam()); }
};

bool valid(const CollisionChecker& c, std::initializer_list<double> p) {
  return c.isValid(std::data(p));
}

TEST_P(CollisionSemantics, DiscTouchingBoxEdgeCollides) {
  World w = square2d(0.5);
  w.boxes.push_back(unitBox2d());
  const auto c = make(w);
  EXPECT_FALSE(valid(c, {6.5, 5.0}));
  EXPECT_FALSE(valid(c, {5.0, 3.5}));
}

TEST_P(CollisionSemantics, DiscClearByMicrometreIsFree) {
  World w = square2d(0.5);
  w.boxes.push_back(unitBox2d());
  const auto c = make(w);
  EXPECT_TRUE(valid(c, {6.5 + 1e-6, 5.0}));
  EXPECT_TRUE(valid(c, {5.0, 3.5 - 1e-6}));
}

TEST_P(CollisionSemantics, DiscNearCornerUsesTrueDistance) {
  World w = square2d(0.5);
  w.boxes.push_back(unitBox2d());
  const auto c = make(w);
  // Distance to the corner (6, 6) is 0.36 sqrt(2) = 0.509 > 0.5 although inside the grown AABB.
  EXPECT_TRUE(valid(c, {6.36, 6.36}));
  EXPECT_FALSE(valid(c, {6.35, 6.35}));
}

TEST_P(CollisionSemantics, CentreInsideBoxCollides) {
  World w = square2d(0.5);
  w.boxes.push_back(unitBox2d());
  EXPECT_FALSE(valid(make(w), {5.0, 5.0}));
  EXPECT_FALSE(valid(make(w), {4.1, 5.9}));
}

TEST_P(CollisionSemantics, RotatedBoxIsNotItsAabb) {
  World w = square2d(0.0);
  w.boxes.push_back(unitBox2d(std::numbers::pi / 4));
  const auto c = make(w);
  // The 45-degree box is a diamond |x-5| + |y-5| <= sqrt(2); its AABB reaches 5 +- sqrt(2).
  EXPECT_TRUE(valid(c, {6.2, 6.2}));
  EXPECT_TRUE(valid(c, {3.8, 6.2}));
  EXPECT_FALSE(valid(c, {6.3, 5.0}));
  EXPECT_FALSE(valid(c, {5.0, 3.7}));
}

TEST_P(CollisionSemantics, RobotRadiusGrowsTheObstacle) {
  World w = square2d(0.2);
  w.boxes.push_back(unitBox2d());
  EXPECT_TRUE(valid(make(w), {6.3, 5.0}));
  w.robotRadius = 0.4;
  EXPECT_FALSE(valid(make(w), {6.3, 5.0}));
}

TEST_P(CollisionSemantics, SphereCrossingABoundIsInvalid) {
  const auto c = make(square2d(0.5));
  EXPECT_TRUE(valid(c, {0.5, 5.0}));
  EXPECT_TRUE(valid(c, {9.5, 9.5}));
  EXPECT_FALSE(valid(c, {0.49, 5.0}));
  EXPECT_FALSE(valid(c, {5.0, 9.51}));
  EXPECT_FALSE(valid(c, {-1.0, 5.0}));
  EXPECT_FALSE(c.inBounds(std::array<double, 2>{0.49, 5.0}.data()));
  EXPECT_TRUE(c.inBounds(std::array<double, 2>{0.5, 5.0}.data()));
}

TEST_P(CollisionSemantics, NanPositionIsInvalid) {
  const auto c = make(square2d(0.5));
  EXPECT_FALSE(valid(c, {std::numeric_limits<double>::quiet_NaN(), 5.0}));
}

TEST_P(CollisionSemantics, PointRobotOnSurfaceCollides) {
  World w = square2d(0.0);
  w.boxes.push_back(unitBox2d());
  const auto c = make(w);
  EXPECT_FALSE(valid(c, {6.0, 5.0}));
  EXPECT_FALSE(valid(c, {4.0, 4.0}));
  EXPECT_TRUE(valid(c, {6.0 + 1e-12, 5.0}));
  EXPECT_TRUE(valid(c, {0.0, 0.0}));
  EXPECT_TRUE(valid(c, {10.0, 10.0}));
}

TEST_P(CollisionSemantics, ThreeDimensionalRpyBox) {
  World w = cube3d(0.3);
  Box b;
  b.center = Eigen::Vector3d(5, 5, 5);
  b.size = Eigen::Vector3d(1, 4, 1);
  // Roll pi/2 turns the long local y axis onto z; yaw then spins about z. Applied in the other
  // order, the long axis would end up along x.
  b.rotation = rotationFromRpy(std::numbers::pi / 2, 0.0, std::numbers::pi / 2);
  w.boxes.push_back(b);
  const auto c = make(w);
  EXPECT_FALSE(valid(c, {5.0, 5.0, 7.2}));
  EXPECT_TRUE(valid(c, {5.0, 5.0, 7.4}));
  EXPECT_TRUE(valid(c, {5.0, 7.2, 5.0}));
  EXPECT_TRUE(valid(c, {7.2, 5.0, 5.0}));
  EXPECT_FALSE(valid(c, {5.7, 5.0, 5.0}));
  EXPECT_TRUE(valid(c, {5.9, 5.0, 5.0}));
}

TEST_P(CollisionSemantics, ThreeDimensionalTouchingFaceCollides) {
  World w = cube3d(0.5);
  Box b;
  b.center = Eigen::Vector3d(5, 5, 5);
  b.size = Eigen::Vector3d(2, 2, 2);
  w.boxes.push_back(b);
  const auto c = make(w);
  EXPECT_FALSE(valid(c, {5.0, 5.0, 6.5}));
  EXPECT_TRUE(valid(c, {5.0, 5.0, 6.5 + 1e-6}));
  EXPECT_FALSE(valid(c, {5.0, 5.0, 0.49}));
}

TEST_P(CollisionSemantics, EmptyWorldIsFreeInsideBounds) {
  const auto c = make(emptyWorld(3));
  EXPECT_TRUE(valid(c, {9.0, 5.0, 4.0}));
  EXPECT_FALSE(valid(c, {9.0, 5.0, 7.9}));
}

TEST_P(CollisionSemantics, CountsEveryIsValidCall) {
  const auto c = make(oneWallWorld(2));
  EXPECT_EQ(c.checks(), 0u);
  valid(c, {1.0, 1.0});
  valid(c, {7.0, 4.0});
  valid(c, {-7.0, 4.0});
  EXPECT_EQ(c.checks(), 3u);
}

TEST_P(CollisionSemantics, MovedCheckerKeepsWorkingAndCounting) {
  auto first = make(oneWallWorld(2));
  valid(first, {1.0, 1.0});
  const CollisionChecker second = std::move(first);
  EXPECT_FALSE(valid(second, {7.0, 4.0}));
  EXPECT_EQ(second.checks(), 2u);
  EXPECT_EQ(second.world().name, "one_wall_2d");
  EXPECT_EQ(second.dimension(), 2);
  EXPECT_EQ(second.backend(), GetParam());
}

TEST_P(CollisionSemantics, ConcurrentQueriesMatchSequentialOnes) {
  const auto c = make(clutteredWorld(3, 40, 7));
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kStates = 4000;
  std::vector<std::array<double, 3>> states(kStates);
  for (auto& s : states) {
    s = {18 * unit(random), 10 * unit(random), 8 * unit(random)};
  }
  std::vector<char> expected(kStates);
  for (int i = 0; i < kStates; ++i) {
    expected[i] = c.isValid(states[i].data());
  }

  constexpr int kThreads = 4;
  std::vector<std::vector<char>> got(kThreads, std::vector<char>(kStates));
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kStates; ++i) {
        got[t][i] = c.isValid(states[i].data());
      }
    });
  }
  for (auto& thread : threads) {
    thread.join();
  }
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(got[t], expected) << "thread " << t;
  }
  EXPECT_EQ(c.checks(), static_cast<std::uint64_t>((kThreads + 1) * kStates));
}

INSTANTIATE_TEST_SUITE_P(Backends, CollisionSemantics,
                         ::testing::Values(CollisionBackend::Fast, CollisionBackend::Fcl),
                         [](const auto& info) {
                           return info.param == CollisionBackend::Fast ? "Fast" : "Fcl";
                         });

TEST(CollisionChecker, DefaultBackendIsFast) {
  EXPECT_EQ(CollisionChecker(emptyWorld(2)).backend(), CollisionBackend::Fast);
}

/// Counts disagreements between the fast path and FCL on 100,000 states of a 40-box world with
/// rotated boxes: half uniform in the bounds, half near a random box, where decisions are close.
int disagreements(int dimension, double radius, std::uint64_t seed) {
  World w = clutteredWorld(dimension, 40, seed);
  w.robotRadius = radius;
  const CollisionChecker fast(w, CollisionBackend::Fast);
  const CollisionChecker fcl(w, CollisionBackend::Fcl);
  std::mt19937_64 random(seed + 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, w.boxes.size() - 1);
  int mismatches = 0;
  std::array<double, 3> p{};
  for (int n = 0; n < 100000; ++n) {
    if (n % 2 == 0) {
      for (int i = 0; i < dimension; ++i) {
        p[i] = w.lower[i] + unit(random) * (w.upper[i] - w.lower[i]);
      }
    } else {
      const Box& box = w.boxes[pick(random)];
      const double reach = 0.5 * box.size.head(dimension).norm() + radius;
      for (int i = 0; i < dimension; ++i) {
        p[i] = box.center[i] + (2 * unit(random) - 1) * reach;
      }
    }
    const bool a = fast.touchesObstacle(p.data());
    const bool b = fcl.touchesObstacle(p.data());
    if (a != b) {
      ++mismatches;
    }
    if (a != b && mismatches <= 5) {
      ADD_FAILURE() << "fast " << a << " fcl " << b << " at " << p[0] << " " << p[1] << " " << p[2];
    }
  }
  return mismatches;
}

TEST(FastPathCrossCheck, AgreesWithFclIn2d) {
  EXPECT_EQ(disagreements(2, 0.2, 11), 0);
}

TEST(FastPathCrossCheck, AgreesWithFclIn3d) {
  EXPECT_EQ(disagreements(3, 0.3, 12), 0);
}

TEST(FastPathCrossCheck, AgreesWithFclForPointRobot) {
  EXPECT_EQ(disagreements(2, 0.0, 13), 0);
  EXPECT_EQ(disagreements(3, 0.0, 14), 0);
}

}  // namespace
}  // namespace btit::environments
