#include "trigrasp/planner/fc_space.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

namespace trigrasp {
namespace {

TEST(FcSpace, CountsMatchADirectEnumerationOfOrderedTriples) {
  const Object o = testing::MakeWobblyStar(48, 3);
  const int n = o.size();
  const FcSpace s = ComputeFcSpace(o, 0.4, 1);
  long long ordered = 0;
  std::vector<int> thirds(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        if (i == j || j == k || i == k || !IsForceClosure(o, 0.4, i, j, k)) continue;
        ++ordered;
        ++thirds[static_cast<size_t>(i) * n + j];
      }
    }
  }
  EXPECT_EQ(s.fc_triples * 6, ordered);
  EXPECT_EQ(s.triples, 48LL * 47 * 46 / 6);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      EXPECT_EQ(s.pair_thirds[static_cast<size_t>(i) * n + j], thirds[static_cast<size_t>(i) * n + j]);
}

TEST(FcSpace, SameResultForAnyThreadCount) {
  const Object e = MakeEllipse(70, 1, 3);
  const FcSpace a = ComputeFcSpace(e, 0.3, 1);
  const FcSpace b = ComputeFcSpace(e, 0.3, 2);
  const FcSpace c = ComputeFcSpace(e, 0.3, 5);
  EXPECT_EQ(a.pair_thirds, b.pair_thirds);
  EXPECT_EQ(a.pair_thirds, c.pair_thirds);
  EXPECT_EQ(a.fc_triples, c.fc_triples);
  EXPECT_EQ(a.pairs_admitting, b.pairs_admitting);
  EXPECT_GT(a.fc_triples, 0);
}

TEST(FcSpace, RejectsBadArguments) {
  EXPECT_THROW(ComputeFcSpace(MakeEllipse(40, 1, 3), 0.3, 0), InputError);
  EXPECT_THROW(ComputeFcSpace(MakeEllipse(40, 1, 3), -1.0, 1), InputError);
}

}  // namespace
}  // namespace trigrasp
