#include "trigrasp/planner/force_closure.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace trigrasp {
namespace {

using testing::MakeWobblyStar;

constexpr double kPi = std::numbers::pi;

Triple RandomTriple(const Object& o, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, o.size() - 1);
  int i = pick(rng), j = pick(rng), k = pick(rng);
  while (j == i) j = pick(rng);
  while (k == i || k == j) k = pick(rng);
  return {SampleContact(o, i), SampleContact(o, j), SampleContact(o, k)};
}

// Contacts anywhere in the plane with any normals: harder for both tests than
// samples of a boundary.
Triple RandomFreeTriple(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coord(-1, 1), angle(-kPi, kPi);
  Triple t;
  for (auto& c : t) c = Contact{{coord(rng), coord(rng)}, angle(rng)};
  return t;
}

TEST(ForceClosure, ExactAndProposition1AgreeOnManyRandomTriples) {
  std::mt19937_64 rng(20261213);
  const std::vector<Object> objects{MakeEllipse(40, 1, 3), MakeEllipse(223, 2, 1), MakeWobblyStar(180, 3),
                                    MakeWobblyStar(301, 4)};
  long long agree = 0, total = 0, fc = 0;
  for (double mu : {0.1, 0.3, 0.5, 1.0}) {
    for (const auto& o : objects) {
      for (int t = 0; t < 5000; ++t) {
        const Triple tr = RandomTriple(o, rng);
        const bool a = IsForceClosure(tr, mu);
        const bool b = IsForceClosureProp1(tr, mu);
        agree += a == b;
        fc += a;
        ++total;
      }
    }
    for (int t = 0; t < 10000; ++t) {
      const Triple tr = RandomFreeTriple(rng);
      const bool a = IsForceClosure(tr, mu);
      agree += a == IsForceClosureProp1(tr, mu);
      fc += a;
      ++total;
    }
  }
  EXPECT_GE(total, 100000);
  EXPECT_EQ(agree, total);
  // Both verdicts occur often enough for the agreement to mean something.
  EXPECT_GT(fc, total / 10);
  EXPECT_LT(fc, total * 9 / 10);
}

TEST(ForceClosure, InvariantUnderRigidMotionScalingAndOrder) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi), scale(0.01, 100.0), shift(-50, 50);
  const Object star = MakeWobblyStar(200, 9);
  for (int t = 0; t < 20000; ++t) {
    const Triple tr = RandomTriple(star, rng);
    const double mu = 0.2 + 0.6 * (t % 5) / 4.0;
    const bool base = IsForceClosure(tr, mu);
    const double a = angle(rng), s = scale(rng);
    const Eigen::Vector2d d(shift(rng), shift(rng));
    const Eigen::Rotation2Dd rot(a);
    Triple moved = tr;
    for (auto& c : moved) c = Contact{s * (rot * c.p) + d, c.theta + a};
    EXPECT_EQ(IsForceClosure(moved, mu), base);
    EXPECT_EQ(IsForceClosureProp1(moved, mu), base);
    const Triple permuted{tr[2], tr[0], tr[1]};
    EXPECT_EQ(IsForceClosure(permuted, mu), base);
    const Triple swapped{tr[1], tr[0], tr[2]};
    EXPECT_EQ(IsForceClosureProp1(swapped, mu), base);
  }
}

TEST(ForceClosure, KnownGrasps) {
  const Object disc = MakeDisc(120, 1.0);
  // Three fingers at 120 degrees hold a disc with any friction...
  EXPECT_TRUE(IsForceClosure(disc, 0.05, 0, 40, 80));
  // ...but three normals through one point cannot resist a torque without it:
  // the torque row of all six wrenches vanishes as mu -> 0.
  EXPECT_FALSE(IsForceClosure(disc, 1e-14, 0, 40, 80));
  // Three fingers on one half of the disc cannot balance a push towards it.
  EXPECT_FALSE(IsForceClosure(disc, 0.5, 0, 10, 20));
  // Two antipodal fingers plus a third: force closure.
  EXPECT_TRUE(IsForceClosure(disc, 0.3, 0, 60, 30));
  // A degenerate grasp: all three contacts at one point.
  const Contact c{{0, 0}, 0.0};
  EXPECT_FALSE(IsForceClosure(Triple{c, c, c}, 0.5));
  EXPECT_FALSE(IsForceClosureProp1(Triple{c, c, c}, 0.5));
}

TEST(ForceClosure, RejectsBadFriction) {
  const Triple t{};
  for (double mu : {0.0, -0.3, std::nan(""), static_cast<double>(INFINITY)}) {
    try {
      (void)IsForceClosure(t, mu);
      ADD_FAILURE() << "mu = " << mu << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("mu"), std::string::npos);
    }
  }
}

TEST(ForceClosure, EvaluatorMatchesTheContactTest) {
  std::mt19937_64 rng(5);
  const Object star = MakeWobblyStar(150, 2);
  const FcEvaluator fc(star, 0.4);
  std::uniform_int_distribution<int> pick(0, star.size() - 1);
  for (int t = 0; t < 20000; ++t) {
    const int i = pick(rng), j = pick(rng), k = pick(rng);
    EXPECT_EQ(fc(i, j, k), IsForceClosure(star, 0.4, i, j, k)) << i << " " << j << " " << k;
  }
}

// The filtered fast test against the unfiltered 15-plane oracle on the same
// wrenches: more than a million triples of convex and concave objects, with
// repeated indices and near-frictionless contacts, and free contacts.
TEST(ForceClosure, FastTestAgreesWithTheReferenceOnAMillionTriples) {
  std::mt19937_64 rng(20261214);
  const std::vector<Object> objects{MakeEllipse(40, 1, 3),  MakeEllipse(223, 2, 1), MakeDisc(97, 1.0),
                                    MakeWobblyStar(180, 3), MakeWobblyStar(301, 4), MakeWobblyStar(500, 11)};
  long long total = 0, agree = 0, fc = 0;
  for (double mu : {1e-9, 0.1, 0.3, 0.5, 1.0, 3.0}) {
    for (const auto& o : objects) {
      const FcEvaluator eval(o, mu);
      std::uniform_int_distribution<int> pick(0, o.size() - 1);
      for (int t = 0; t < 30000; ++t) {
        const int i = pick(rng), j = t % 50 == 0 ? i : pick(rng), k = pick(rng);
        const bool fast = eval(i, j, k);
        agree += fast == eval.Reference(i, j, k);
        fc += fast;
        ++total;
      }
    }
    for (int t = 0; t < 20000; ++t) {
      const Triple tr = RandomFreeTriple(rng);
      const bool fast = IsForceClosure(tr, mu);
      agree += fast == IsForceClosureReference(tr, mu);
      fc += fast;
      ++total;
    }
  }
  EXPECT_GE(total, 1000000);
  EXPECT_EQ(agree, total);
  EXPECT_GT(fc, total / 10);
  EXPECT_LT(fc, total * 9 / 10);
}

// The interval bound of three runs' enclosures (BoundTriple, what the
// planner's block certifier and the arc certificate prune with): on single
// samples it agrees with the exact test wherever it is sure, and is sure
// almost everywhere; on boxes of up to 8 x 8 x 8 samples an "all pass" or
// "none pass" holds for every triple inside.
TEST(ForceClosure, IntervalBoundIsSoundOnBoxesAndSureOnSingleSamples) {
  std::mt19937_64 rng(20261217);
  long long points = 0, point_unsure = 0, all_pass = 0, none_pass = 0;
  for (const Object& o : {MakeWobblyStar(180, 3), MakeEllipse(223, 2, 1)}) {
    const int n = o.size();
    std::uniform_int_distribution<int> pick(0, n - 1), len(1, 8);
    for (double mu : {0.3, 1.0}) {
      const FcEvaluator eval(o, mu);
      for (int t = 0; t < 20000; ++t) {
        const int i = pick(rng), j = pick(rng), k = pick(rng);
        if (i == j || j == k || i == k) continue;
        const BoxVerdict v = BoundTriple(EncloseSample(eval, i), EncloseSample(eval, j), EncloseSample(eval, k));
        ++points;
        if (v == BoxVerdict::kUnsure) {
          ++point_unsure;
          continue;
        }
        ASSERT_EQ(v == BoxVerdict::kAllPass, eval(i, j, k)) << i << " " << j << " " << k << " mu " << mu;
      }
      for (int t = 0; t < 3000; ++t) {
        std::array<CyclicInterval, 3> runs;
        std::array<WrenchEnclosure, 3> e;
        for (size_t f = 0; f < 3; ++f) {
          runs[f] = CyclicInterval{pick(rng), len(rng)};
          e[f] = EncloseSample(eval, runs[f].first);
          for (int x = 1; x < runs[f].count; ++x) e[f] = Hull(e[f], EncloseSample(eval, runs[f].at(x, n)));
        }
        const BoxVerdict v = BoundTriple(e[0], e[1], e[2]);
        if (v == BoxVerdict::kUnsure) continue;
        (v == BoxVerdict::kAllPass ? all_pass : none_pass)++;
        for (int a = 0; a < runs[0].count; ++a) {
          for (int b = 0; b < runs[1].count; ++b) {
            for (int c = 0; c < runs[2].count; ++c) {
              const int i = runs[0].at(a, n), j = runs[1].at(b, n), k = runs[2].at(c, n);
              if (i == j || j == k || i == k) continue;
              ASSERT_EQ(eval(i, j, k), v == BoxVerdict::kAllPass)
                  << "box at " << runs[0].first << " " << runs[1].first << " " << runs[2].first << " mu " << mu;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(points, 70000);
  EXPECT_LT(point_unsure, points / 100);
  EXPECT_GT(all_pass, 1000);
  EXPECT_GT(none_pass, 1000);
}

// Grasps exactly on the boundary of the force-closure space (two antipodal
// frictionless-looking contacts on a disc, three contacts at one point) are
// decided by the reference in the fast test's place.
// Bit for bit: every bound of two enclosures is the same double.
bool SameEnclosure(const WrenchEnclosure& a, const WrenchEnclosure& b) {
  for (const auto& [x, y] :
       {std::pair{&a.wr, &b.wr}, std::pair{&a.wl, &b.wl}, std::pair{&a.apex, &b.apex}, std::pair{&a.diff, &b.diff}}) {
    for (size_t c = 0; c < 3; ++c) {
      if ((*x)[c].lo != (*y)[c].lo || (*x)[c].hi != (*y)[c].hi) return false;
    }
  }
  return true;
}

// The segment tree against the Hull of its pieces one by one: every range
// of 37 samples (not a power of two) and every cyclic run, the same bits.
TEST(EnclosureTree, RangesAndRunsAreTheHullOfTheirPieces) {
  const FcEvaluator eval(MakeWobblyStar(37, 2), 0.4);
  const int n = eval.size();
  const EnclosureTree tree = EnclosureTree::OfSamples(eval);
  ASSERT_EQ(tree.size(), n);
  for (int lo = 0; lo < n; ++lo) {
    WrenchEnclosure fold = EncloseSample(eval, lo);
    for (int hi = lo + 1; hi <= n; ++hi) {
      if (hi > lo + 1) fold = Hull(fold, EncloseSample(eval, hi - 1));
      ASSERT_TRUE(SameEnclosure(tree.Range(lo, hi), fold)) << lo << " .. " << hi;
    }
  }
  for (int first = 0; first < n; ++first) {
    WrenchEnclosure fold = EncloseSample(eval, first);
    for (int count = 1; count <= n; ++count) {
      if (count > 1) fold = Hull(fold, EncloseSample(eval, (first + count - 1) % n));
      ASSERT_TRUE(SameEnclosure(tree.Run(first, count), fold)) << first << " + " << count;
    }
  }
  EXPECT_THROW(EnclosureTree(std::vector<WrenchEnclosure>{}), InputError);
}

TEST(ForceClosure, FastTestAgreesOnDegenerateGrasps) {
  const Object disc = MakeDisc(120, 1.0);
  for (double mu : {1e-14, 1e-6, 0.3}) {
    const FcEvaluator eval(disc, mu);
    for (int i = 0; i < 120; i += 7) {
      for (int j = 0; j < 120; j += 5)
        for (int k : {0, 30, 60, 90, i, j})
          EXPECT_EQ(eval(i, j, k), eval.Reference(i, j, k)) << i << " " << j << " " << k;
    }
  }
  const Contact c{{0, 0}, 0.0};
  EXPECT_FALSE(IsForceClosure(Triple{c, c, c}, 0.5));
}

TEST(ForceClosure, CriticalFrictionSeparatesVerdicts) {
  std::mt19937_64 rng(8);
  const Object star = MakeWobblyStar(160, 6);
  int finite = 0;
  for (int t = 0; t < 300; ++t) {
    const Triple tr = RandomTriple(star, rng);
    const double mu_star = CriticalFriction(tr);
    if (!std::isfinite(mu_star) || mu_star < 1e-6) continue;
    ++finite;
    EXPECT_TRUE(IsForceClosure(tr, mu_star * (1 + 1e-9)));
    EXPECT_FALSE(IsForceClosure(tr, mu_star * (1 - 1e-9)));
  }
  EXPECT_GT(finite, 50);
}

}  // namespace
}  // namespace trigrasp
