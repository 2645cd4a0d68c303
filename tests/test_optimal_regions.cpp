// The "optimal" planner (region_planner.hpp) against the brute-force oracle
// (region_oracle.hpp) on the sample-level predicate (margin.hpp): on every
// scenario object and every MPEG-7 silhouette, at several mu and margins;
// and the optimum's invariance under motion, scaling, a cyclic shift and a
// reversal of the point order, and its monotonicity in mu and Q.

#include "trigrasp/planner/region_planner.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/optimal_regions.hpp"
#include "trigrasp/planner/region_oracle.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace trigrasp {
namespace {

namespace fs = std::filesystem;

const std::string kObjects = std::string(TRIGRASP_SOURCE_DIR) + "/scenarios/objects";
const std::string kMpeg7 = std::string(TRIGRASP_SOURCE_DIR) + "/../shared/datasets/mpeg7";
constexpr double kMus[] = {0.2, 0.3, 0.5, 1.0};
// The oracle holds 4 (n + 1)^3 bytes and takes about n^3 / 6 predicate
// calls: larger objects are tested at every second point.
constexpr int kMaxOracleSize = 250;
constexpr int kSilhouettePoints = 200;

// File stems in a folder with an extension, sorted (the test parameters).
std::vector<std::string> Stems(const std::string& dir, const std::string& ext) {
  std::vector<std::string> stems;
  if (!fs::is_directory(dir)) return stems;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) stems.push_back(e.path().stem().string());
  std::sort(stems.begin(), stems.end());
  return stems;
}

Object EverySecondPoint(const Object& o) {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> theta;
  for (int i = 0; i < o.size(); i += 2) {
    points.push_back(o.points[static_cast<size_t>(i)]);
    theta.push_back(o.theta[static_cast<size_t>(i)]);
  }
  return MakeObject(points, theta, o.name + "/2");
}

Object LoadScenario(const std::string& stem) {
  Object o = ReadObjectCsv(kObjects + "/" + stem + ".csv");
  while (o.size() > kMaxOracleSize) o = EverySecondPoint(o);
  return o;
}

Object LoadSilhouette(const std::string& stem) {
  SilhouetteOptions options;
  options.points = kSilhouettePoints;
  options.allow_border = true;  // four of the MPEG-7 crops touch the image border
  return ImportSilhouette(kMpeg7 + "/" + stem + ".png", options);
}

RegionOptimum Oracle(const GraspPredicate& pred) {
  return BruteForceOptimalRegions(pred.size(), [&](int i, int j, int k) { return pred(i, j, k); });
}

int Total(const IndependentRegions& g) { return g.I.count + g.J.count + g.K.count; }

std::string Describe(const IndependentRegions& g, int n) {
  std::ostringstream s;
  s << "I=" << FormatInterval(g.I, n) << " J=" << FormatInterval(g.J, n) << " K=" << FormatInterval(g.K, n)
    << " min=" << g.min_region << " total=" << Total(g);
  return s.str();
}

std::string Describe(const RegionOptimum& opt, int n) {
  std::ostringstream s;
  s << "I=" << FormatInterval(opt.regions[0], n) << " J=" << FormatInterval(opt.regions[1], n)
    << " K=" << FormatInterval(opt.regions[2], n) << " min=" << opt.min_region << " total=" << opt.total << " ("
    << opt.boxes << " optimal boxes)";
  return s.str();
}

// What the planner's best grasp achieved.
struct Outcome {
  int min_region = 0;
  int total = 0;
  bool proven = false;  // upper_bound == min_region
};

// Runs the optimal planner and checks it against the oracle's optimum:
// exactly optimal when it claims a proof, never above the optimum, a sound
// upper bound, and every grasp certified (each triple passes pred), disjoint,
// ranked, and not overlapping an earlier one.
Outcome ExpectPlanMatchesOracle(const Object& object, const GraspPredicate& pred, const RegionOptimum& opt,
                                int max_grasps = 3) {
  const int n = object.size();
  PlannerOptions options;
  options.max_grasps = max_grasps;
  options.min_quality = pred.min_quality();
  const Plan plan = MakeRegionPlanner("optimal")->Run(object, pred.mu(), options);
  EXPECT_EQ(plan.method, "optimal");
  EXPECT_LE(static_cast<int>(plan.grasps.size()), max_grasps);
  EXPECT_GE(plan.upper_bound, opt.min_region) << "the plan's upper bound is below the optimum " << Describe(opt, n);
  Outcome out;
  if (opt.min_region == 0) {
    EXPECT_TRUE(plan.grasps.empty()) << "no triple passes, yet the planner returned " << Describe(plan.grasps[0], n);
    return out;
  }
  if (plan.grasps.empty()) {
    ADD_FAILURE() << "the planner found no grasp; the oracle found " << Describe(opt, n);
    return out;
  }
  const IndependentRegions& best = plan.grasps[0];
  out = {best.min_region, Total(best), plan.upper_bound == best.min_region};
  EXPECT_LE(best.min_region, opt.min_region);
  if (best.min_region == opt.min_region) {
    EXPECT_LE(Total(best), opt.total);
  }
  if (!out.proven) {
    // Within the node budget the planner may stop with a gap: then only the
    // bounds above are checked; the note shows how often that happens.
    std::cout << "note: " << object.name << " mu = " << pred.mu() << " Q = " << pred.min_quality()
              << ": not proven (upper bound " << plan.upper_bound << ", best " << Describe(best, n) << ")\n";
  }
  if (out.proven) {
    EXPECT_EQ(best.min_region, opt.min_region)
        << "proven by the planner: " << Describe(best, n) << "; oracle: " << Describe(opt, n);
    EXPECT_EQ(Total(best), opt.total) << "proven by the planner: " << Describe(best, n)
                                      << "; oracle: " << Describe(opt, n);
  }
  for (size_t a = 0; a < plan.grasps.size(); ++a) {
    const IndependentRegions& g = plan.grasps[a];
    SCOPED_TRACE(::testing::Message() << "grasp " << a << ": " << Describe(g, n));
    EXPECT_TRUE(g.verified);
    EXPECT_EQ(g.min_region, std::min({g.I.count, g.J.count, g.K.count}));
    EXPECT_GE(g.min_region, 1);
    std::vector<int> owners(static_cast<size_t>(n), 0);
    for (const CyclicInterval& r : {g.I, g.J, g.K})
      for (int t = 0; t < r.count; ++t) ++owners[static_cast<size_t>(r.at(t, n))];
    EXPECT_LE(*std::max_element(owners.begin(), owners.end()), 1) << "regions overlap";
    long long failing = 0;
    for (int x = 0; x < g.I.count; ++x) {
      for (int y = 0; y < g.J.count; ++y)
        for (int z = 0; z < g.K.count; ++z) failing += !pred(g.I.at(x, n), g.J.at(y, n), g.K.at(z, n));
    }
    EXPECT_EQ(failing, 0) << "triples of the grasp fail the predicate";
    if (a > 0) {
      const IndependentRegions& prev = plan.grasps[a - 1];
      EXPECT_TRUE(prev.min_region > g.min_region || (prev.min_region == g.min_region && Total(prev) >= Total(g)))
          << "ranked after " << Describe(prev, n);
    }
    for (size_t b = 0; b < a; ++b) {
      EXPECT_FALSE(GraspsOverlap(plan.grasps[b], g, n))
          << "overlaps grasp " << b << ": " << Describe(plan.grasps[b], n);
    }
  }
  return out;
}

// At every mu of kMus: planner against oracle; then the optimum (the oracle's
// and the planner's proven one) never shrinks as mu grows, since force
// closure is monotone in mu.
void ExpectOptimalAtEveryMu(const Object& object) {
  int previous_oracle = 0, previous_planner = 0;
  for (double mu : kMus) {
    SCOPED_TRACE(::testing::Message() << object.name << " (N = " << object.size() << ") mu = " << mu);
    const GraspPredicate pred(object, mu);
    const RegionOptimum opt = Oracle(pred);
    const Outcome out = ExpectPlanMatchesOracle(object, pred, opt);
    EXPECT_GE(opt.min_region, previous_oracle) << "the optimum shrank as mu grew";
    previous_oracle = opt.min_region;
    if (out.proven) {
      EXPECT_GE(out.min_region, previous_planner) << "the planner's optimum shrank as mu grew";
      previous_planner = out.min_region;
    }
  }
}

// An object moved rigidly, scaled, shifted cyclically or traversed the
// other way: the four variants whose optimum must equal the original's.
constexpr int kVariants = 4;
const char* const kVariantNames[kVariants] = {"rotated and moved", "scaled", "shifted", "reversed"};

Object Variant(const Object& object, int v) {
  switch (v) {
    case 0: return testing::Transformed(object, 0.7, 1.0, {5, -2});
    case 1: return testing::Transformed(object, 0.0, 13.0, {0, 0});
    case 2: return testing::Shifted(object, 17);
    default: return testing::Reversed(object);
  }
}

// Under the variants in [first, last) the optimum (shortest region, total,
// number of optimal boxes) is the same, for the oracle and for the planner.
void ExpectInvariantOptimum(const Object& object, double mu, int first = 0, int last = kVariants) {
  const GraspPredicate pred(object, mu);
  const RegionOptimum opt = Oracle(pred);
  for (int v = first; v < last; ++v) {
    SCOPED_TRACE(::testing::Message() << object.name << " (N = " << object.size() << ") mu = " << mu << ", "
                                      << kVariantNames[v]);
    const Object moved = Variant(object, v);
    const GraspPredicate moved_pred(moved, mu);
    const RegionOptimum other = Oracle(moved_pred);
    EXPECT_EQ(other.min_region, opt.min_region);
    EXPECT_EQ(other.total, opt.total);
    EXPECT_EQ(other.boxes, opt.boxes);
    ExpectPlanMatchesOracle(moved, moved_pred, opt);
  }
}

std::string ParamName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

class ScenarioObject : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioObject, PlannerMatchesTheOracleAtEveryMu) { ExpectOptimalAtEveryMu(LoadScenario(GetParam())); }

TEST_P(ScenarioObject, OptimumIsInvariantUnderMotionScalingShiftAndReversal) {
  ExpectInvariantOptimum(LoadScenario(GetParam()), 0.5);
}

INSTANTIATE_TEST_SUITE_P(OptimalRegions, ScenarioObject, ::testing::ValuesIn(Stems(kObjects, ".csv")), ParamName);

// With the data set absent the suite has one case, which skips.
std::vector<std::string> SilhouetteStems() {
  std::vector<std::string> stems = Stems(kMpeg7, ".png");
  if (stems.empty()) stems.emplace_back("absent");
  return stems;
}

class Silhouette : public ::testing::TestWithParam<std::string> {};

TEST_P(Silhouette, PlannerMatchesTheOracleAtEveryMu) {
  if (!fs::is_directory(kMpeg7)) GTEST_SKIP() << "no MPEG-7 silhouettes at " << kMpeg7;
  ExpectOptimalAtEveryMu(LoadSilhouette(GetParam()));
}

// One variant per silhouette, in turn (every variant is tested on every
// scenario object), to keep the suite short.
TEST_P(Silhouette, OptimumIsInvariantUnderOneOfMotionScalingShiftAndReversal) {
  if (!fs::is_directory(kMpeg7)) GTEST_SKIP() << "no MPEG-7 silhouettes at " << kMpeg7;
  const std::vector<std::string> stems = SilhouetteStems();
  const int v = static_cast<int>(std::find(stems.begin(), stems.end(), GetParam()) - stems.begin()) % kVariants;
  ExpectInvariantOptimum(LoadSilhouette(GetParam()), 0.5, v, v + 1);
}

INSTANTIATE_TEST_SUITE_P(OptimalRegions, Silhouette, ::testing::ValuesIn(SilhouetteStems()), ParamName);

// With a margin Q the planner matches the oracle on the margin predicate, and
// the optimum never grows with Q (a triple that keeps the icosahedron of
// inradius Q inside its wrench hull keeps every smaller one inside).
// (The planner certifies every box against 13 evaluators with a margin: the
// oval and kidney are tested at every second point, and at one mu.)
TEST(OptimalRegions, PlannerMatchesTheOracleWithAMargin) {
  struct Case {
    Object object;
    std::vector<double> mus;
  };
  const Case cases[] = {{LoadScenario("ellipse40"), {0.3, 0.5, 1.0}},
                        {EverySecondPoint(LoadScenario("oval150")), {0.5}},
                        {EverySecondPoint(LoadScenario("kidney180")), {1.0}}};
  for (const auto& [object, mus] : cases) {
    const std::string stem = object.name;
    for (double mu : mus) {
      int previous = object.size();
      for (double q : {0.0, 0.02, 0.05}) {
        SCOPED_TRACE(::testing::Message() << stem << " mu = " << mu << " Q = " << q);
        const GraspPredicate pred(object, mu, q);
        const RegionOptimum opt = Oracle(pred);
        ExpectPlanMatchesOracle(object, pred, opt);
        EXPECT_LE(opt.min_region, previous) << "the optimum grew with the margin";
        previous = opt.min_region;
      }
    }
  }
}

// Near-frictionless contacts leave single-sample regions (the optimum's
// ties are many); a margin no triple can reach leaves none, and the planner
// must then return no grasp.
TEST(OptimalRegions, PlannerMatchesTheOracleAtTheExtremes) {
  for (const char* stem : {"ellipse40", "oval150"}) {
    const Object object = LoadScenario(stem);
    for (double mu : {0.01, 0.05}) {
      SCOPED_TRACE(::testing::Message() << stem << " mu = " << mu);
      const GraspPredicate pred(object, mu);
      ExpectPlanMatchesOracle(object, pred, Oracle(pred));
    }
  }
  const Object ellipse = LoadScenario("ellipse40");
  const GraspPredicate unreachable(ellipse, 1.0, 1.0);
  const RegionOptimum none = Oracle(unreachable);
  EXPECT_EQ(none.min_region, 0);
  ExpectPlanMatchesOracle(ellipse, unreachable, none);
}

// One grasp asked for: the same best grasp as with several.
TEST(OptimalRegions, OneGraspIsTheBestOfSeveral) {
  for (const char* stem : {"ellipse40", "kidney180"}) {
    SCOPED_TRACE(stem);
    const Object object = LoadScenario(stem);
    const GraspPredicate pred(object, 0.3);
    const RegionOptimum opt = Oracle(pred);
    const Outcome one = ExpectPlanMatchesOracle(object, pred, opt, 1);
    const Outcome several = ExpectPlanMatchesOracle(object, pred, opt, 5);
    EXPECT_EQ(one.min_region, several.min_region);
    EXPECT_EQ(one.total, several.total);
  }
}

// Every triple of every grasp passes (exhaustively), the grasps are pairwise
// different, and the best one lies between its bound and the optimum.
void ExpectCertifiedAndBracketed(const GraspPredicate& pred, const OptimalRegions& found, const RegionOptimum& opt) {
  const int n = pred.size();
  ASSERT_FALSE(found.grasps.empty()) << "no grasp; the oracle found " << Describe(opt, n);
  EXPECT_LE(found.grasps[0].min_region, opt.min_region);
  EXPECT_GE(found.upper_bound, opt.min_region) << "the bound is below the optimum " << Describe(opt, n);
  for (size_t a = 0; a < found.grasps.size(); ++a) {
    const IndependentRegions& g = found.grasps[a];
    SCOPED_TRACE(::testing::Message() << "grasp " << a << ": " << Describe(g, n));
    EXPECT_TRUE(g.verified);
    long long failing = 0;
    for (int x = 0; x < g.I.count; ++x) {
      for (int y = 0; y < g.J.count; ++y)
        for (int z = 0; z < g.K.count; ++z) failing += !pred(g.I.at(x, n), g.J.at(y, n), g.K.at(z, n));
    }
    EXPECT_EQ(failing, 0) << "triples of the grasp fail the predicate";
    for (size_t b = 0; b < a; ++b) EXPECT_FALSE(GraspsOverlap(found.grasps[b], g, n));
  }
}

// The anytime search (the one objects above the exact search's size get),
// forced on objects the oracle can check: certified, below the optimum,
// its grid bound above it; started from the optimum widened by two samples
// at every end (as a coarser plan would be), it shrinks that to a certified
// box and grows it back to within a fifth of the optimum.
TEST(OptimalRegions, AnytimeSearchIsCertifiedAndBracketsTheOptimum) {
  for (const char* stem : {"ellipse40", "blob223", "kidney180", "star5_300"}) {
    const Object object = LoadScenario(stem);
    const int n = object.size();
    for (double mu : {0.3, 0.5}) {
      SCOPED_TRACE(::testing::Message() << stem << " (N = " << n << ") mu = " << mu);
      const GraspPredicate pred(object, mu);
      const RegionOptimum opt = Oracle(pred);
      ASSERT_GT(opt.min_region, 0);
      OptimalRegionOptions options;
      options.exact_max_points = 0;
      const OptimalRegions grid_only = FindOptimalRegions(pred, options);
      ExpectCertifiedAndBracketed(pred, grid_only, opt);
      std::array<CyclicInterval, 3> seed = opt.regions;
      for (CyclicInterval& r : seed) r = CyclicInterval{Wrap(r.first - 2, n), r.count + 4};
      std::vector<int> owners(static_cast<size_t>(n), 0);
      for (const CyclicInterval& r : seed)
        for (int t = 0; t < r.count; ++t) ++owners[static_cast<size_t>(r.at(t, n))];
      if (*std::max_element(owners.begin(), owners.end()) > 1) continue;  // the widened runs meet
      options.seeds = {seed};
      const OptimalRegions seeded = FindOptimalRegions(pred, options);
      ExpectCertifiedAndBracketed(pred, seeded, opt);
      EXPECT_GE(5 * seeded.grasps[0].min_region, 4 * opt.min_region)
          << "from the widened optimum: " << Describe(seeded.grasps[0], n) << "; oracle: " << Describe(opt, n);
    }
  }
}

// Above the exact search's size the planner seeds the anytime search with
// the exact plan of a coarser sampling: on a 1200-point ellipse the best
// grasp is certified and its shortest region, relative to N, is within a
// fifth of the exact optimum of the same ellipse at 200 points (the
// regions of a smooth outline scale with N), and inside the proven bound.
TEST(OptimalRegions, LargeObjectsGetACertifiedNearOptimalGraspWithABound) {
  const double mu = 0.5;
  const Object coarse = MakeEllipse(200, 1.0, 2.0);
  const RegionOptimum coarse_opt = Oracle(GraspPredicate(coarse, mu));
  const Object fine = MakeEllipse(1200, 1.0, 2.0);
  PlannerOptions options;
  options.max_grasps = 1;
  const Plan plan = MakeRegionPlanner("optimal")->Run(fine, mu, options);
  ASSERT_EQ(plan.grasps.size(), 1U);
  const IndependentRegions& g = plan.grasps[0];
  const GraspPredicate pred(fine, mu);
  EXPECT_TRUE(pred.Certify(g.I, g.J, g.K).all_force_closure);
  EXPECT_GE(plan.upper_bound, g.min_region);
  const double scaled = coarse_opt.min_region * 1200.0 / 200.0;
  EXPECT_GE(g.min_region, 0.8 * scaled) << "best " << Describe(g, 1200) << ", coarse optimum " << coarse_opt.min_region;
  EXPECT_GE(plan.upper_bound, 0.9 * scaled) << "the bound is below the scaled coarse optimum";
}

}  // namespace
}  // namespace trigrasp
