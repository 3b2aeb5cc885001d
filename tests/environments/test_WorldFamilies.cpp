// World families: exact reproducibility, the parameter meaning what it says, the start and goal
// rules, the path certificate and the counted discards.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>

#include "common/Error.h"
#include "environments/CollisionChecker.h"
#include "environments/SyntheticWorlds.h"
#include "environments/WorldFamilies.h"

namespace btit::environments {
namespace {

// A few values of each family's range per dimension, from the tightest to the widest: the
// examples of its entry in worldFamilies(), so a family added there is tested here too.
std::vector<double> valuesOf(const std::string& family, int dimension) {
  const FamilyInfo& info = findFamily(family, "t");
  EXPECT_FALSE(info.examples[dimension - 2].empty()) << family << " has no example values";
  return info.examples[dimension - 2];
}

TEST(FamilyRandom, UsesTheStandardsMersenneTwister) {
  // The standard fixes mt19937_64's 10000th output from the default seed 5489.
  FamilyRandom random(5489);
  std::mt19937_64 reference(5489);
  for (int i = 0; i < 9999; ++i) {
    reference();
  }
  const std::uint64_t last = reference();
  ASSERT_EQ(last, 9981545732273789042ULL);
  for (int i = 0; i < 9999; ++i) {
    random.unit();
  }
  EXPECT_EQ(random.unit(), static_cast<double>(last >> 11) * 0x1.0p-53);
}

TEST(FamilyRandom, DrawsStayInTheirRangesAndCoverThem) {
  FamilyRandom random(11);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const std::uint64_t k = random.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
    const double u = random.uniform(-0.6, 0.6);
    ASSERT_GE(u, -0.6);
    ASSERT_LE(u, 0.6);
    EXPECT_EQ(u, std::round(u / kFamilyQuantum) * kFamilyQuantum) << "on the micrometre grid";
  }
  for (const int count : counts) {
    EXPECT_GT(count, 850) << "each of 7 values about 1000 times";
    EXPECT_LT(count, 1150);
  }
}

// The digests of fixed worlds: the same on every machine and every build. A change to a
// generator changes them (and every family study's worlds): update them only on purpose.
TEST(WorldFamilies, FixedWorldsHaveFixedDigests) {
  struct Case {
    const char* family;
    int dimension;
    double parameter;
    std::uint64_t seed;
    const char* digest;
  };
  const Case cases[] = {
      {"doors", 2, 0.8, 1, "0ac4d0eb46323015"},    {"doors", 3, 0.8, 1, "1f364936d004eea5"},
      {"clutter", 2, 0.15, 1, "236428f801d6223b"}, {"clutter", 3, 0.15, 1, "0b15a2889ab20980"},
      {"passages", 2, 0.8, 1, "b3921117d6c50e02"}, {"passages", 3, 0.8, 1, "cae9824640f37f3c"},
  };
  for (const Case& c : cases) {
    const FamilyWorld world = generateFamilyWorld(c.family, c.dimension, c.parameter, c.seed, "t");
    EXPECT_EQ(familyWorldDigest(world), c.digest) << c.family << " " << c.dimension << "D";
  }
}

// The one table of families (what docs/EXTENDING.md has a new family add): each entry has a
// generator and example values inside its own range, from the tightest to the widest.
TEST(WorldFamilies, EveryEntryOfTheTableIsComplete) {
  std::set<std::string> names;
  for (const FamilyInfo& family : worldFamilies()) {
    EXPECT_TRUE(names.insert(family.name).second) << family.name << " twice";
    EXPECT_NE(family.draw, nullptr) << family.name;
    EXPECT_FALSE(family.parameter.empty() || family.summary.empty()) << family.name;
    for (const int index : {0, 1}) {
      const std::vector<double>& examples = family.examples[index];
      EXPECT_GE(examples.size(), 2u) << family.name << " " << index + 2 << "D";
      EXPECT_TRUE(std::is_sorted(examples.begin(), examples.end())) << family.name;
      for (const double value : examples) {
        EXPECT_GE(value, family.lowest[index]) << family.name;
        EXPECT_LE(value, family.highest[index]) << family.name;
      }
    }
  }
  EXPECT_GE(names.size(), 3u);
}

TEST(WorldFamilies, TheSameInputsGiveTheSameWorldAndItsFileReadsBackExactly) {
  for (const FamilyInfo& family : worldFamilies()) {
    for (const int dimension : {2, 3}) {
      const double parameter = valuesOf(family.name, dimension)[1];
      const FamilyWorld a = generateFamilyWorld(family.name, dimension, parameter, 7, "t");
      const FamilyWorld b = generateFamilyWorld(family.name, dimension, parameter, 7, "t");
      const std::string text = worldToJson(a.world).dump();
      EXPECT_EQ(text, worldToJson(b.world).dump());
      EXPECT_EQ(a.start, b.start);
      EXPECT_EQ(a.goal, b.goal);
      EXPECT_EQ(worldToJson(parseWorld(nlohmann::json::parse(text), "t")).dump(), text)
          << "the written world is the generated one, to the bit";
      const FamilyWorld other = generateFamilyWorld(family.name, dimension, parameter, 8, "t");
      EXPECT_NE(familyWorldDigest(other), familyWorldDigest(a)) << "another seed, another world";
    }
  }
}

TEST(WorldFamilies, StartAndGoalAreFreeAndJoinedInEveryWorld) {
  int worlds = 0;
  int expected = 0;
  for (const FamilyInfo& family : worldFamilies()) {
    for (const int dimension : {2, 3}) {
      for (const double parameter : valuesOf(family.name, dimension)) {
        expected += dimension == 2 ? 4 : 2;
        // 3D worlds take about 30 ms each: fewer of them keep the test quick.
        for (std::uint64_t seed = 1; seed <= (dimension == 2 ? 4U : 2U); ++seed) {
          const FamilyWorld w = generateFamilyWorld(family.name, dimension, parameter, seed, "t");
          const CollisionChecker checker(w.world);
          EXPECT_TRUE(checker.isValid(w.start.data())) << w.world.name;
          EXPECT_TRUE(checker.isValid(w.goal.data())) << w.world.name;
          EXPECT_TRUE(gridPathExists(w.world, w.start, w.goal, certificateResolution(dimension)));
          EXPECT_GT((w.goal - w.start).norm(), 5.0) << "start and goal far apart";
          for (const Box& box : w.world.boxes) {
            EXPECT_EQ(box.rotation, Eigen::Matrix3d::Identity()) << "axis-aligned: no sin/cos";
          }
          ++worlds;
        }
      }
    }
  }
  EXPECT_EQ(worlds, expected);
  EXPECT_GE(worlds, 3 * (3 * 4 + 3 * 2)) << "every family's examples drawn, in 2D and 3D";
}

// A robot slightly wider than the doors cannot leave its room; one slightly narrower can: the
// parameter is the width of the only openings, and the rooms are closed otherwise.
TEST(WorldFamilies, DoorsAreTheOnlyWayOutAndAsWideAsTheParameter) {
  for (const int dimension : {2, 3}) {
    const double h = certificateResolution(dimension);
    for (const double w : valuesOf("doors", dimension)) {
      for (std::uint64_t seed = 1; seed <= (dimension == 2 ? 4U : 2U); ++seed) {
        const FamilyWorld generated = generateFamilyWorld("doors", dimension, w, seed, "t");
        World world = generated.world;
        // A robot much larger than the paper's can be stopped by islands: only narrow doors.
        if (w <= 1.0) {
          world.robotRadius = 0.5 * w - 0.5 * h - 0.08;
          EXPECT_TRUE(gridPathExists(world, generated.start, generated.goal, h))
              << world.name << ": a robot narrower than the doors passes";
        }
        world.robotRadius = 0.5 * w + 0.01;
        EXPECT_FALSE(gridPathExists(world, generated.start, generated.goal, h))
            << world.name << ": a robot wider than the doors stays in its room";
      }
    }
  }
}

TEST(WorldFamilies, PassagesAreTheOnlyWayAcrossAndAsWideAsTheParameter) {
  for (const int dimension : {2, 3}) {
    const double h = certificateResolution(dimension);
    for (const double w : {dimension == 2 ? 0.6 : 0.8, dimension == 2 ? 1.2 : 1.6}) {
      for (std::uint64_t seed = 1; seed <= (dimension == 2 ? 4U : 2U); ++seed) {
        const FamilyWorld generated = generateFamilyWorld("passages", dimension, w, seed, "t");
        World world = generated.world;
        world.robotRadius = 0.5 * w - 0.5 * h - 0.08;
        EXPECT_TRUE(gridPathExists(world, generated.start, generated.goal, h)) << world.name;
        world.robotRadius = 0.5 * w + 0.01;
        EXPECT_FALSE(gridPathExists(world, generated.start, generated.goal, h)) << world.name;
      }
    }
  }
}

TEST(WorldFamilies, ClutterReachesItsDensityAndKeepsClearOfStartAndGoal) {
  for (const int dimension : {2, 3}) {
    for (const double rho : {0.05, 0.2}) {
      const FamilyWorld generated = generateFamilyWorld("clutter", dimension, rho, 3, "t");
      const World& world = generated.world;
      const double measure = (world.upper - world.lower).prod();
      double summed = 0.0;
      double largest = 0.0;
      for (const Box& box : world.boxes) {
        const double volume = box.size.head(dimension).prod();
        summed += volume;
        largest = std::max(largest, volume);
        for (int i = 0; i < dimension; ++i) {
          EXPECT_GE(box.center[i] - 0.5 * box.size[i], world.lower[i] - 1e-9);
          EXPECT_LE(box.center[i] + 0.5 * box.size[i], world.upper[i] + 1e-9);
        }
      }
      EXPECT_GE(summed, rho * measure);
      EXPECT_LT(summed - largest, rho * measure) << "the last box crossed the density";
      World wider = world;
      wider.robotRadius = 2.0 * world.robotRadius - 1e-6;
      const CollisionChecker checker(wider);
      EXPECT_FALSE(checker.touchesObstacle(generated.start.data()));
      EXPECT_FALSE(checker.touchesObstacle(generated.goal.data()));
    }
  }
  EXPECT_TRUE(generateFamilyWorld("clutter", 2, 0.0, 1, "t").world.boxes.empty());
}

TEST(WorldFamilies, TheLayoutOfASeedIsSharedAlongTheParameter) {
  // Clutter of one seed grows by adding boxes: a denser world holds the sparser one's boxes.
  const FamilyWorld sparse = drawFamilyWorld("clutter", 2, 0.05, 4, 0, "t");
  const FamilyWorld dense = drawFamilyWorld("clutter", 2, 0.2, 4, 0, "t");
  ASSERT_LT(sparse.world.boxes.size(), dense.world.boxes.size());
  for (std::size_t i = 0; i < sparse.world.boxes.size(); ++i) {
    EXPECT_EQ(sparse.world.boxes[i].center, dense.world.boxes[i].center);
    EXPECT_EQ(sparse.world.boxes[i].size, dense.world.boxes[i].size);
  }
}

// Every discarded draw really has no certified path, and the world is the first draw that has.
TEST(WorldFamilies, DiscardedDrawsHaveNoPathAndAreCounted) {
  int discarded = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const FamilyWorld world = generateFamilyWorld("clutter", 2, 0.3, seed, "t");
    for (int k = 0; k < world.discarded; ++k) {
      const FamilyWorld draw = drawFamilyWorld("clutter", 2, 0.3, seed, k, "t");
      EXPECT_FALSE(gridPathExists(draw.world, draw.start, draw.goal, certificateResolution(2)));
      ++discarded;
    }
    EXPECT_EQ(familyWorldDigest(drawFamilyWorld("clutter", 2, 0.3, seed, world.discarded, "t")),
              familyWorldDigest(world));
  }
  EXPECT_GT(discarded, 0) << "clutter at 0.3 discards some draws (the test would be vacuous)";
}

TEST(GridPath, FindsAGapWiderThanTheRobotAndNotANarrowerOne) {
  // A wall across x = 5 with one gap: the certificate passes a gap of 2 (r + h) and refuses one
  // narrower than the robot.
  const double h = 0.05;
  for (const double gap : {0.39, 0.5, 1.0}) {
    World world = emptyWorld(2);
    Box lower;
    lower.center = Eigen::Vector3d(5.0, 1.5, 0.0);
    lower.size = Eigen::Vector3d(0.3, 3.0, kPlanarBoxHeight);
    Box upper = lower;
    upper.center[1] = 0.5 * (3.0 + gap + 8.0);
    upper.size[1] = 5.0 - gap;
    world.boxes = {lower, upper};
    const Eigen::Vector2d start(1.0, 4.0);
    const Eigen::Vector2d goal(13.0, 4.0);
    EXPECT_EQ(gridPathExists(world, start, goal, h), gap >= 0.5) << "gap " << gap;
  }
  World empty = emptyWorld(2);
  EXPECT_TRUE(gridPathExists(empty, Eigen::Vector2d(1, 1), Eigen::Vector2d(13, 7), h));
  EXPECT_FALSE(gridPathExists(empty, Eigen::Vector2d(0.1, 1), Eigen::Vector2d(13, 7), h))
      << "a start outside the bounds";
}

TEST(WorldFamilies, BadInputsAreRefusedByName) {
  const auto refusal = [](auto&& call) {
    try {
      call();
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal([] {
              generateFamilyWorld("maze", 2, 1.0, 1, "--family");
            }).find("--family: unknown family 'maze' (known: doors, clutter, passages)"),
            std::string::npos);
  EXPECT_NE(refusal([] { generateFamilyWorld("doors", 4, 1.0, 1, "x"); }).find("2 or 3, got 4"),
            std::string::npos);
  EXPECT_NE(refusal([] {
              generateFamilyWorld("doors", 2, 2.5, 1, "--parameter");
            }).find("--parameter: doors in 2D takes a door width (m) in [0.4, 2], got 2.5"),
            std::string::npos);
  EXPECT_NE(refusal([] { generateFamilyWorld("clutter", 2, std::nan(""), 1, "p"); }).find("nan"),
            std::string::npos);
  EXPECT_NE(refusal([] {
              generateFamilyWorld("clutter", 2, 0.1, kMaxFamilySeed + 1, "s");
            }).find("the seed must be at most 4294967295"),
            std::string::npos);
  // Doors exactly as wide as the robot leave no certified path: every draw is discarded.
  EXPECT_NE(refusal([] {
              generateFamilyWorld("doors", 2, 0.4, 1, "p");
            }).find("100 draws without a certified path"),
            std::string::npos);
}

}  // namespace
}  // namespace btit::environments
