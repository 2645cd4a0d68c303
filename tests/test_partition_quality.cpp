// Tests of partition_quality.hpp: soundness, completeness and the per-cell
// comparison, checked against an independent count on small objects, and
// the properties observed on them.

#include "trigrasp/planner/partition_quality.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace trigrasp {
namespace {

struct Case {
  std::string name;
  Object object;
  bool convex;
};

std::vector<Case> SmallObjects() {
  return {
      {"ellipse40", MakeEllipse(40, 1.0, 3.0), true},
      {"oval36", SampleFourierCurve(RandomFourierCurve(11, 3, 0.03, 1.4), 36, "oval36"), true},
      {"blob48", SampleFourierCurve(RandomFourierCurve(5, 5, 0.45, 1.4), 48, "blob48"), false},
      {"star60", SampleFourierCurve(StarCurve(5, 0.15), 60, "star60"), false},
      {"kidney50", SampleFourierCurve(KidneyCurve(0.22), 50, "kidney50"), false},
  };
}

// The counts of PartitionQuality from scratch: brute force with the plain
// exact test on contact triples (not FcEvaluator), C from PairIndexC, and
// the cell of each pair found by scanning the cells.
struct Oracle {
  long long marked = 0, admitting = 0, sound = 0, cell_mismatch = 0, cell_marked = 0, cell_sound = 0;
  std::vector<std::pair<int, int>> wrong;
};

Oracle Count(const Object& o, double mu, const Partition& part) {
  const int n = o.size();
  Oracle r;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      bool admits = false;
      for (int k = 0; k < n && !admits; ++k) {
        if (k != i && k != j)
          admits = IsForceClosure(Triple{SampleContact(o, i), SampleContact(o, j), SampleContact(o, k)}, mu);
      }
      const int c = PairIndexC(o, part, i, j);
      int cell_c = -1, holders = 0;
      for (const Cell& cell : part.cells) {
        if ((cell.i.contains(i, n) && cell.j.contains(j, n)) || (cell.i.contains(j, n) && cell.j.contains(i, n))) {
          cell_c = cell.c;
          ++holders;
        }
      }
      EXPECT_EQ(holders, 1) << "pair " << i + 1 << ", " << j + 1;
      r.admitting += admits;
      if (c >= 1) {
        ++r.marked;
        r.sound += admits;
        if (!admits) r.wrong.emplace_back(i, j);
      }
      if (cell_c >= 1) {
        ++r.cell_marked;
        r.cell_sound += admits;
      }
      r.cell_mismatch += c != cell_c;
    }
  }
  return r;
}

TEST(PartitionQuality, AgreesWithAnIndependentCount) {
  for (const auto& s : SmallObjects()) {
    for (double mu : {0.3, 0.5}) {
      SCOPED_TRACE(s.name + " mu=" + std::to_string(mu));
      const PartitionQuality q = MeasurePartitionQuality(s.object, mu, 2);
      const Oracle r = Count(s.object, mu, ComputePartition(s.object, mu));
      const long long n = s.object.size();
      EXPECT_EQ(q.pairs, n * (n - 1) / 2);
      EXPECT_EQ(q.marked, r.marked);
      EXPECT_EQ(q.admitting, r.admitting);
      EXPECT_EQ(q.marked_sound, r.sound);
      EXPECT_EQ(q.cell_marked, r.cell_marked);
      EXPECT_EQ(q.cell_marked_sound, r.cell_sound);
      EXPECT_EQ(q.cell_mismatch, r.cell_mismatch);
      ASSERT_EQ(q.wrong.size(), r.wrong.size());
      for (size_t k = 0; k < r.wrong.size(); ++k) {
        EXPECT_EQ(q.wrong[k].i, r.wrong[k].first);
        EXPECT_EQ(q.wrong[k].j, r.wrong[k].second);
        EXPECT_GE(q.wrong[k].c, 1);
        EXPECT_EQ(q.wrong[k].thirds, 0);
      }
      EXPECT_DOUBLE_EQ(q.soundness, r.marked ? static_cast<double>(r.sound) / r.marked : 1.0);
      EXPECT_DOUBLE_EQ(q.completeness, r.admitting ? static_cast<double>(r.sound) / r.admitting : 1.0);
      // The measurement does not depend on the thread count.
      const PartitionQuality q1 = MeasurePartitionQuality(s.object, mu, 1);
      EXPECT_EQ(q1.marked_sound, q.marked_sound);
      EXPECT_EQ(q1.admitting, q.admitting);
    }
  }
}

// Observed on these smooth objects with exact normals (not a requirement of
// the method on every object: see results/partition_quality for a sampled
// silhouette where two pairs are marked whose third contact falls between
// samples): every pair with C >= 1 admits a third sample.
TEST(PartitionQuality, EveryMarkedPairAdmitsAThirdContactOnSmoothObjects) {
  for (const auto& s : SmallObjects()) {
    for (double mu : {0.3, 0.5}) {
      SCOPED_TRACE(s.name + " mu=" + std::to_string(mu));
      const PartitionQuality q = MeasurePartitionQuality(s.object, mu, 2);
      EXPECT_GT(q.marked, 0);
      EXPECT_TRUE(q.wrong.empty()) << q.wrong.size() << " pairs, first (" << q.wrong[0].i + 1 << ", "
                                   << q.wrong[0].j + 1 << ")";
      EXPECT_EQ(q.soundness, 1.0);
    }
  }
}

// On convex objects one C per cell stands for all its pairs (partition.hpp).
TEST(PartitionQuality, CellCEqualsPairCOnConvexObjects) {
  for (const auto& s : SmallObjects()) {
    if (!s.convex) continue;
    SCOPED_TRACE(s.name);
    EXPECT_EQ(CountReflexVertices(s.object.points), 0);
    EXPECT_EQ(MeasurePartitionQuality(s.object, 0.3, 1).cell_mismatch, 0);
  }
}

TEST(PartitionQuality, ExpandCellCCoversEveryPairOnce) {
  const Object o = MakeEllipse(40, 1.0, 3.0);
  const Partition part = ComputePartition(o, 0.3);
  const auto cell_c = ExpandCellC(part);
  ASSERT_EQ(cell_c.size(), 1600u);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(cell_c[static_cast<size_t>(i) * 41], 0);
    for (int j = 0; j < 40; ++j)
      EXPECT_EQ(cell_c[static_cast<size_t>(i) * 40 + j], cell_c[static_cast<size_t>(j) * 40 + i]);
  }
  Partition broken = part;
  broken.cells.pop_back();
  EXPECT_THROW(ExpandCellC(broken), InputError);
}

}  // namespace
}  // namespace trigrasp
