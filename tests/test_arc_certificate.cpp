// Tests of arc_certificate.hpp: the enclosures contain the wrenches of
// every contact of an arc (edge points with the edge normal, vertices with
// any normal of their cone), and certified arcs hold: random contacts on them
// pass the exact test and, with a margin, have quality >= Q. Both are
// checked on random draws against force_closure.hpp and grasp_quality.hpp,
// which the certificate does not call.

#include "trigrasp/planner/arc_certificate.hpp"

#include "support/test_objects.hpp"
#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/planner_report/scaling_study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <string>

namespace trigrasp {
namespace {

Object Scenario(const std::string& file) {
  for (auto& s : MakeScenarioObjects()) {
    if (s.file == file) return s.object;
  }
  ADD_FAILURE() << "no scenario object " << file;
  return MakeEllipse(40, 1, 3);
}

// The optimal planner's first grasp of @p o at mu and margin q (none when
// it finds no grasp).
std::optional<IndependentRegions> FirstGrasp(const Object& o, double mu, double q = 0.0) {
  PlannerOptions opt;
  opt.max_grasps = 1;
  opt.min_quality = q;
  Plan plan = MakeRegionPlanner("optimal")->Run(o, mu, opt);
  if (plan.grasps.empty()) return std::nullopt;
  return plan.grasps.front();
}

// A random engine contact on an arc: a point inside an edge with the edge's
// normal, or (one draw in four) the vertex nearest the drawn point with a
// random normal of its cone, if that vertex is on the arc.
Contact DrawContact(const Object& o, const ArcCertifier& c, const PositionArc& arc, std::mt19937_64& rng) {
  const int n = o.size();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double s = arc.at(unit(rng), n);
  const double vertex = std::round(s);
  if (unit(rng) < 0.25 && arc.contains(vertex, n)) {
    const int v = static_cast<int>(vertex - 1) % n;
    const RealInterval cone = c.VertexCone(v);
    return Contact{o.points[static_cast<size_t>(v)], cone.lo + unit(rng) * (cone.hi - cone.lo)};
  }
  const int u = std::min(static_cast<int>(std::floor(s)) - 1, n - 1);
  const double t = s - (u + 1);
  const Eigen::Vector2d p = (1 - t) * o.points[static_cast<size_t>(u)] + t * o.points[static_cast<size_t>((u + 1) % n)];
  return Contact{p, c.EdgeNormal(u)};
}

bool Inside(const std::array<RealInterval, 3>& box, const Eigen::Vector3d& x) {
  for (int i = 0; i < 3; ++i) {
    if (!(box[static_cast<size_t>(i)].lo <= x[i] && x[i] <= box[static_cast<size_t>(i)].hi)) return false;
  }
  return true;
}

TEST(PositionArc, WrapsAndContains) {
  const PositionArc a{38.5, 4.0};  // 38.5 .. 42.5 on 40 samples: wraps to 2.5
  EXPECT_DOUBLE_EQ(a.end(40), 2.5);
  EXPECT_TRUE(a.contains(40.9, 40));
  EXPECT_TRUE(a.contains(1.0, 40));
  EXPECT_TRUE(a.contains(2.5, 40));
  EXPECT_FALSE(a.contains(2.6, 40));
  EXPECT_FALSE(a.contains(38.4, 40));
  EXPECT_DOUBLE_EQ(a.at(0.5, 40), 40.5);
  const PositionArc s = SampleArc(CyclicInterval{38, 5}, 40);  // samples 39, 40, 1, 2, 3
  EXPECT_DOUBLE_EQ(s.begin, 39.0);
  EXPECT_DOUBLE_EQ(s.length, 4.0);
  EXPECT_DOUBLE_EQ(s.end(40), 3.0);
  EXPECT_DOUBLE_EQ(WrapPosition(0.999, 40), 40.999);
}

TEST(ArcCertifier, EnclosuresContainTheWrenchesOfEveryContactOfTheArc) {
  std::mt19937_64 rng(7);
  for (const Object& o :
       {Scenario("blob223.csv"), testing::MakeWobblyStar(120, 3), testing::Reversed(MakeEllipse(40, 1, 3))}) {
    for (double mu : {0.2, 1.0}) {
      const GraspPredicate pred(o, mu);
      const ArcCertifier c(o, pred);
      const WrenchFrame frame = ObjectWrenchFrame(o);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      for (int trial = 0; trial < 300; ++trial) {
        const PositionArc arc{1.0 + unit(rng) * o.size(), trial % 3 == 0 ? 0.0 : unit(rng) * 6.0};
        const WrenchEnclosure e = c.Enclose(arc);
        for (int k = 0; k < 20; ++k) {
          const Contact x = DrawContact(o, c, arc, rng);
          const auto w = PrimitiveWrenches(x, std::atan(mu), frame);
          ASSERT_TRUE(Inside(e.wr, w[0]) && Inside(e.wl, w[1])) << o.name << " arc " << arc.begin << "+" << arc.length;
          ASSERT_TRUE(Inside(e.apex, w[0].cross(w[1])));
          ASSERT_TRUE(Inside(e.diff, w[1] - w[0]));
        }
      }
    }
  }
}

TEST(ArcCertifier, VertexConesSpanTheTwoEdgeNormals) {
  const Object o = testing::MakeWobblyStar(60, 5);
  const GraspPredicate pred(o, 0.5);
  const ArcCertifier c(o, pred);
  for (int v = 0; v < o.size(); ++v) {
    const RealInterval cone = c.VertexCone(v);
    EXPECT_GE(cone.hi - cone.lo, 0.0);
    EXPECT_LT(cone.hi - cone.lo, std::numbers::pi);
    auto on = [&](double a) {
      return std::abs(std::remainder(a - cone.lo, 2 * std::numbers::pi)) < 1e-12 ||
             std::abs(std::remainder(a - cone.hi, 2 * std::numbers::pi)) < 1e-12;
    };
    EXPECT_TRUE(on(c.EdgeNormal(v)));
    EXPECT_TRUE(on(c.EdgeNormal((v + o.size() - 1) % o.size())));
  }
}

// Random contacts on certified arcs pass the exact test and, with a margin,
// have a Ferrari-Canny quality of at least Q.
void ExpectArcsHold(const Object& o, double mu, double q, const ArcCertificate& cert, int draws) {
  ASSERT_TRUE(cert.certified);
  const GraspPredicate pred(o, mu, q);
  const ArcCertifier c(o, pred);
  const WrenchFrame frame = ObjectWrenchFrame(o);
  std::mt19937_64 rng(11);
  for (int k = 0; k < draws; ++k) {
    const Triple t{DrawContact(o, c, cert.arcs[0], rng), DrawContact(o, c, cert.arcs[1], rng),
                   DrawContact(o, c, cert.arcs[2], rng)};
    ASSERT_TRUE(IsForceClosure(t, mu)) << o.name << " mu " << mu << " draw " << k;
    if (q > 0) {
      ASSERT_GE(FerrariCannyQuality(t, mu, frame), q) << o.name << " mu " << mu << " draw " << k;
    }
  }
}

TEST(ArcCertifier, CertifiedArcsOfPlannedGraspsHoldOnRandomContacts) {
  for (const char* file : {"ellipse40.csv", "blob223.csv", "kidney180.csv", "star5_300.csv"}) {
    const Object o = Scenario(file);
    const bool margin = std::string(file) == "ellipse40.csv";
    for (double mu : {0.3, 0.5}) {
      for (double q : {0.0, 0.02}) {
        if (q > 0 && !margin) continue;  // the margin's planning is slow; one object shows it
        const std::optional<IndependentRegions> first = FirstGrasp(o, mu, q);
        ASSERT_TRUE(first) << file;
        const IndependentRegions& g = *first;
        const GraspPredicate pred(o, mu, q);
        const ArcCertificate cert = CertifyArcs(o, pred, g.I, g.J, g.K);
        ExpectArcsHold(o, mu, q, cert, 3000);
        // Sub-arcs of the sample arcs.
        const int n = o.size();
        const std::array<PositionArc, 3> full{SampleArc(g.I, n), SampleArc(g.J, n), SampleArc(g.K, n)};
        for (size_t f = 0; f < 3; ++f) {
          double d = std::fmod(cert.arcs[f].begin - full[f].begin + n, static_cast<double>(n));
          if (d > n - 1e-9) d -= n;  // a begin a rounding step before the sample arc's
          EXPECT_GE(d, -1e-9) << file;
          EXPECT_LE(d + cert.arcs[f].length, full[f].length + 1e-9) << file;
        }
      }
    }
  }
}

TEST(ArcCertifier, CertifiedArcsKeepTheMarginOfTheirPredicate) {
  // Arcs of grasps planned without a margin, certified with one that their
  // worst contacts do not have: the certificate must trim them to where
  // every contact has quality >= Q, not stop at force closure.
  for (const char* file : {"ellipse40.csv", "blob223.csv"}) {
    const Object o = Scenario(file);
    const int n = o.size();
    const WrenchFrame frame = ObjectWrenchFrame(o);
    const double mu = 0.5;
    const std::optional<IndependentRegions> first = FirstGrasp(o, mu);
    ASSERT_TRUE(first) << file;
    const IndependentRegions& g = *first;
    const ArcCertifier plain(o, GraspPredicate(o, mu));
    // The margin: the quality at the middles, halved, which is far above the
    // quality at the arcs' ends of a grasp as large as the object allows.
    std::array<Contact, 3> middle;
    const std::array<PositionArc, 3> arcs{SampleArc(g.I, n), SampleArc(g.J, n), SampleArc(g.K, n)};
    for (size_t f = 0; f < 3; ++f) middle[f] = plain.ContactAt(arcs[f].at(0.5, n));
    const double q = 0.5 * FerrariCannyQuality(Triple{middle[0], middle[1], middle[2]}, mu, frame);
    ASSERT_GT(q, 0.0) << file;
    const ArcCertificate without = plain.Trim(arcs);
    ASSERT_TRUE(without.certified) << file;
    double worst = 1.0;  // the quality the force-closure arcs reach down to
    std::mt19937_64 rng(3);
    for (int k = 0; k < 2000; ++k) {
      const Triple t{DrawContact(o, plain, without.arcs[0], rng), DrawContact(o, plain, without.arcs[1], rng),
                     DrawContact(o, plain, without.arcs[2], rng)};
      worst = std::min(worst, FerrariCannyQuality(t, mu, frame));
    }
    ASSERT_LT(worst, q) << file << ": the margin would not cut the force-closure arcs";
    const GraspPredicate pred(o, mu, q);
    const ArcCertificate with = ArcCertifier(o, pred).Trim(arcs);
    ExpectArcsHold(o, mu, q, with, 3000);
  }
}

TEST(ArcCertifier, AnchorsBesideMiddlesWhoseVertexConeFails) {
  // A middle at a vertex carries the vertex's whole cone of normals, which
  // can fail where the edges beside it pass. Arcs of one edge centred on
  // vertices whose triple of vertices (with their cones) fails: Trim then
  // closes on points within half an edge of the middles, and where it
  // finds arcs, they hold.
  for (const char* file : {"ellipse40.csv", "blob223.csv"}) {
    const Object o = Scenario(file);
    const int n = o.size();
    const int step = n > 100 ? 5 : 1;
    for (double mu : {0.2, 0.3}) {
      const GraspPredicate pred(o, mu);
      const ArcCertifier c(o, pred);
      int anchored = 0;
      for (int i = 0; i < n && anchored < 3; i += step) {
        for (int j = i + step; j < n && anchored < 3; j += step) {
          for (int k = j + step; k < n && anchored < 3; k += step) {
            const std::array<PositionArc, 3> vertices{PositionArc{i + 1.0, 0.0}, PositionArc{j + 1.0, 0.0},
                                                      PositionArc{k + 1.0, 0.0}};
            if (c.Trim(vertices).certified) continue;
            std::array<PositionArc, 3> arcs;
            for (size_t f = 0; f < 3; ++f) arcs[f] = PositionArc{WrapPosition(vertices[f].begin - 0.5, n), 1.0};
            const ArcCertificate cert = c.Trim(arcs);
            if (!cert.certified) continue;
            ++anchored;
            ExpectArcsHold(o, mu, 0.0, cert, 2000);
          }
        }
      }
      EXPECT_GE(anchored, 1) << file << " mu " << mu << ": no failing vertex triple with passing points beside";
    }
  }
}

TEST(ArcCertifier, TrimsArcsThatReachPastTheForceClosureSpace) {
  // Widen a certified grasp's sample arcs by two samples at each end: the
  // widened arcs fail, and trimming gives certified arcs again.
  const Object o = Scenario("blob223.csv");
  const int n = o.size();
  const double mu = 0.3;
  const std::optional<IndependentRegions> first = FirstGrasp(o, mu);
  ASSERT_TRUE(first);
  const IndependentRegions& g = *first;
  const GraspPredicate pred(o, mu);
  const ArcCertifier c(o, pred);
  std::array<PositionArc, 3> wide{SampleArc(g.I, n), SampleArc(g.J, n), SampleArc(g.K, n)};
  for (auto& a : wide) {
    a.begin = WrapPosition(a.begin - 2.0, n);
    a.length += 4.0;
  }
  long long boxes = 0;
  EXPECT_FALSE(c.FailingBoxes(wide, ArcOptions{}, 16, boxes).empty());
  const ArcCertificate cert = c.Trim(wide);
  EXPECT_GT(cert.rounds, 1);
  ExpectArcsHold(o, mu, 0.0, cert, 3000);
}

// A vertex's cone keeps the Lipschitz bound's radius of a piece that holds
// the vertex at the cone's half width, however short the piece. Boxes with
// one finger on a whole sample arc of a planned grasp and the other two on
// the last 1/32 of an edge up to a vertex (with its cone), near the
// boundary of the force-closure space: they are decided by splitting the
// piece of the largest radius (the cones) first. Halving the longest piece
// first, down to the resolution around the cones, took 330 000 boxes for
// these, and up to 10 083 for one (41 500 and 1 577 now).
TEST(ArcCertifier, SplitsThePieceOfTheLargestRadiusFirst) {
  const Object o = MakeScalingObject("irregular", 223);
  const int n = o.size();
  const double mu = 0.3;
  const std::optional<IndependentRegions> first = FirstGrasp(o, mu);
  ASSERT_TRUE(first);
  const IndependentRegions& g = *first;
  const ArcCertifier c(o, GraspPredicate(o, mu));
  const double step = ArcOptions{}.resolution;
  ArcOptions options;
  options.max_boxes = 20000;
  const PositionArc whole = SampleArc(g.I, n);
  long long total = 0, worst = 0;
  int passing = 0;
  for (int a = 0; a < g.J.count; a += 2) {
    for (int b = 0; b < g.K.count; b += 2) {
      const double v = g.J.at(a, n) + 1.0, w = g.K.at(b, n) + 1.0;
      const ArcBox box{whole, PositionArc{WrapPosition(v - step, n), step},
                       PositionArc{WrapPosition(w - step, n), step}};
      long long boxes = 0;
      passing += c.FailingBoxes(box, options, 1, boxes).empty();
      ASSERT_LT(boxes, options.max_boxes) << a << " " << b;
      total += boxes;
      worst = std::max(worst, boxes);
    }
  }
  EXPECT_GT(passing, 0);
  EXPECT_LT(total, 100000);
  EXPECT_LT(worst, 4000);
}

// A memory passed from Trim to Trim changes no certificate: the grasps of a
// plan, certified twice round through one memory (so that each starts from
// the tables of another grasp's arcs, whose node keys mean other boxes),
// give the arcs, rounds and boxes of fresh certificates.
TEST(ArcCertifier, ReusedMemoryGivesTheSameCertificates) {
  const Object o = Scenario("blob223.csv");
  const int n = o.size();
  const double mu = 0.3;
  PlannerOptions opt;
  opt.max_grasps = 3;
  const Plan plan = MakeRegionPlanner("optimal")->Run(o, mu, opt);
  ASSERT_EQ(plan.grasps.size(), 3U);
  const GraspPredicate pred(o, mu);
  const ArcCertifier c(o, pred);
  ArcCertifier::TrimMemory memory;
  for (int round = 0; round < 2; ++round) {
    for (const IndependentRegions& g : plan.grasps) {
      const ArcBox arcs{SampleArc(g.I, n), SampleArc(g.J, n), SampleArc(g.K, n)};
      const ArcCertificate fresh = c.Trim(arcs);
      const ArcCertificate reused = c.Trim(arcs, {}, &memory);
      EXPECT_EQ(reused.certified, fresh.certified);
      EXPECT_EQ(reused.rounds, fresh.rounds);
      EXPECT_EQ(reused.boxes, fresh.boxes);
      for (size_t f = 0; f < 3; ++f) {
        EXPECT_EQ(reused.arcs[f].begin, fresh.arcs[f].begin) << f;
        EXPECT_EQ(reused.arcs[f].length, fresh.arcs[f].length) << f;
      }
    }
  }
}

TEST(ArcCertifier, CertifiedLengthsAreInvariantUnderRotationScalingAndShift) {
  const Object o = Scenario("kidney180.csv");
  const int n = o.size();
  const double mu = 0.5;
  const std::optional<IndependentRegions> first = FirstGrasp(o, mu);
  ASSERT_TRUE(first);
  const IndependentRegions& g = *first;
  const GraspPredicate pred(o, mu);
  const ArcCertificate base = CertifyArcs(o, pred, g.I, g.J, g.K);
  ASSERT_TRUE(base.certified);
  const Object moved = testing::Transformed(o, 0.7, 3.5, {2.0, -1.0});
  const GraspPredicate pm(moved, mu);
  const ArcCertificate m = CertifyArcs(moved, pm, g.I, g.J, g.K);
  const int shift = 17;
  const Object shifted = testing::Shifted(o, shift);  // sample i of o is sample i - shift of shifted
  const GraspPredicate ps(shifted, mu);
  auto back = [&](CyclicInterval r) { return CyclicInterval{(r.first - shift + n) % n, r.count}; };
  const ArcCertificate s = CertifyArcs(shifted, ps, back(g.I), back(g.J), back(g.K));
  for (size_t f = 0; f < 3; ++f) {
    // A cyclic shift changes no number: the same arcs, shifted.
    EXPECT_NEAR(s.arcs[f].length, base.arcs[f].length, 1e-9) << f;
    EXPECT_NEAR(WrapPosition(s.arcs[f].begin + shift, n), base.arcs[f].begin, 1e-9) << f;
    // Rotation and scaling change the rounding of every bound, and where a
    // box is undecided at the resolution the trimming may cut differently:
    // the lengths agree to a few resolution steps.
    EXPECT_NEAR(m.arcs[f].length, base.arcs[f].length, 4.0 / 32) << f;
  }
}

}  // namespace
}  // namespace trigrasp
