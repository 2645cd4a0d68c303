// The planner interface: both planners through MakeRegionPlanner, the paper's
// Example 1 through it, the optimal planner's grasps certified and
// different, the margin's guarantee, and the budget's gap.
#include "trigrasp/planner/region_planner.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/optimal_regions.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <regex>

namespace trigrasp {
namespace {

using testing::MakeWobblyStar;

CyclicInterval Iv(int a, int b, int n) { return {a - 1, Wrap(b - a, n) + 1}; }

// Every triple of the grasp passes the predicate (exhaustive).
bool AllTriplesPass(const GraspPredicate& pred, const IndependentRegions& g) {
  const int n = pred.size();
  for (int a = 0; a < g.I.count; ++a) {
    for (int b = 0; b < g.J.count; ++b) {
      for (int c = 0; c < g.K.count; ++c)
        if (!pred(g.I.at(a, n), g.J.at(b, n), g.K.at(c, n))) return false;
    }
  }
  return true;
}

TEST(RegionPlanner, UnknownMethodIsNamed) {
  try {
    MakeRegionPlanner("greedy");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(
        std::regex_search(e.what(), std::regex("unknown planning method 'greedy' \\(known: optimal, paper\\)")));
  }
  EXPECT_EQ(RegionPlannerNames().front(), "optimal");
}

TEST(RegionPlanner, PaperPlannerGivesExample1) {
  const Object e = MakeEllipse(40, 1, 3);
  const Plan plan = MakeRegionPlanner("paper")->Run(e, 0.3, PlannerOptions{});
  ASSERT_TRUE(plan.partition.has_value());
  ASSERT_FALSE(plan.grasps.empty());
  EXPECT_EQ(plan.grasps[0].I, Iv(24, 29, 40));
  EXPECT_EQ(plan.grasps[0].J, Iv(13, 18, 40));
  EXPECT_EQ(plan.grasps[0].K, Iv(39, 3, 40));
}

TEST(RegionPlanner, ZeroGraspsStopsAfterThePartition) {
  const Object e = MakeEllipse(40, 1, 3);
  PlannerOptions o;
  o.max_grasps = 0;
  for (const std::string& m : RegionPlannerNames()) {
    const Plan plan = MakeRegionPlanner(m)->Run(e, 0.3, o);
    EXPECT_TRUE(plan.partition.has_value()) << m;
    EXPECT_TRUE(plan.grasps.empty()) << m;
  }
}

TEST(RegionPlanner, OptimalGraspsAreCertifiedDifferentAndAtLeastThePapers) {
  for (const Object& o : {MakeEllipse(40, 1, 3), MakeWobblyStar(90, 5)}) {
    for (double mu : {0.3, 0.6}) {
      SCOPED_TRACE(o.name + " mu " + std::to_string(mu));
      const Plan optimal = MakeRegionPlanner("optimal")->Run(o, mu, PlannerOptions{});
      const Plan paper = MakeRegionPlanner("paper")->Run(o, mu, PlannerOptions{});
      ASSERT_FALSE(optimal.grasps.empty());
      EXPECT_EQ(optimal.upper_bound, optimal.grasps[0].min_region);  // proven: no budget limit hit
      const GraspPredicate pred(o, mu);
      for (size_t a = 0; a < optimal.grasps.size(); ++a) {
        const IndependentRegions& g = optimal.grasps[a];
        EXPECT_TRUE(g.verified);
        EXPECT_TRUE(AllTriplesPass(pred, g));
        EXPECT_FALSE(g.I.contains(g.J.first, o.size()) || g.J.contains(g.I.first, o.size()));
        for (size_t b = 0; b < a; ++b) EXPECT_FALSE(GraspsOverlap(optimal.grasps[a], optimal.grasps[b], o.size()));
        if (a > 0) {
          EXPECT_LE(g.min_region, optimal.grasps[a - 1].min_region);
        }
      }
      // The paper's grasps are candidates of the optimal search.
      if (!paper.grasps.empty()) {
        EXPECT_GE(optimal.grasps[0].min_region, paper.grasps[0].min_region);
      }
    }
  }
}

// The arc certificates run beside the search on other workers: the plan
// (regions, arcs, bound) is the same for every thread count, in both
// planners and, for the optimal one, also above the exact search's size
// (1200 points, where the start boxes grow on separate workers); a thread
// count below 0 is refused.
TEST(RegionPlanner, ThePlanDoesNotDependOnTheThreadCount) {
  const Object star = MakeWobblyStar(150, 4);
  const Object large = MakeWobblyStar(1200, 4);
  std::vector<std::pair<const Object*, std::string>> cases;
  for (const std::string& m : RegionPlannerNames()) cases.emplace_back(&star, m);
  cases.emplace_back(&large, "optimal");
  for (const auto& [o, m] : cases) {
    PlannerOptions one;
    one.threads = 1;
    const Plan base = MakeRegionPlanner(m)->Run(*o, 0.4, one);
    ASSERT_FALSE(base.grasps.empty()) << m;
    for (int threads : {2, 3, 0}) {
      PlannerOptions many;
      many.threads = threads;
      const Plan p = MakeRegionPlanner(m)->Run(*o, 0.4, many);
      SCOPED_TRACE(m + " N = " + std::to_string(o->size()) + " threads " + std::to_string(threads));
      ASSERT_EQ(p.grasps.size(), base.grasps.size());
      EXPECT_EQ(p.upper_bound, base.upper_bound);
      for (size_t g = 0; g < p.grasps.size(); ++g) {
        EXPECT_EQ(p.grasps[g].I, base.grasps[g].I);
        EXPECT_EQ(p.grasps[g].J, base.grasps[g].J);
        EXPECT_EQ(p.grasps[g].K, base.grasps[g].K);
        EXPECT_EQ(p.grasps[g].arcs_certified, base.grasps[g].arcs_certified);
        for (size_t f = 0; f < 3; ++f) {
          EXPECT_EQ(p.grasps[g].arcs[f].begin, base.grasps[g].arcs[f].begin);
          EXPECT_EQ(p.grasps[g].arcs[f].length, base.grasps[g].arcs[f].length);
        }
      }
    }
  }
  PlannerOptions bad;
  bad.threads = -1;
  EXPECT_THROW(MakeRegionPlanner("optimal")->Run(star, 0.4, bad), InputError);
}

// The predicate's own soundness is in test_margin.cpp; here the plan.
TEST(RegionPlanner, AMarginPlanPassesTheMarginEverywhere) {
  const Object o = MakeWobblyStar(80, 9);
  const double mu = 0.5, q = 0.05;
  const GraspPredicate pred(o, mu, q);
  // A plan with the margin: every triple of every grasp passes it.
  PlannerOptions options;
  options.min_quality = q;
  const Plan plan = MakeRegionPlanner("optimal")->Run(o, mu, options);
  ASSERT_FALSE(plan.grasps.empty());
  for (const IndependentRegions& g : plan.grasps) EXPECT_TRUE(AllTriplesPass(pred, g));
  // The margin only shrinks the regions.
  const Plan plain = MakeRegionPlanner("optimal")->Run(o, mu, PlannerOptions{});
  EXPECT_LE(plan.grasps[0].min_region, plain.grasps[0].min_region);
}

TEST(RegionPlanner, ABudgetGivesACertifiedGraspAndItsGap) {
  // Above the exact search's size each start box's search has the budget.
  const Object o = MakeWobblyStar(OptimalRegionOptions{}.exact_max_points + 88, 3);
  const GraspPredicate pred(o, 0.5);
  PlannerOptions tight;
  tight.max_grasps = 1;
  tight.node_budget = 300;
  const Plan limited = MakeRegionPlanner("optimal")->Run(o, 0.5, tight);
  PlannerOptions free;
  free.max_grasps = 1;
  free.node_budget = 0;
  const Plan unlimited = MakeRegionPlanner("optimal")->Run(o, 0.5, free);
  ASSERT_FALSE(unlimited.grasps.empty());
  ASSERT_FALSE(limited.grasps.empty());
  EXPECT_TRUE(AllTriplesPass(pred, limited.grasps[0]));
  EXPECT_TRUE(AllTriplesPass(pred, unlimited.grasps[0]));
  // The bound is proven, so it holds every certified grasp.
  EXPECT_GE(limited.upper_bound, unlimited.grasps[0].min_region);
  EXPECT_GE(unlimited.upper_bound, limited.grasps[0].min_region);
  EXPECT_LT(limited.nodes, unlimited.nodes);
}

TEST(RegionPlanner, TheExactSearchTakesNoBudgetAndIsTheOptimum) {
  // Up to the exact search's size the sample cube answers every box: a
  // budget that would stop the block certifier early changes nothing.
  const Object o = MakeWobblyStar(120, 3);
  PlannerOptions tight;
  tight.node_budget = 300;
  const Plan limited = MakeRegionPlanner("optimal")->Run(o, 0.5, tight);
  PlannerOptions free;
  free.node_budget = 0;
  const Plan unlimited = MakeRegionPlanner("optimal")->Run(o, 0.5, free);
  ASSERT_FALSE(unlimited.grasps.empty());
  EXPECT_EQ(unlimited.upper_bound, unlimited.grasps[0].min_region);
  EXPECT_EQ(limited.upper_bound, unlimited.upper_bound);
  ASSERT_EQ(limited.grasps.size(), unlimited.grasps.size());
  for (size_t g = 0; g < limited.grasps.size(); ++g) {
    EXPECT_EQ(limited.grasps[g].I, unlimited.grasps[g].I);
    EXPECT_EQ(limited.grasps[g].J, unlimited.grasps[g].J);
    EXPECT_EQ(limited.grasps[g].K, unlimited.grasps[g].K);
  }
}

TEST(RegionPlanner, RegionsOverlapUpToAPermutation) {
  const int n = 30;
  const std::array<CyclicInterval, 3> a = {Iv(1, 5, n), Iv(10, 14, n), Iv(20, 24, n)};
  const std::array<CyclicInterval, 3> rotated = {Iv(21, 22, n), Iv(3, 4, n), Iv(12, 13, n)};
  const std::array<CyclicInterval, 3> apart = {Iv(6, 9, n), Iv(10, 14, n), Iv(20, 24, n)};
  const std::array<CyclicInterval, 3> wrap = {Iv(29, 2, n), Iv(11, 11, n), Iv(24, 25, n)};
  EXPECT_TRUE(RegionsOverlap(a, rotated, n));
  EXPECT_FALSE(RegionsOverlap(a, apart, n));
  EXPECT_TRUE(RegionsOverlap(a, wrap, n));
}

}  // namespace
}  // namespace trigrasp
