#include "trigrasp/planner/partition.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/fc_space.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

namespace trigrasp {
namespace {

using testing::MakeWobblyStar;

CyclicInterval Iv(int a, int b, int n) {  // 1-based inclusive, cyclic
  return {a - 1, Wrap(b - a, n) + 1};
}

TEST(Partition, Example1MaximumCellsMatchThePaper) {
  const Object e = MakeEllipse(40, 1, 3);
  const Partition p = ComputePartition(e, 0.3);
  int max_c = 0, max_cells = 0;
  for (const auto& c : p.cells) max_c = std::max(max_c, c.c);
  for (const auto& c : p.cells) max_cells += c.c == max_c;
  EXPECT_EQ(max_c, 4);
  // "There are four different white cells where C = 4" (one half of T_pn).
  EXPECT_EQ(max_cells, 4);
  auto has = [&](CyclicInterval i, CyclicInterval j) {
    for (const auto& c : p.cells)
      if (c.i == i && c.j == j && c.c == 4) return true;
    return false;
  };
  EXPECT_TRUE(has(Iv(12, 18, 40), Iv(4, 10, 40)));
  EXPECT_TRUE(has(Iv(24, 30, 40), Iv(12, 18, 40)));
}

TEST(Partition, RunsTileTheAxis) {
  for (const Object& o : {MakeEllipse(40, 1, 3), MakeWobblyStar(211, 1)}) {
    const Partition p = ComputePartition(o, 0.3);
    std::vector<int> seen(static_cast<size_t>(o.size()), 0);
    for (const auto& r : p.runs)
      for (int k = 0; k < r.count; ++k) ++seen[static_cast<size_t>(r.at(k, o.size()))];
    for (int v : seen) EXPECT_EQ(v, 1);
    EXPECT_EQ(p.cells.size(), p.runs.size() * (p.runs.size() + 1) / 2);
  }
}

TEST(Partition, ConvexCellsAreUniformAndSymmetric) {
  const Object e = MakeEllipse(60, 1.5, 1);
  const Partition p = ComputePartition(e, 0.4);
  const auto dense = ComputeDenseC(e, p);
  const int n = e.size();
  for (const auto& cell : p.cells) {
    for (int a = 0; a < cell.i.count; ++a) {
      for (int b = 0; b < cell.j.count; ++b) {
        const int i = cell.i.at(a, n), j = cell.j.at(b, n);
        if (i == j) continue;
        EXPECT_EQ(dense[static_cast<size_t>(i) * n + j], cell.c) << i + 1 << "," << j + 1;
      }
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) EXPECT_EQ(dense[static_cast<size_t>(i) * n + j], dense[static_cast<size_t>(j) * n + i]);
}

// C of every pair must not change when the object is moved, rotated or
// scaled, and must follow the samples under a cyclic shift or a reversal of
// the index order.
TEST(Partition, InvariantUnderMotionScalingShiftAndReversal) {
  for (const Object& o : {MakeEllipse(40, 1, 3), MakeWobblyStar(157, 4)}) {
    const int n = o.size();
    const auto base = ComputeDenseC(o, ComputePartition(o, 0.3));
    const Object moved = testing::Transformed(o, 0.7, 13.0, {5, -2});
    EXPECT_EQ(ComputeDenseC(moved, ComputePartition(moved, 0.3)), base);
    const int shift = 17;
    const Object shifted = testing::Shifted(o, shift);
    const auto cs = ComputeDenseC(shifted, ComputePartition(shifted, 0.3));
    const Object reversed = testing::Reversed(o);
    const auto cr = ComputeDenseC(reversed, ComputePartition(reversed, 0.3));
    int mismatch_shift = 0, mismatch_rev = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const auto b = base[static_cast<size_t>(i) * n + j];
        mismatch_shift += cs[static_cast<size_t>(Wrap(i - shift, n)) * n + Wrap(j - shift, n)] != b;
        mismatch_rev += cr[static_cast<size_t>(n - 1 - i) * n + (n - 1 - j)] != b;
      }
    }
    EXPECT_EQ(mismatch_shift, 0) << o.name;
    EXPECT_EQ(mismatch_rev, 0) << o.name;
  }
}

// Lemma 1 with Proposition 1: every sample of the region gives force closure
// with the pair, checked by the exact test.
TEST(Partition, Lemma1RegionIsForceClosure) {
  for (const Object& o : {MakeEllipse(40, 1, 3), MakeWobblyStar(120, 2)}) {
    const FcEvaluator fc(o, 0.3);
    long long members = 0;
    for (int i = 0; i < o.size(); i += 3) {
      for (int j = 1; j < o.size(); j += 4) {
        for (Primitive ci : {Primitive::kRight, Primitive::kLeft}) {
          for (Primitive cj : {Primitive::kRight, Primitive::kLeft}) {
            const auto region = Lemma1Region(o, 0.3, i, j, ci, cj);
            for (int k = 0; k < o.size(); ++k) {
              if (!region[static_cast<size_t>(k)]) continue;
              ++members;
              EXPECT_TRUE(fc(i, j, k)) << o.name << " " << i + 1 << "," << j + 1 << "," << k + 1;
            }
          }
        }
      }
    }
    EXPECT_GT(members, 100) << o.name;
  }
}

// The odd classification is a continuous-boundary statement; on a finely
// sampled convex object its pairs should nearly always admit a sampled third
// contact (brute force), and most admitting pairs should be found.
TEST(Partition, OddPairsAdmitAThirdContactOnAFineEllipse) {
  const Object e = MakeEllipse(120, 1, 2);
  const double mu = 0.3;
  const Partition p = ComputePartition(e, mu);
  const auto dense = ComputeDenseC(e, p);
  const FcSpace space = ComputeFcSpace(e, mu, 2);
  long long marked = 0, sound = 0, admitting = 0, found = 0;
  for (int i = 0; i < e.size(); ++i) {
    for (int j = i + 1; j < e.size(); ++j) {
      const bool c = dense[static_cast<size_t>(i) * e.size() + j] > 0;
      marked += c;
      sound += c && space.admits(i, j);
      admitting += space.admits(i, j);
      found += c && space.admits(i, j);
    }
  }
  ASSERT_GT(marked, 0);
  EXPECT_GE(static_cast<double>(sound) / marked, 0.99);
  EXPECT_GE(static_cast<double>(found) / admitting, 0.5);
}

void ExpectSamePartition(const Partition& a, const Partition& b, const std::string& what) {
  ASSERT_EQ(a.n, b.n) << what;
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < a.n; ++i) {
      const auto& x = a.pno[static_cast<size_t>(c)][static_cast<size_t>(i)];
      const auto& y = b.pno[static_cast<size_t>(c)][static_cast<size_t>(i)];
      ASSERT_EQ(x.size(), y.size()) << what << " primitive " << c << " sample " << i + 1;
      for (size_t k = 0; k < x.size(); ++k) {
        EXPECT_EQ(x[k].u, y[k].u) << what << " sample " << i + 1;
        EXPECT_EQ(x[k].t, y[k].t) << what << " sample " << i + 1;
        EXPECT_EQ(x[k].sign, y[k].sign) << what << " sample " << i + 1;
      }
    }
  }
  EXPECT_EQ(a.runs, b.runs) << what;
  ASSERT_EQ(a.cells.size(), b.cells.size()) << what;
  for (size_t k = 0; k < a.cells.size(); ++k) {
    EXPECT_EQ(a.cells[k].i, b.cells[k].i) << what;
    EXPECT_EQ(a.cells[k].j, b.cells[k].j) << what;
    EXPECT_EQ(a.cells[k].c, b.cells[k].c) << what;
  }
}

// The indexed PNO search against the paper's scan of every edge: the same
// points, runs and cells, on convex and concave objects, either orientation,
// shifted, and with a boundary that has straight (flat-normal) stretches.
TEST(Partition, IndexedSearchMatchesTheFullScan) {
  std::vector<Object> objects{MakeEllipse(40, 1, 3),  MakeEllipse(401, 2, 1), MakeDisc(64, 1.0),
                              MakeWobblyStar(211, 1), MakeWobblyStar(500, 6), MakeWobblyStar(97, 9)};
  objects.push_back(testing::Reversed(objects[3]));
  objects.push_back(testing::Shifted(objects[4], 123));
  objects.push_back(testing::Transformed(objects[5], 2.5, 0.01, {3, 3}));
  // A square with 10 samples per side: zero turn along the sides.
  std::vector<Eigen::Vector2d> square;
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 10; ++k) {
      const double f = k / 10.0;
      const Eigen::Vector2d corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      square.emplace_back(corners[side] + f * (corners[(side + 1) % 4] - corners[side]));
    }
  }
  objects.push_back(MakeObject(square, std::nullopt, "square"));
  for (double mu : {0.2, 0.5}) {
    for (const auto& o : objects) {
      ExpectSamePartition(ComputePartition(o, mu), ComputePartitionReference(o, mu), o.name);
    }
  }
}

// A boundary with a turn-back at every sample makes runs^2 cells; the limit
// turns that into an error that names the cause.
TEST(Partition, TooManyCellsIsAnError) {
  const Object star = MakeWobblyStar(400, 5);
  const Partition full = ComputePartition(star, 0.3);
  ASSERT_GT(full.cells.size(), 10u);
  try {
    (void)ComputePartition(star, 0.3, PartitionOptions{10});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cells"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("runs"), std::string::npos) << e.what();
  }
}

TEST(Partition, RejectsBadFriction) {
  EXPECT_THROW(ComputePartition(MakeEllipse(40, 1, 3), 0.0), InputError);
  EXPECT_THROW(ComputePartition(MakeEllipse(40, 1, 3), std::nan("")), InputError);
}

}  // namespace
}  // namespace trigrasp
