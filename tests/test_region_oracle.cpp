// Tests of region_oracle.hpp: the brute-force optimum of independent regions
// against a naive enumeration of every box, on random symmetric predicates
// and on predicates whose optimum is known in closed form.

#include "trigrasp/planner/region_oracle.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <set>
#include <vector>

namespace trigrasp {
namespace {

using Pred = std::function<bool(int, int, int)>;
using Mask = std::uint32_t;

Mask RunMask(const CyclicInterval& run, int n) {  // n <= 32
  Mask m = 0;
  for (int t = 0; t < run.count; ++t) m |= Mask{1} << run.at(t, n);
  return m;
}

// An unordered triple of disjoint runs, as the sorted masks of its runs.
using Box = std::array<Mask, 3>;
Box Sorted(Mask a, Mask b, Mask c) {
  Box box{a, b, c};
  std::sort(box.begin(), box.end());
  return box;
}

struct NaiveOptimum {
  int min_region = 0;
  int total = 0;
  long long ordered_boxes = 0;  // every permutation of I, J, K counted
  std::set<Box> boxes;          // the optimal boxes, unordered
};

// Every ordered triple of non-empty runs, disjoint, with every triple checked
// directly: shares nothing with the oracle but the problem statement.
NaiveOptimum Naive(int n, const Pred& pred) {
  std::vector<CyclicInterval> runs;
  for (int first = 0; first < n; ++first)
    for (int count = 1; count <= n; ++count) runs.push_back({first, count});
  std::vector<Mask> masks;
  masks.reserve(runs.size());
  for (const auto& r : runs) masks.push_back(RunMask(r, n));
  auto all_pass = [&](const CyclicInterval& I, const CyclicInterval& J, const CyclicInterval& K) {
    for (int a = 0; a < I.count; ++a) {
      for (int b = 0; b < J.count; ++b) {
        for (int c = 0; c < K.count; ++c)
          if (!pred(I.at(a, n), J.at(b, n), K.at(c, n))) return false;
      }
    }
    return true;
  };
  NaiveOptimum best;
  for (size_t x = 0; x < runs.size(); ++x) {
    for (size_t y = 0; y < runs.size(); ++y) {
      if (masks[x] & masks[y]) continue;
      for (size_t z = 0; z < runs.size(); ++z) {
        if ((masks[x] | masks[y]) & masks[z]) continue;
        const int mn = std::min({runs[x].count, runs[y].count, runs[z].count});
        const int total = runs[x].count + runs[y].count + runs[z].count;
        if (mn < best.min_region || (mn == best.min_region && total < best.total)) continue;
        if (!all_pass(runs[x], runs[y], runs[z])) continue;
        if (mn > best.min_region || total > best.total) {
          best.min_region = mn;
          best.total = total;
          best.ordered_boxes = 0;
          best.boxes.clear();
        }
        ++best.ordered_boxes;
        best.boxes.insert(Sorted(masks[x], masks[y], masks[z]));
      }
    }
  }
  return best;
}

// A random symmetric predicate: one draw per unordered triple.
Pred RandomSymmetric(int n, double p_pass, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution pass(p_pass);
  auto table = std::make_shared<std::vector<char>>(static_cast<size_t>(n) * n * n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) (*table)[(static_cast<size_t>(i) * n + j) * n + k] = pass(rng);
  }
  return [n, table](int i, int j, int k) {
    std::array<int, 3> s{i, j, k};
    std::sort(s.begin(), s.end());
    return (*table)[(static_cast<size_t>(s[0]) * n + s[1]) * n + s[2]] != 0;
  };
}

// Triples spread around the circle pass (every cyclic gap between the sorted
// samples at least gap), with a few random flips: larger passing boxes than
// independent draws give.
Pred SpreadWithFlips(int n, int gap, double p_flip, std::uint64_t seed) {
  const Pred flips = RandomSymmetric(n, 1.0 - p_flip, seed);
  return [n, gap, flips](int i, int j, int k) {
    std::array<int, 3> s{i, j, k};
    std::sort(s.begin(), s.end());
    const bool spread = s[1] - s[0] >= gap && s[2] - s[1] >= gap && s[0] + n - s[2] >= gap;
    return spread == flips(i, j, k);
  };
}

// The oracle's answer is self-consistent: its triple is disjoint, passes on
// every triple, and has the lengths it reports.
void ExpectConsistent(int n, const Pred& pred, const RegionOptimum& opt) {
  if (opt.min_region == 0) {
    EXPECT_EQ(opt.total, 0);
    EXPECT_EQ(opt.boxes, 0);
    return;
  }
  const auto& [I, J, K] = opt.regions;
  EXPECT_EQ(std::min({I.count, J.count, K.count}), opt.min_region);
  EXPECT_EQ(I.count + J.count + K.count, opt.total);
  EXPECT_LT(I.first, J.first);
  EXPECT_LT(J.first, K.first);
  std::vector<int> owners(static_cast<size_t>(n), 0);  // any n, unlike Mask
  for (const auto& r : opt.regions)
    for (int t = 0; t < r.count; ++t) ++owners[static_cast<size_t>(r.at(t, n))];
  EXPECT_LE(*std::max_element(owners.begin(), owners.end()), 1);
  for (int a = 0; a < I.count; ++a) {
    for (int b = 0; b < J.count; ++b)
      for (int c = 0; c < K.count; ++c) ASSERT_TRUE(pred(I.at(a, n), J.at(b, n), K.at(c, n)));
  }
  EXPECT_GE(opt.boxes, 1);
}

void ExpectMatchesNaive(int n, const Pred& pred) {
  const RegionOptimum opt = BruteForceOptimalRegions(n, pred);
  const NaiveOptimum naive = Naive(n, pred);
  ASSERT_EQ(opt.min_region, naive.min_region);
  ASSERT_EQ(opt.total, naive.total);
  // Disjoint non-empty runs are distinct, so each unordered box is counted
  // once per permutation.
  EXPECT_EQ(naive.ordered_boxes % 6, 0);
  EXPECT_EQ(static_cast<size_t>(naive.ordered_boxes / 6), naive.boxes.size());
  EXPECT_EQ(opt.boxes, static_cast<long long>(naive.boxes.size()));
  ExpectConsistent(n, pred, opt);
  if (opt.min_region > 0) {
    const auto& r = opt.regions;
    EXPECT_TRUE(naive.boxes.count(Sorted(RunMask(r[0], n), RunMask(r[1], n), RunMask(r[2], n))));
  }
}

TEST(RegionOracle, MatchesNaiveOnRandomSymmetricPredicates) {
  int nonzero = 0, ties = 0;
  for (int n = 3; n <= 12; ++n) {
    for (double p : {0.3, 0.7, 0.9, 0.97}) {
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        SCOPED_TRACE(::testing::Message() << "n=" << n << " p=" << p << " seed=" << seed);
        const Pred pred = RandomSymmetric(n, p, 1000 * n + seed + static_cast<std::uint64_t>(p * 100) * 7);
        ExpectMatchesNaive(n, pred);
        const NaiveOptimum naive = Naive(n, pred);
        nonzero += naive.min_region > 0;
        ties += naive.boxes.size() > 1;
      }
    }
  }
  // The draws exercise both answers and ties (so the test could fail).
  EXPECT_GT(nonzero, 100);
  EXPECT_GT(ties, 20);
}

TEST(RegionOracle, MatchesNaiveOnSpreadPredicates) {
  int large = 0;
  for (int n = 6; n <= 16; ++n) {
    for (int gap = 1; gap <= n / 3; ++gap) {
      for (double flip : {0.0, 0.02, 0.08}) {
        for (std::uint64_t seed = 1; seed <= 2; ++seed) {
          SCOPED_TRACE(::testing::Message() << "n=" << n << " gap=" << gap << " flip=" << flip << " seed=" << seed);
          const Pred pred = SpreadWithFlips(n, gap, flip, 77 * n + 5 * gap + seed);
          ExpectMatchesNaive(n, pred);
          large += BruteForceOptimalRegions(n, pred).min_region >= 2;
        }
      }
    }
  }
  EXPECT_GT(large, 10);
}

TEST(RegionOracle, MatchesNaiveOnSmallEllipses) {
  for (int n : {12, 16}) {
    const Object e = MakeEllipse(n, 1, 2);
    for (double mu : {0.2, 0.5, 1.0}) {
      SCOPED_TRACE(::testing::Message() << "n=" << n << " mu=" << mu);
      const FcEvaluator fc(e, mu);
      ExpectMatchesNaive(n, [&](int i, int j, int k) { return fc(i, j, k); });
    }
  }
}

TEST(RegionOracle, EverythingPassing) {
  // Three runs cover the circle: shortest floor(n / 3), all n samples used,
  // and the boxes are the ways to cut the circle into three such runs.
  for (int n : {3, 4, 5, 9, 10, 11, 60, 200}) {
    SCOPED_TRACE(n);
    const RegionOptimum opt = BruteForceOptimalRegions(n, [](int, int, int) { return true; });
    EXPECT_EQ(opt.min_region, n / 3);
    EXPECT_EQ(opt.total, n);
    // Cut points: n choices of the first cut, lengths (a, b, c) with
    // a + b + c = n, each >= n / 3; every cyclic rotation counted once per
    // box, so boxes = n * (compositions) / 3.
    const int m = n / 3, slack = n - 3 * m;
    long long compositions = 0;
    for (int a = 0; a <= slack; ++a) compositions += slack - a + 1;
    EXPECT_EQ(opt.boxes, n * compositions / 3);
  }
}

TEST(RegionOracle, NothingPassing) {
  const RegionOptimum opt = BruteForceOptimalRegions(50, [](int, int, int) { return false; });
  EXPECT_EQ(opt.min_region, 0);
  EXPECT_EQ(opt.total, 0);
  EXPECT_EQ(opt.boxes, 0);
}

TEST(RegionOracle, ThreeSectors) {
  // Triples with one sample in each of three fixed arcs pass: the optimum is
  // the arcs themselves, wherever they start (also wrapping past n).
  const int n = 90;
  for (int offset : {0, 17, 80}) {
    SCOPED_TRACE(offset);
    auto sector = [&](int i) { return Wrap(i - offset, n) < 20 ? 0 : Wrap(i - offset, n) < 50 ? 1 : 2; };
    const Pred pred = [&](int i, int j, int k) {
      return sector(i) != sector(j) && sector(j) != sector(k) && sector(i) != sector(k);
    };
    const RegionOptimum opt = BruteForceOptimalRegions(n, pred);
    EXPECT_EQ(opt.min_region, 20);
    EXPECT_EQ(opt.total, 90);
    EXPECT_EQ(opt.boxes, 1);
    ExpectConsistent(n, pred, opt);
  }
}

TEST(RegionOracle, RejectsBadSizes) {
  const Pred yes = [](int, int, int) { return true; };
  EXPECT_THROW(BruteForceOptimalRegions(2, yes), InputError);
  EXPECT_THROW(BruteForceOptimalRegions(401, yes), InputError);
}

}  // namespace
}  // namespace trigrasp
