// The analysis across cells (analysis.hpp): the error at which a held rate
// falls below 0.95, the exact sign test and Holm's adjustment, each against
// a case worked by hand or a brute-force oracle.

#include "trigrasp/experiment/analysis.hpp"

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace trigrasp::experiment {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Levels 0, 0.01, ... with 200 trials each and the given held counts.
std::vector<ErrorLevel> Levels(const std::vector<long long>& held, long long n = 200) {
  std::vector<ErrorLevel> out;
  for (size_t k = 0; k < held.size(); ++k) out.push_back({0.01 * static_cast<double>(k), held[k], n});
  return out;
}

TEST(ErrorThreshold, InterpolatesTheFirstCrossingAndBracketsIt) {
  // Rates 1, 0.99, 0.96, 0.90, 0.5: the first level below 0.95 is 0.03; the
  // crossing lies between 0.02 (0.96) and 0.03 (0.90): 0.02 + 0.01/0.06 * 0.01.
  const ErrorThreshold t = EstimateErrorThreshold(Levels({200, 198, 192, 180, 100}));
  EXPECT_NEAR(t.estimate, 0.02 + (0.96 - 0.95) / (0.96 - 0.90) * 0.01, 1e-12);
  // Wilson lower bounds: 200/200 0.981, 198/200 0.964, 192/200 0.923 (< 0.95):
  // low = 0.01. Upper bounds: 180/200 0.935 < 0.95: high = 0.03.
  EXPECT_LT(sim::WilsonInterval(192, 200).first, 0.95);
  EXPECT_GE(sim::WilsonInterval(198, 200).first, 0.95);
  EXPECT_LT(sim::WilsonInterval(180, 200).second, 0.95);
  EXPECT_GE(sim::WilsonInterval(192, 200).second, 0.95);
  EXPECT_DOUBLE_EQ(t.low, 0.01);
  EXPECT_DOUBLE_EQ(t.high, 0.03);
  EXPECT_EQ(t.levels, 5);
  // The order of the levels does not matter; empty levels are ignored.
  std::vector<ErrorLevel> shuffled = Levels({200, 198, 192, 180, 100});
  std::swap(shuffled[0], shuffled[4]);
  shuffled.push_back({0.5, 0, 0});
  const ErrorThreshold u = EstimateErrorThreshold(shuffled);
  EXPECT_EQ(u.estimate, t.estimate);
  EXPECT_EQ(u.low, t.low);
  EXPECT_EQ(u.high, t.high);
  EXPECT_EQ(u.levels, 5);
}

TEST(ErrorThreshold, OpenEndsWhenTheGridDoesNotReach) {
  // Never below 0.95: the estimate and high are above the grid.
  const ErrorThreshold never = EstimateErrorThreshold(Levels({200, 200, 199}));
  EXPECT_EQ(never.estimate, kInf);
  EXPECT_EQ(never.high, kInf);
  EXPECT_DOUBLE_EQ(never.low, 0.02);
  // Below already at the first level: below the grid, no confident low end.
  const ErrorThreshold already = EstimateErrorThreshold(Levels({150, 100}));
  EXPECT_EQ(already.estimate, -kInf);
  EXPECT_EQ(already.low, -kInf);
  EXPECT_DOUBLE_EQ(already.high, 0.0);
  // Too few trials to be confident of anything: both ends open.
  const ErrorThreshold few = EstimateErrorThreshold(Levels({10, 10, 9}, 10));
  EXPECT_EQ(few.low, -kInf);                            // 10/10 has a Wilson lower bound of 0.72
  EXPECT_EQ(few.high, kInf);                            // 9/10 an upper bound of 0.98
  EXPECT_NEAR(few.estimate, 0.01 + 0.5 * 0.01, 1e-12);  // 1.0 -> 0.9 crosses 0.95 halfway
  // Nothing valid: NaN everywhere.
  const ErrorThreshold none = EstimateErrorThreshold({{0.0, 0, 0}});
  EXPECT_TRUE(std::isnan(none.estimate));
  EXPECT_EQ(none.levels, 0);
  EXPECT_THROW(EstimateErrorThreshold({{0.0, 3, 2}}), InputError);
  EXPECT_THROW(EstimateErrorThreshold(Levels({1}), 1.0), InputError);
}

// Brute force: P(X <= k) summed from the binomial coefficients directly.
double SignTestOracle(int a, int b) {
  const int n = a + b, k = std::min(a, b);
  double tail = 0.0, c = 1.0;  // c = n choose x
  for (int x = 0; x <= k; ++x) {
    tail += c;
    c = c * (n - x) / (x + 1);
  }
  return std::min(1.0, 2.0 * tail / std::pow(2.0, n));
}

TEST(SignTest, KnownValuesAndTheOracle) {
  EXPECT_NEAR(SignTestPValue(10, 0), 2.0 / 1024.0, 1e-15);
  EXPECT_NEAR(SignTestPValue(0, 10), 2.0 / 1024.0, 1e-15);
  EXPECT_NEAR(SignTestPValue(8, 2), 2.0 * (1 + 10 + 45) / 1024.0, 1e-14);  // 0.109375
  EXPECT_EQ(SignTestPValue(5, 5), 1.0);
  EXPECT_EQ(SignTestPValue(0, 0), 1.0);
  for (int a = 0; a <= 40; a += 3)
    for (int b = 0; b <= 40; b += 5) EXPECT_NEAR(SignTestPValue(a, b), SignTestOracle(a, b), 1e-12) << a << " " << b;
  // Large counts stay finite and tiny.
  EXPECT_GT(SignTestPValue(400, 100), 0.0);
  EXPECT_LT(SignTestPValue(400, 100), 1e-30);
  EXPECT_THROW(SignTestPValue(-1, 3), InputError);
}

TEST(Holm, WorkedExampleAndOrder) {
  // Sorted 0.005, 0.01, 0.03, 0.04 (m = 4): 0.02, 0.03, 0.06, max(0.04, 0.06).
  const std::vector<double> adj = HolmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-15);
  EXPECT_NEAR(adj[1], 0.06, 1e-15);
  EXPECT_NEAR(adj[2], 0.06, 1e-15);
  EXPECT_NEAR(adj[3], 0.02, 1e-15);
  EXPECT_EQ(HolmAdjust({0.6, 0.9}), (std::vector<double>{1.0, 1.0}));
  EXPECT_TRUE(HolmAdjust({}).empty());
  EXPECT_THROW(HolmAdjust({1.5}), InputError);
}

// Holm controls the family-wise error: with every null true (p uniform),
// the chance that some adjusted p < 0.05 is at most 0.05 (seeded simulation).
TEST(Holm, FamilyWiseErrorUnderTheNull) {
  std::mt19937_64 rng(7);
  int rejections = 0;
  const int runs = 20000;
  for (int r = 0; r < runs; ++r) {
    std::vector<double> p(15);
    for (double& v : p) v = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    for (double v : HolmAdjust(p)) {
      if (v < 0.05) {
        ++rejections;
        break;
      }
    }
  }
  EXPECT_LE(static_cast<double>(rejections) / runs, 0.05 + 3 * std::sqrt(0.05 * 0.95 / runs));
}

TEST(Pairwise, CountsWinsOverSharedStrataAndAdjusts) {
  std::vector<StratumCounts> c;
  // a beats b in 9 strata, loses none, ties one; c only in 2 strata.
  for (int s = 0; s < 10; ++s) {
    const std::string id = "s" + std::to_string(s);
    c.push_back({id, "a", s == 9 ? 5 : 10, 10});
    c.push_back({id, "b", 5, 10});
  }
  c.push_back({"s0", "c", 0, 10});
  c.push_back({"s1", "c", 3, 6});
  c.push_back({"s1", "c", 2, 4});  // summed into s1: 5/10
  const auto tests = ComparePairwise({"a", "b", "c"}, c);
  ASSERT_EQ(tests.size(), 3u);
  EXPECT_EQ(tests[0].a, "a");
  EXPECT_EQ(tests[0].b, "b");
  EXPECT_EQ(tests[0].strata, 10);
  EXPECT_EQ(tests[0].wins_a, 9);
  EXPECT_EQ(tests[0].wins_b, 0);
  EXPECT_EQ(tests[0].ties, 1);
  EXPECT_EQ(tests[0].held_a, 95);
  EXPECT_EQ(tests[0].valid_b, 100);
  EXPECT_NEAR(tests[0].p, 2.0 / 512.0, 1e-15);
  EXPECT_EQ(tests[1].b, "c");
  EXPECT_EQ(tests[1].strata, 2);
  EXPECT_EQ(tests[1].wins_a, 2);
  EXPECT_EQ(tests[2].strata, 2);  // b vs c: s0 b wins, s1 tie (5/10 each)
  EXPECT_EQ(tests[2].wins_a, 1);
  EXPECT_EQ(tests[2].ties, 1);
  const auto holm = HolmAdjust({tests[0].p, tests[1].p, tests[2].p});
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(tests[k].p_holm, holm[k]);
  EXPECT_LT(tests[0].p_holm, 0.05);
  EXPECT_GE(tests[1].p_holm, 0.05);
}

}  // namespace
}  // namespace trigrasp::experiment
