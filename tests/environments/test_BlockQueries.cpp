// The collision checker's block queries: validity() gives isValid's answers for many positions
// at once (both backends), and boxIsFree() proves only boxes whose every position is valid.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "environments/CollisionChecker.h"
#include "environments/SyntheticWorlds.h"

namespace btit::environments {
namespace {

// A 40-box world with rotated boxes (clutteredWorld) and the robot radius.
World cluttered(int dimension, double radius, std::uint64_t seed) {
  World w = clutteredWorld(dimension, 40, seed);
  w.robotRadius = radius;
  return w;
}

// Positions as a structure of arrays (coordinate i of position k at i * count + k): half
// uniform in the bounds, half near a box, where answers are close; some beyond the bounds.
std::vector<double> positions(const World& w, int count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, w.boxes.size() - 1);
  std::vector<double> soa(static_cast<std::size_t>(w.dimension) * count);
  for (int k = 0; k < count; ++k) {
    const Box& box = w.boxes[pick(random)];
    for (int i = 0; i < w.dimension; ++i) {
      const double extent = w.upper[i] - w.lower[i];
      soa[i * count + k] = k % 2 == 0 ? w.lower[i] - 0.05 * extent + 1.1 * unit(random) * extent
                                      : box.center[i] + (2 * unit(random) - 1) * box.size[i];
    }
  }
  return soa;
}

class BlockQueries : public ::testing::TestWithParam<CollisionBackend> {};

TEST_P(BlockQueries, ValidityGivesIsValidsAnswers) {
  for (int dimension : {2, 3}) {
    for (double radius : {0.0, 0.3}) {
      const World w = cluttered(dimension, radius, 21);
      const CollisionChecker checker(w, GetParam());
      constexpr int kCount = 4000;
      const std::vector<double> soa = positions(w, kCount, 22);
      std::vector<std::uint8_t> consider(kCount);
      for (int k = 0; k < kCount; ++k) consider[k] = k % 7 != 3;
      std::vector<std::uint8_t> valid(kCount, 2);
      const std::uint64_t before = checker.checks();
      checker.validity(soa.data(), kCount, kCount, consider.data(), valid.data());
      EXPECT_EQ(checker.checks(), before) << "validity() counts nothing";
      int validCount = 0;
      int invalidCount = 0;
      for (int k = 0; k < kCount; ++k) {
        std::array<double, 3> p{};
        for (int i = 0; i < dimension; ++i) p[i] = soa[i * kCount + k];
        const bool expected = consider[k] && checker.isValid(p.data());
        ASSERT_EQ(valid[k], expected ? 1 : 0) << "position " << k << ", dimension " << dimension;
        (expected ? validCount : invalidCount) += consider[k];
      }
      // Not vacuous: both answers occur among the positions tested.
      EXPECT_GT(validCount, kCount / 10);
      EXPECT_GT(invalidCount, kCount / 10);
    }
  }
}

TEST_P(BlockQueries, AddChecksCounts) {
  const CollisionChecker checker(emptyWorld(2), GetParam());
  checker.addChecks(5);
  EXPECT_EQ(checker.checks(), 5u);
}

INSTANTIATE_TEST_SUITE_P(Backends, BlockQueries,
                         ::testing::Values(CollisionBackend::Fast, CollisionBackend::Fcl));

// Random boxes of several sizes over the world; for each one proven free, its corners and
// random positions inside it must all be valid. Some boxes must be proven (not vacuous), and
// some refused.
TEST(BoxIsFree, ProvesOnlyBoxesOfValidPositions) {
  for (int dimension : {2, 3}) {
    for (double radius : {0.0, 0.25}) {
      const World w = cluttered(dimension, radius, 31);
      const CollisionChecker checker(w);
      std::mt19937_64 random(32);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      int proven = 0;
      int refused = 0;
      for (int n = 0; n < 4000; ++n) {
        std::array<double, 3> lower{};
        std::array<double, 3> upper{};
        const double size = n % 3 == 0 ? 0.02 : n % 3 == 1 ? 0.2 : 1.0;
        for (int i = 0; i < dimension; ++i) {
          lower[i] = w.lower[i] + unit(random) * (w.upper[i] - w.lower[i]);
          upper[i] = lower[i] + size * unit(random);
        }
        if (!checker.boxIsFree(lower.data(), upper.data())) {
          ++refused;
          continue;
        }
        ++proven;
        for (int m = 0; m < 64; ++m) {
          std::array<double, 3> p{};
          for (int i = 0; i < dimension; ++i) {
            const double corner = (m >> i) & 1 ? upper[i] : lower[i];
            p[i] = m < 8 ? corner : lower[i] + unit(random) * (upper[i] - lower[i]);
          }
          ASSERT_TRUE(checker.isValid(p.data()))
              << "a position in a box proven free is invalid (dimension " << dimension << ")";
        }
      }
      EXPECT_GT(proven, 400) << "dimension " << dimension << ", radius " << radius;
      EXPECT_GT(refused, 400) << "dimension " << dimension << ", radius " << radius;
    }
  }
}

// Boxes that touch an obstacle's reach only diagonally, near a rotated box: the test along the
// box's own axes proves some of them (and every position in them is valid).
TEST(BoxIsFree, RotatedBoxesAxesProveBoxesInsideTheirAabb) {
  World w = emptyWorld(2);
  w.robotRadius = 0.1;
  Box diamond;
  diamond.center = Eigen::Vector3d(5, 5, 0);
  diamond.size = Eigen::Vector3d(2, 2, kPlanarBoxHeight);
  diamond.rotation = rotationFromYaw(0.785398163397);
  w.boxes.push_back(diamond);
  const CollisionChecker checker(w);
  // Near the corner of the diamond's AABB, far from the diamond itself.
  const std::array<double, 2> lower{6.3, 6.3};
  const std::array<double, 2> upper{6.4, 6.4};
  EXPECT_TRUE(checker.boxIsFree(lower.data(), upper.data()));
  const std::array<double, 2> touching{5.5, 5.5};
  const std::array<double, 2> beyond{5.6, 5.6};
  EXPECT_FALSE(checker.boxIsFree(touching.data(), beyond.data()));
}

TEST(BoxIsFree, FclBackendAndBoxesOutOfBoundsProveNothing) {
  const CollisionChecker fcl(emptyWorld(2), CollisionBackend::Fcl);
  const CollisionChecker fast(emptyWorld(2));
  const std::array<double, 2> lower{1.0, 1.0};
  const std::array<double, 2> upper{1.1, 1.1};
  EXPECT_FALSE(fcl.boxIsFree(lower.data(), upper.data()));
  EXPECT_TRUE(fast.boxIsFree(lower.data(), upper.data()));
  const std::array<double, 2> outside{-0.1, 1.0};
  EXPECT_FALSE(fast.boxIsFree(outside.data(), upper.data()));
  const std::array<double, 2> nan{std::nan(""), 1.0};
  EXPECT_FALSE(fast.boxIsFree(nan.data(), upper.data()));
}

}  // namespace
}  // namespace btit::environments
