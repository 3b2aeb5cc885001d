// VertexMap against std::unordered_map as the oracle, under random insertions, lookups and
// erasures that force growth and long probe runs.
#include <gtest/gtest.h>

#include <random>
#include <unordered_map>

#include "algorithms/planners/VertexMap.h"

namespace {

using btit::planners::VertexMap;

TEST(VertexMap, AgreesWithUnorderedMapUnderRandomInsertLookupAndErase) {
  std::mt19937 random(7);
  for (std::uint32_t range : {8U, 64U, 1000U, 100000U}) {
    VertexMap<int> map;
    std::unordered_map<std::uint32_t, int> oracle;
    std::uniform_int_distribution<std::uint32_t> key(0, range - 1);
    int erasedPresent = 0;
    int insertedNew = 0;
    for (int step = 0; step < 20000; ++step) {
      const std::uint32_t k = key(random);
      switch (random() % 3) {
        case 0: {
          const auto [value, inserted] = map.tryEmplace(k);
          const auto [it, oracleInserted] = oracle.try_emplace(k, 0);
          ASSERT_EQ(inserted, oracleInserted) << "key " << k;
          ASSERT_EQ(*value, it->second);
          *value = it->second = step;
          insertedNew += inserted ? 1 : 0;
          break;
        }
        case 1: {
          const int* value = map.find(k);
          const auto it = oracle.find(k);
          ASSERT_EQ(value != nullptr, it != oracle.end()) << "key " << k;
          if (value != nullptr) {
            ASSERT_EQ(*value, it->second);
          }
          break;
        }
        default: {
          const bool erased = map.erase(k);
          ASSERT_EQ(erased, oracle.erase(k) == 1) << "key " << k;
          erasedPresent += erased ? 1 : 0;
          break;
        }
      }
      ASSERT_EQ(map.size(), oracle.size());
    }
    // Every entry left is found with its value, and forEach visits exactly the oracle's.
    std::size_t visited = 0;
    map.forEach([&](std::uint32_t k, int& v) {
      ++visited;
      const auto it = oracle.find(k);
      ASSERT_NE(it, oracle.end()) << "key " << k;
      EXPECT_EQ(v, it->second);
    });
    EXPECT_EQ(visited, oracle.size());
    // Not vacuous: both insertions and erasures of present keys happened at every range.
    EXPECT_GT(insertedNew, 5) << "range " << range;
    EXPECT_GT(erasedPresent, 5) << "range " << range;
  }
}

TEST(VertexMap, ReleaseEmptiesAndTheMapIsUsableAgain) {
  VertexMap<double> map;
  for (std::uint32_t k = 0; k < 100; ++k) *map.tryEmplace(k * 1000).first = k;
  EXPECT_EQ(map.size(), 100U);
  map.release();
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.find(5000), nullptr);
  EXPECT_FALSE(map.erase(5000));
  *map.tryEmplace(3).first = 1.5;
  ASSERT_NE(map.find(3), nullptr);
  EXPECT_EQ(*map.find(3), 1.5);
}

}  // namespace
