// Ferrari-Canny quality: the exact hull-facet computation against a
// brute-force directional-sampling oracle, agreement with the exact
// force-closure test, invariances, the exhaustive best grasp and the seeded
// random force-closure grasp.

#include "trigrasp/planner/grasp_quality.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/planar.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace trigrasp {
namespace {

// Oracle: for the origin inside the hull, the largest ball radius is
// min over unit directions u of max_i u . w_i (the support function). Sampled
// on a Fibonacci sphere, then refined by local random search; the sampled
// minimum can only overestimate the exact one. The search starts from the
// best sample of each group of directions that share their maximising
// wrench, not only from the best sample overall: the exact minimum is at the
// normal of the nearest hull facet, which each of that facet's three wrenches
// maximises next to it, whereas the best sample may lie by the normal of a
// farther facet that is nearly as close (a clang build met such a triple:
// 0.48673 from one start against the exact 0.48614).
double SampledBallRadius(const std::array<Eigen::Vector3d, 6>& w, std::mt19937_64& rng) {
  auto support = [&](const Eigen::Vector3d& u, size_t* argmax = nullptr) {
    double h = -1e300;
    for (size_t i = 0; i < w.size(); ++i) {
      if (u.dot(w[i]) > h) {
        h = u.dot(w[i]);
        if (argmax) *argmax = i;
      }
    }
    return h;
  };
  const int m = 20000;
  std::array<double, 6> group_best;
  group_best.fill(1e300);
  std::array<Eigen::Vector3d, 6> group_u;
  group_u.fill(Eigen::Vector3d::UnitX());
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < m; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / m;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d u(r * std::cos(golden * k), r * std::sin(golden * k), z);
    size_t i = 0;
    const double h = support(u, &i);
    if (h < group_best[i]) group_best[i] = h, group_u[i] = u;
  }
  std::normal_distribution<double> g(0.0, 1.0);
  double overall = 1e300;
  for (size_t s = 0; s < w.size(); ++s) {
    if (group_best[s] >= 1e300) continue;  // a wrench inside the hull maximises no direction
    double best = group_best[s];
    Eigen::Vector3d best_u = group_u[s];
    for (double step = 0.05; step > 1e-7; step *= 0.7) {
      for (int t = 0; t < 200; ++t) {
        Eigen::Vector3d u = best_u + step * Eigen::Vector3d(g(rng), g(rng), g(rng));
        u.normalize();
        const double h = support(u);
        if (h < best) best = h, best_u = u;
      }
    }
    overall = std::min(overall, best);
  }
  return overall;
}

Triple RandomTriple(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> p(-1.0, 1.0), a(-std::numbers::pi, std::numbers::pi);
  Triple t;
  for (auto& c : t) c = Contact{Eigen::Vector2d(p(rng), p(rng)), a(rng)};
  return t;
}

std::array<Eigen::Vector3d, 6> Wrenches(const Triple& t, double mu, const WrenchFrame& f) {
  const double phi = std::atan(mu);
  std::array<Eigen::Vector3d, 6> w;
  for (size_t k = 0; k < 3; ++k) {
    for (int s = 0; s < 2; ++s) {
      const double a = t[k].theta + (s == 0 ? -phi : phi);
      const Eigen::Vector2d fo = Direction(a);
      const Eigen::Vector2d r = (t[k].p - f.origin) / f.length;
      w[2 * k + static_cast<size_t>(s)] = Eigen::Vector3d(fo.x(), fo.y(), Cross(r, fo));
    }
  }
  return w;
}

TEST(GraspQuality, MatchesDirectionalSamplingOracle) {
  std::mt19937_64 rng(42);
  const WrenchFrame frame{Eigen::Vector2d(0.1, -0.2), 0.7};
  int positive = 0;
  for (int trial = 0; trial < 400 && positive < 60; ++trial) {
    const Triple t = RandomTriple(rng);
    const double mu = 0.3 + 0.5 * (trial % 3);
    const double q = FerrariCannyQuality(t, mu, frame);
    if (q <= 0.0) continue;
    ++positive;
    const double oracle = SampledBallRadius(Wrenches(t, mu, frame), rng);
    EXPECT_GE(oracle, q - 1e-9) << "trial " << trial;
    EXPECT_NEAR(oracle, q, 1e-5 + 1e-4 * q) << "trial " << trial;
  }
  EXPECT_GE(positive, 60);
}

TEST(GraspQuality, PositiveExactlyWhenForceClosure) {
  std::mt19937_64 rng(7);
  const WrenchFrame frame;
  int fc = 0, not_fc = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const Triple t = RandomTriple(rng);
    const double mu = 0.2 + 0.1 * (trial % 8);
    const bool closure = IsForceClosure(t, mu);
    EXPECT_EQ(closure, FerrariCannyQuality(t, mu, frame) > 0.0) << "trial " << trial;
    (closure ? fc : not_fc)++;
  }
  EXPECT_GT(fc, 200);
  EXPECT_GT(not_fc, 200);
}

TEST(GraspQuality, OriginOutsideOrFlatHullIsZero) {
  // Three contacts pushing the same way: no closure.
  Triple t{Contact{{0, 0}, 0.0}, Contact{{0, 1}, 0.0}, Contact{{0, 2}, 0.0}};
  EXPECT_EQ(FerrariCannyQuality(t, 0.5, WrenchFrame{}), 0.0);
  std::array<Eigen::Vector3d, 6> flat;
  for (int k = 0; k < 6; ++k) flat[static_cast<size_t>(k)] = Eigen::Vector3d(std::cos(k), std::sin(k), 0.0);
  EXPECT_EQ(LargestBallRadius(flat), 0.0);
}

TEST(GraspQuality, DiscAt120DegreesHasTheClosedForm) {
  // Contacts at 120 degrees on a unit disc, torque length 1: every
  // primitive wrench is (f, sin(phi)) up to sign, and the hull is a
  // triangular prism-like body; compare with the oracle and check symmetry
  // under rotation of the disc.
  const double mu = 0.4;
  Triple t;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 3.0;
    t[static_cast<size_t>(k)] = Contact{Direction(a), a + std::numbers::pi};
  }
  const double q = FerrariCannyQuality(t, mu, WrenchFrame{});
  std::mt19937_64 rng(3);
  EXPECT_NEAR(q, SampledBallRadius(Wrenches(t, mu, WrenchFrame{}), rng), 1e-6);
  Triple r = t;
  const Eigen::Rotation2Dd rot(0.37);
  for (auto& c : r) c = Contact{rot * c.p, c.theta + 0.37};
  EXPECT_NEAR(FerrariCannyQuality(r, mu, WrenchFrame{}), q, 1e-12);
}

TEST(GraspQuality, ObjectFrameIsInvariantUnderMotionAndScale) {
  const Object e = MakeEllipse(40, 1.0, 3.0);
  std::vector<Eigen::Vector2d> moved;
  std::vector<double> theta;
  const Eigen::Rotation2Dd rot(1.1);
  for (int i = 0; i < e.size(); ++i) {
    moved.emplace_back(2.5 * (rot * e.points[static_cast<size_t>(i)]) + Eigen::Vector2d(4, -3));
    theta.push_back(WrapAngle(e.theta[static_cast<size_t>(i)] + 1.1));
  }
  const Object m = MakeObject(moved, theta, "moved");
  const WrenchFrame fe = ObjectWrenchFrame(e), fm = ObjectWrenchFrame(m);
  EXPECT_NEAR(fm.length, 2.5 * fe.length, 1e-12);
  // Radius of gyration of an ellipse polygon close to sqrt((a^2 + b^2) / 4).
  EXPECT_NEAR(fe.length, std::sqrt((1.0 + 9.0) / 4.0), 0.02);
  for (auto [i, j, k] : {std::array<int, 3>{3, 16, 27}, std::array<int, 3>{13, 25, 39}}) {
    const Triple te{SampleContact(e, i), SampleContact(e, j), SampleContact(e, k)};
    const Triple tm{SampleContact(m, i), SampleContact(m, j), SampleContact(m, k)};
    EXPECT_NEAR(FerrariCannyQuality(te, 0.3, fe), FerrariCannyQuality(tm, 0.3, fm), 1e-9);
  }
}

TEST(GraspQuality, ObjectFrameTurnsWithTheObject) {
  // The frame's axis is the major axis of inertia: the wrenches of a moved
  // and scaled object are the same numbers (up to the sign of the axis, a
  // half turn), whatever the turn, the start index or the direction.
  const Object e = MakeEllipse(40, 1.0, 3.0);  // major axis along y
  const WrenchFrame fe = ObjectWrenchFrame(e);
  EXPECT_NEAR(std::abs(fe.axis.y()), 1.0, 1e-12);
  const double phi = FrictionHalfAngle(0.4);
  for (double a : {0.3, 1.1, 2.9, -2.0}) {
    const Object m = testing::Transformed(e, a, 2.5, {4.0, -3.0});
    const WrenchFrame fm = ObjectWrenchFrame(m);
    EXPECT_NEAR(std::abs(fm.axis.dot(Eigen::Rotation2Dd(a) * fe.axis)), 1.0, 1e-12) << a;
    const double sign = fm.axis.dot(Eigen::Rotation2Dd(a) * fe.axis) > 0 ? 1.0 : -1.0;
    for (int i : {0, 7, 23}) {
      const auto we = PrimitiveWrenches(SampleContact(e, i), phi, fe);
      const auto wm = PrimitiveWrenches(SampleContact(m, i), phi, fm);
      for (size_t s = 0; s < 2; ++s) {
        EXPECT_NEAR(wm[s].x(), sign * we[s].x(), 1e-12) << a << " " << i;
        EXPECT_NEAR(wm[s].y(), sign * we[s].y(), 1e-12) << a << " " << i;
        EXPECT_NEAR(wm[s].z(), we[s].z(), 1e-12) << a << " " << i;
      }
    }
  }
  for (const Object& o : {testing::Shifted(e, 11), testing::Reversed(e)}) {
    EXPECT_NEAR(std::abs(ObjectWrenchFrame(o).axis.dot(fe.axis)), 1.0, 1e-12);
  }
  EXPECT_THROW(FerrariCannyQuality(Triple{}, 0.5, WrenchFrame{Eigen::Vector2d::Zero(), 1.0, {1.0, 1.0}}), InputError);
}

// Oracle of the L-infinity quality: min over unit u of its support
// function, which for a Minkowski sum is the sum of the contacts' supports
// h_i(u) = max(0, u . w_r, u . w_l); sampled on a Fibonacci sphere, then
// refined by a local random search, so it can only overestimate.
double SampledLinfRadius(const std::array<Eigen::Vector3d, 6>& w, std::mt19937_64& rng) {
  const auto support = [&](const Eigen::Vector3d& u) {
    double h = 0.0;
    for (size_t k = 0; k < 3; ++k) h += std::max({0.0, u.dot(w[2 * k]), u.dot(w[2 * k + 1])});
    return h;
  };
  const int m = 20000;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<std::pair<double, Eigen::Vector3d>> samples;
  for (int k = 0; k < m; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / m;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d u(r * std::cos(golden * k), r * std::sin(golden * k), z);
    samples.emplace_back(support(u), u);
  }
  std::sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::normal_distribution<double> g(0.0, 1.0);
  double overall = 1e300;
  for (size_t s = 0; s < 20; ++s) {  // the 20 best samples as starts
    double best = samples[s].first;
    Eigen::Vector3d best_u = samples[s].second;
    for (double step = 0.05; step > 1e-7; step *= 0.7) {
      for (int t = 0; t < 100; ++t) {
        Eigen::Vector3d u = best_u + step * Eigen::Vector3d(g(rng), g(rng), g(rng));
        u.normalize();
        const double h = support(u);
        if (h < best) best = h, best_u = u;
      }
    }
    overall = std::min(overall, best);
  }
  return overall;
}

TEST(GraspQuality, LinfMatchesItsSupportOracleAndBracketsL1) {
  std::mt19937_64 rng(11);
  const WrenchFrame frame{Eigen::Vector2d(-0.1, 0.3), 0.8};
  int positive = 0, zero = 0;
  for (int trial = 0; trial < 300 && positive < 25; ++trial) {
    const Triple t = RandomTriple(rng);
    const double mu = 0.3 + 0.5 * (trial % 3);
    const double l1 = FerrariCannyQuality(t, mu, frame);
    const double linf = FerrariCannyQualityLinf(t, mu, frame);
    // Positive exactly with L1 (force closure), and L1 <= Linf <= 3 L1.
    EXPECT_EQ(l1 > 0.0, linf > 0.0) << "trial " << trial;
    if (l1 <= 0.0) {
      ++zero;
      continue;
    }
    ++positive;
    EXPECT_GE(linf, l1 - 1e-12) << "trial " << trial;
    EXPECT_LE(linf, 3.0 * l1 + 1e-12) << "trial " << trial;
    const double oracle = SampledLinfRadius(Wrenches(t, mu, frame), rng);
    EXPECT_GE(oracle, linf - 1e-9) << "trial " << trial;
    EXPECT_NEAR(oracle, linf, 1e-5 + 1e-4 * linf) << "trial " << trial;
  }
  EXPECT_GE(positive, 25);
  EXPECT_GT(zero, 0);
}

TEST(GraspQuality, LinfIsInvariantUnderMotionAndScaleOfTheObject) {
  const Object e = MakeEllipse(40, 1.0, 3.0);
  const Object m = testing::Transformed(e, 0.8, 1.7, Eigen::Vector2d(-2, 5));
  const WrenchFrame fe = ObjectWrenchFrame(e), fm = ObjectWrenchFrame(m);
  for (auto [i, j, k] : {std::array<int, 3>{3, 16, 27}, std::array<int, 3>{13, 25, 39}}) {
    const Triple te{SampleContact(e, i), SampleContact(e, j), SampleContact(e, k)};
    const Triple tm{SampleContact(m, i), SampleContact(m, j), SampleContact(m, k)};
    const double q = FerrariCannyQualityLinf(te, 0.3, fe);
    EXPECT_GT(q, 0.0);
    EXPECT_NEAR(q, FerrariCannyQualityLinf(tm, 0.3, fm), 1e-9);
    // The contacts in another order: the same sum.
    EXPECT_NEAR(q, FerrariCannyQualityLinf(Triple{te[2], te[0], te[1]}, 0.3, fe), 1e-12);
  }
}

TEST(GraspQuality, BestGraspIsTheMaximumOverAllTriples) {
  const Object e = MakeEllipse(24, 1.0, 2.0);
  const double mu = 0.3;
  const auto best = FindBestQualityGrasp(e, mu);
  ASSERT_TRUE(best.has_value());
  const WrenchFrame f = ObjectWrenchFrame(e);
  double max_q = 0.0;
  for (int i = 0; i < e.size(); ++i) {
    for (int j = 0; j < e.size(); ++j) {
      for (int k = 0; k < e.size(); ++k) {
        if (i == j || j == k || i == k) continue;
        const Triple t{SampleContact(e, i), SampleContact(e, j), SampleContact(e, k)};
        max_q = std::max(max_q, FerrariCannyQuality(t, mu, f));
      }
    }
  }
  EXPECT_NEAR(best->quality, max_q, 1e-12);
  EXPECT_LT(best->samples[0], best->samples[1]);
  EXPECT_LT(best->samples[1], best->samples[2]);
}

TEST(GraspQuality, RandomForceClosureGraspIsSeededAndForceClosure) {
  const Object e = MakeEllipse(40, 1.0, 3.0);
  const auto a = DrawRandomForceClosureGrasp(e, 0.3, 11);
  const auto b = DrawRandomForceClosureGrasp(e, 0.3, 11);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->samples, b->samples);
  EXPECT_TRUE(IsForceClosure(e, 0.3, a->samples[0], a->samples[1], a->samples[2]));
  EXPECT_GT(a->quality, 0.0);
  int differ = 0;
  for (std::uint64_t s = 0; s < 20; ++s) {
    const auto g = DrawRandomForceClosureGrasp(e, 0.3, s);
    ASSERT_TRUE(g);
    differ += g->samples != a->samples;
  }
  EXPECT_GT(differ, 10);
  // A disc with almost no friction: force closure needs mu > 0, so with
  // mu tiny very few triples close; a draw limit of 1 may fail, never throw.
  EXPECT_NO_THROW(DrawRandomForceClosureGrasp(MakeDisc(12, 1.0), 1e-6, 1, 1));
  EXPECT_THROW(DrawRandomForceClosureGrasp(e, 0.3, 1, 0), InputError);
  EXPECT_THROW(FerrariCannyQuality(Triple{}, -1.0, WrenchFrame{}), InputError);
  EXPECT_THROW(FerrariCannyQuality(Triple{}, 0.5, WrenchFrame{Eigen::Vector2d::Zero(), 0.0}), InputError);
}

}  // namespace
}  // namespace trigrasp
