// Seeds, shards and the cost-over-time grid: small pure functions with exact properties.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "common/Error.h"
#include "experiments/runner/OmplExport.h"
#include "experiments/runner/Seeds.h"
#include "experiments/runner/Shard.h"

namespace btit::runner {
namespace {

TEST(Seeds, AreAFixedFunctionOfBaseLabelAndTrial) {
  EXPECT_EQ(deriveSeed(7, "BIT*", 3), deriveSeed(7, "BIT*", 3));
  std::set<std::uint32_t> seen;
  for (const std::string label : {"BIT*", "ABIT*", "AIT*"}) {
    for (long trial = 0; trial < 100; ++trial) {
      const std::uint32_t seed = deriveSeed(7, label, trial);
      EXPECT_GE(seed, 1u);
      EXPECT_LE(seed, 2147483647u);
      seen.insert(seed);
    }
  }
  EXPECT_EQ(seen.size(), 300u);
  EXPECT_NE(deriveSeed(7, "BIT*", 0), deriveSeed(8, "BIT*", 0));
}

TEST(Shard, ParsesIOverN) {
  const Shard shard = parseShard("2/3");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 3);
  EXPECT_EQ(parseShard("1/1").count, 1);
}

TEST(Shard, RefusesBadSpecsNamingTheOption) {
  for (const std::string text :
       {"3/2", "0/0", "1/0", "abc", "0/2", "-1/2", "1/", "/2", "1/2/3", "1.5/2", "", "2"}) {
    try {
      parseShard(text);
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("--shard"), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("'" + text + "'"), std::string::npos);
    }
  }
}

TEST(Shard, ShardsPartitionTheTrials) {
  for (long count = 1; count <= 5; ++count) {
    for (long ordinal = 0; ordinal < 40; ++ordinal) {
      int owners = 0;
      for (long index = 1; index <= count; ++index) owners += Shard{index, count}.contains(ordinal);
      EXPECT_EQ(owners, 1);
    }
  }
}

TEST(CostGrid, HoldsTheBestCostSoFarAndInfinityBeforeTheFirstSolution) {
  const nlohmann::json improvements = {{{"time", 0.12}, {"cost", 30.0}},
                                       {{"time", 0.25}, {"cost", 20.0}},
                                       {{"time", 0.4}, {"cost", 10.0}}};
  const auto grid = costGrid(improvements, 0.4, 0.1);
  ASSERT_EQ(grid.size(), 4u);
  EXPECT_DOUBLE_EQ(grid[0].first, 0.1);
  EXPECT_TRUE(std::isinf(grid[0].second));
  EXPECT_DOUBLE_EQ(grid[1].second, 30.0);
  EXPECT_DOUBLE_EQ(grid[2].second, 20.0);
  EXPECT_DOUBLE_EQ(grid[3].first, 0.4);
  EXPECT_DOUBLE_EQ(grid[3].second, 10.0);
}

}  // namespace
}  // namespace btit::runner
