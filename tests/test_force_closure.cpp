#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <random>

namespace trigrasp {
namespace {

TEST(ForceClosure, ExactAndProp1AgreeOnRandomTriples) {
  std::mt19937_64 rng(7);
  const Object e = MakeEllipse(97, 1, 3);
  int disagree = 0, fc = 0;
  for (double mu : {0.1, 0.3, 0.6}) {
    std::uniform_int_distribution<int> pick(0, e.size() - 1);
    for (int t = 0; t < 20000; ++t) {
      const int i = pick(rng), j = pick(rng), k = pick(rng);
      if (i == j || j == k || i == k) continue;
      const Triple tr{SampleContact(e, i), SampleContact(e, j), SampleContact(e, k)};
      const bool a = IsForceClosure(tr, mu), b = IsForceClosureProp1(tr, mu);
      fc += a;
      if (a != b) ++disagree;
    }
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_GT(fc, 1000);
}

}  // namespace
}  // namespace trigrasp
