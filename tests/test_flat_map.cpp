// Tests of flat_map.hpp: the open-addressing map of the certificates'
// memories, against std::map.
#include "trigrasp/planner/flat_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <map>
#include <random>
#include <utility>

namespace trigrasp {
namespace {

// Keys in a small range so that many repeat, through several growths from
// a table of 4 slots: every key is found with its value, absent keys are
// not, and a repeated key keeps its first value until it is written.
TEST(FlatMap, AgreesWithStdMapThroughGrowth) {
  using Key = std::array<std::uint64_t, 3>;
  FlatMap<Key, int> map(2);
  std::map<Key, int> oracle;
  std::mt19937_64 rng(7);
  for (int t = 0; t < 20000; ++t) {
    const Key k = {rng() % 40, rng() % 40, rng() % 8};
    const auto [value, fresh] = map.TryEmplace(k);
    ASSERT_NE(value, nullptr);
    const auto [it, oracle_fresh] = oracle.try_emplace(k, 0);
    ASSERT_EQ(fresh, oracle_fresh);
    ASSERT_EQ(*value, it->second);  // value-initialised when new
    *value = it->second = t;
  }
  EXPECT_EQ(map.size(), oracle.size());
  for (const auto& [k, v] : oracle) {
    const int* found = map.Find(k);
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(*found, v);
  }
  EXPECT_EQ(map.Find(Key{40, 0, 0}), nullptr);
  EXPECT_EQ(std::as_const(map).Find(Key{0, 40, 0}), nullptr);
}

TEST(FlatMap, ScalarKeys) {
  FlatMap<std::uint64_t, double> map;
  for (std::uint64_t k = 0; k < 5000; ++k) *map.TryEmplace(k * 977).first = static_cast<double>(k);
  EXPECT_EQ(map.size(), 5000U);
  for (std::uint64_t k = 0; k < 5000; ++k) {
    ASSERT_NE(map.Find(k * 977), nullptr);
    EXPECT_EQ(*map.Find(k * 977), static_cast<double>(k));
  }
  EXPECT_EQ(map.Find(1), nullptr);
}

// Clear empties the map for a refill: no key of before is found, a key
// inserted again is value-initialised, and the refilled map agrees with
// the values written after.
TEST(FlatMap, ClearEmptiesForARefill) {
  FlatMap<std::uint64_t, int> map(2);
  for (std::uint64_t k = 0; k < 3000; ++k) *map.TryEmplace(k).first = static_cast<int>(k) + 1;
  map.Clear();
  EXPECT_EQ(map.size(), 0U);
  for (std::uint64_t k = 0; k < 3000; ++k) ASSERT_EQ(map.Find(k), nullptr) << k;
  for (std::uint64_t k = 1000; k < 5000; ++k) {
    const auto [value, fresh] = map.TryEmplace(k);
    ASSERT_TRUE(fresh) << k;
    ASSERT_EQ(*value, 0) << k;
    *value = -static_cast<int>(k);
  }
  EXPECT_EQ(map.size(), 4000U);
  EXPECT_EQ(map.Find(999), nullptr);
  for (std::uint64_t k = 1000; k < 5000; ++k) {
    ASSERT_NE(map.Find(k), nullptr);
    EXPECT_EQ(*map.Find(k), -static_cast<int>(k));
  }
}

}  // namespace
}  // namespace trigrasp
