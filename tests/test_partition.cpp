#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

namespace trigrasp {
namespace {

CyclicInterval Iv(int a, int b, int n) {  // 1-based inclusive, cyclic
  return {a - 1, Wrap(b - a, n) + 1};
}

TEST(Example1, MaximumCellsMatchThePaper) {
  const Object e = MakeEllipse(40, 1, 3);
  const Partition p = ComputePartition(e, 0.3);
  int max_c = 0;
  for (const auto& c : p.cells) max_c = std::max(max_c, c.c);
  EXPECT_EQ(max_c, 4);
  auto has = [&](CyclicInterval i, CyclicInterval j) {
    for (const auto& c : p.cells)
      if (c.i == i && c.j == j && c.c == 4) return true;
    return false;
  };
  EXPECT_TRUE(has(Iv(12, 18, 40), Iv(4, 10, 40)));
  EXPECT_TRUE(has(Iv(24, 30, 40), Iv(12, 18, 40)));
}

TEST(Example1, Algorithm2MatchesThePaper) {
  const Object e = MakeEllipse(40, 1, 3);
  const Partition p = ComputePartition(e, 0.3);
  auto cell_of = [&](CyclicInterval i, CyclicInterval j) {
    for (size_t x = 0; x < p.cells.size(); ++x)
      if (p.cells[x].i == i && p.cells[x].j == j) return static_cast<int>(x);
    return -1;
  };
  Grasp g1 = GrowRegions(e, 0.3, p, cell_of(Iv(12, 18, 40), Iv(4, 10, 40)));
  EXPECT_EQ(g1.I, Iv(12, 18, 40));
  EXPECT_EQ(g1.J, Iv(4, 10, 40));
  EXPECT_EQ(g1.K, Iv(31, 31, 40));
  Grasp g2 = GrowRegions(e, 0.3, p, cell_of(Iv(24, 30, 40), Iv(12, 18, 40)));
  EXPECT_EQ(g2.I, Iv(24, 29, 40));
  EXPECT_EQ(g2.J, Iv(13, 18, 40));
  EXPECT_EQ(g2.K, Iv(39, 3, 40));
  EXPECT_TRUE(CertifyGrasp(e, 0.3, g2));
  auto grasps = FindIndependentRegions(e, 0.3, p);
  ASSERT_FALSE(grasps.empty());
  EXPECT_EQ(grasps[0].min_region, 5);
}

}  // namespace
}  // namespace trigrasp
