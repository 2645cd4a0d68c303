#include "trigrasp/sim/directions.hpp"
#include "trigrasp/sim/statistics.hpp"

#include "trigrasp/planner/object.hpp"

#include <gtest/gtest.h>

#include <set>

namespace trigrasp::sim {
namespace {

TEST(Statistics, WilsonIntervalMatchesKnownValues) {
  // Reference values of the Wilson score interval at z = 1.96.
  auto [lo, hi] = WilsonInterval(5, 10);
  EXPECT_NEAR(lo, 0.2366, 1e-4);
  EXPECT_NEAR(hi, 0.7634, 1e-4);
  std::tie(lo, hi) = WilsonInterval(0, 10);
  EXPECT_NEAR(lo, 0.0, 1e-12);
  EXPECT_NEAR(hi, 0.2775, 1e-4);
  std::tie(lo, hi) = WilsonInterval(100, 100);
  EXPECT_NEAR(lo, 0.9630, 1e-4);
  EXPECT_NEAR(hi, 1.0, 1e-12);
  std::tie(lo, hi) = WilsonInterval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(Statistics, TrialSeedsAreDistinctAcrossIndicesAndStreams) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t stream = 0; stream < 3; ++stream) {
    for (std::uint64_t i = 0; i < 1000; ++i) seen.insert(TrialSeed(42, stream, i));
  }
  EXPECT_EQ(seen.size(), 3000u);
  EXPECT_EQ(TrialSeed(42, 1, 7), TrialSeed(42, 1, 7));
  EXPECT_NE(TrialSeed(42, 1, 7), TrialSeed(43, 1, 7));
  // SplitMix64 reference: the first output of the generator seeded with 0.
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFULL);
}

TEST(Directions, TwentySixUnitDirectionsWithTheAxesAndPureTorques) {
  const auto d = DisturbanceDirections();
  ASSERT_EQ(d.size(), 26u);
  std::set<std::array<long, 3>> unique;
  int axes = 0;
  for (const auto& v : d) {
    EXPECT_NEAR(v.norm(), 1.0, 1e-15);
    unique.insert({std::lround(v.x() * 1e6), std::lround(v.y() * 1e6), std::lround(v.z() * 1e6)});
    if ((v.array().abs() > 0.5).count() == 1 && (v.array().abs() > 0.99).count() == 1) ++axes;
  }
  EXPECT_EQ(unique.size(), 26u);
  EXPECT_EQ(axes, 6);
  EXPECT_TRUE(unique.count({0, 0, 1000000}) == 1 && unique.count({0, 0, -1000000}) == 1);
  // Antipodal: the set is symmetric.
  for (const auto& v : d)
    EXPECT_EQ(unique.count({std::lround(-v.x() * 1e6), std::lround(-v.y() * 1e6), std::lround(-v.z() * 1e6)}), 1u);
  EXPECT_EQ(DisturbanceDirections(40).size(), 40u);
  EXPECT_THROW(DisturbanceDirections(25), InputError);
}

}  // namespace
}  // namespace trigrasp::sim
