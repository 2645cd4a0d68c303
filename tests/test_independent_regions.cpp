#include "trigrasp/planner/independent_regions.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <random>

namespace trigrasp {
namespace {

using testing::MakeWobblyStar;

CyclicInterval Iv(int a, int b, int n) {  // 1-based inclusive, cyclic
  return {a - 1, Wrap(b - a, n) + 1};
}

int CellOf(const Partition& p, CyclicInterval i, CyclicInterval j) {
  for (size_t x = 0; x < p.cells.size(); ++x)
    if (p.cells[x].i == i && p.cells[x].j == j) return static_cast<int>(x);
  return -1;
}

TEST(IndependentRegions, Example1MatchesThePaper) {
  const Object e = MakeEllipse(40, 1, 3);
  const Partition p = ComputePartition(e, 0.3);
  IndependentRegions g1 = GrowRegions(e, 0.3, p, CellOf(p, Iv(12, 18, 40), Iv(4, 10, 40)));
  EXPECT_EQ(g1.I, Iv(12, 18, 40));
  EXPECT_EQ(g1.J, Iv(4, 10, 40));
  EXPECT_EQ(g1.K, Iv(31, 31, 40));
  EXPECT_TRUE(CertifyGrasp(e, 0.3, g1));
  IndependentRegions g2 = GrowRegions(e, 0.3, p, CellOf(p, Iv(24, 30, 40), Iv(12, 18, 40)));
  EXPECT_EQ(g2.I, Iv(24, 29, 40));
  EXPECT_EQ(g2.J, Iv(13, 18, 40));
  EXPECT_EQ(g2.K, Iv(39, 3, 40));
  EXPECT_TRUE(CertifyGrasp(e, 0.3, g2));
  EXPECT_EQ(g2.checked_triples, 6 * 6 * 5);
  EXPECT_EQ(FormatInterval(g2.K, 40), "[39, 3]");
  const auto grasps = FindIndependentRegions(e, 0.3, p);
  ASSERT_FALSE(grasps.empty());
  EXPECT_EQ(grasps[0].min_region, 5);
  for (const auto& g : grasps) EXPECT_TRUE(g.verified);
}

// Brute-force oracle for the third region: scan every k.
TEST(IndependentRegions, ThirdRegionMatchesBruteForce) {
  const Object o = MakeWobblyStar(90, 7);
  const int n = o.size();
  for (int t = 0; t < 40; ++t) {
    const CyclicInterval I{(t * 7) % n, 1 + t % 3}, J{(t * 7 + 30 + t) % n, 1 + t % 4};
    const CyclicInterval K = FindThirdRegion(o, 0.5, I, J);
    std::vector<bool> ok(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      bool all = !I.contains(k, n) && !J.contains(k, n);
      for (int a = 0; a < I.count && all; ++a)
        for (int b = 0; b < J.count && all; ++b) all = IsForceClosure(o, 0.5, I.at(a, n), J.at(b, n), k);
      ok[static_cast<size_t>(k)] = all;
    }
    int best = 0;
    for (int s = 0; s < n; ++s) {
      int len = 0;
      while (len < n && ok[static_cast<size_t>((s + len) % n)]) ++len;
      best = std::max(best, len);
    }
    EXPECT_EQ(K.count, best);
    for (int c = 0; c < K.count; ++c) EXPECT_TRUE(ok[static_cast<size_t>(K.at(c, n))]);
  }
}

// Every returned grasp is verified; certification really checks: shrinking
// friction below the grasp's needs makes it fail.
TEST(IndependentRegions, CertifiedOnConcaveObjects) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Object o = MakeWobblyStar(160, seed);
    const Partition p = ComputePartition(o, 0.5);
    const auto grasps = FindIndependentRegions(o, 0.5, p, RegionOptions{5, 8});
    for (auto g : grasps) {
      EXPECT_TRUE(g.verified);
      EXPECT_EQ(g.checked_triples, static_cast<long long>(g.I.count) * g.J.count * g.K.count);
      EXPECT_FALSE(CertifyGrasp(o, 0.01, g));
    }
  }
}

// The box certification against the exhaustive one: the same verdict on the
// planned grasps, on grasps grown past their certified size, and on random
// region triples, for convex and concave objects.
TEST(IndependentRegions, BoxCertificationAgreesWithExhaustive) {
  std::mt19937_64 rng(42);
  const std::vector<Object> objects{MakeEllipse(40, 1, 3), MakeEllipse(300, 2, 1), MakeWobblyStar(160, 1),
                                    MakeWobblyStar(240, 2), MakeWobblyStar(400, 3)};
  int verified = 0, refuted = 0;
  long long exact = 0, proven = 0;
  for (const auto& o : objects) {
    const int n = o.size();
    for (double mu : {0.3, 0.6}) {
      std::vector<IndependentRegions> boxes =
          FindIndependentRegions(o, mu, ComputePartition(o, mu), RegionOptions{5, 8});
      const size_t planned = boxes.size();
      for (size_t x = 0; x < planned; ++x) {
        for (int grow = 1; grow <= 3; ++grow) {
          IndependentRegions g = boxes[x];
          g.K = {Wrap(g.K.first - grow, n), std::min(g.K.count + 2 * grow, n / 4)};
          boxes.push_back(g);
          g = boxes[x];
          g.I = {Wrap(g.I.first - grow, n), std::min(g.I.count + grow, n / 4)};
          boxes.push_back(g);
        }
      }
      std::uniform_int_distribution<int> start(0, n - 1), len(1, std::max(2, n / 12));
      for (int t = 0; t < 60; ++t) {
        IndependentRegions g;
        g.I = {start(rng), len(rng)};
        g.J = {Wrap(g.I.first + n / 3, n), len(rng)};
        g.K = {Wrap(g.I.first + 2 * n / 3, n), len(rng)};
        boxes.push_back(g);
      }
      for (IndependentRegions g : boxes) {
        IndependentRegions e = g;
        const bool fast = CertifyGraspByBoxes(o, mu, g);
        ASSERT_EQ(fast, CertifyGrasp(o, mu, e)) << o.name << " mu " << mu << " I " << FormatInterval(g.I, n) << " J "
                                                << FormatInterval(g.J, n) << " K " << FormatInterval(g.K, n);
        if (fast) {
          ++verified;
          EXPECT_EQ(g.checked_triples, static_cast<long long>(g.I.count) * g.J.count * g.K.count);
          EXPECT_LE(g.exact_tests, g.checked_triples);
          exact += g.exact_tests;
          proven += g.checked_triples;
        } else {
          ++refuted;
        }
      }
    }
  }
  EXPECT_GT(verified, 20);
  EXPECT_GT(refuted, 20);
  // The boxes do the work: far fewer exact tests than certified triples.
  EXPECT_LT(exact * 2, proven);
}

TEST(IndependentRegions, InvariantUnderMotionAndShift) {
  const Object e = MakeEllipse(40, 1, 3);
  const auto base = FindIndependentRegions(e, 0.3, ComputePartition(e, 0.3));
  const Object moved = testing::Transformed(e, -1.1, 0.25, {3, 4});
  const auto gm = FindIndependentRegions(moved, 0.3, ComputePartition(moved, 0.3));
  ASSERT_EQ(gm.size(), base.size());
  for (size_t x = 0; x < base.size(); ++x) {
    EXPECT_EQ(gm[x].I, base[x].I);
    EXPECT_EQ(gm[x].J, base[x].J);
    EXPECT_EQ(gm[x].K, base[x].K);
  }
  // A cyclic shift moves the regions with the samples; the best shortest
  // region stays the same.
  const Object shifted = testing::Shifted(e, 9);
  const auto gs = FindIndependentRegions(shifted, 0.3, ComputePartition(shifted, 0.3));
  ASSERT_FALSE(gs.empty());
  EXPECT_EQ(gs[0].min_region, base[0].min_region);
}

}  // namespace
}  // namespace trigrasp
