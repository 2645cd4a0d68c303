#include "trigrasp/sim/geometry.hpp"

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/judge.hpp"

#include "support/test_objects.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <regex>

namespace trigrasp::sim {
namespace {

void ExpectValidPieces(const SimObject& o) {
  double area = 0.0;
  for (const auto& piece : o.pieces) {
    ASSERT_GE(piece.size(), 3u);
    ASSERT_LE(piece.size(), 8u);
    for (size_t i = 0; i < piece.size(); ++i) {
      const auto& a = piece[i];
      const auto& b = piece[(i + 1) % piece.size()];
      const auto& c = piece[(i + 2) % piece.size()];
      EXPECT_GT(Cross(b - a, c - b), 0.0) << "piece not strictly convex";
      for (size_t j = i + 1; j < piece.size(); ++j) EXPECT_GE((a - piece[j]).norm(), 0.01);
    }
    area += ComputeMassProperties(piece).area;
  }
  if (o.dropped_pieces == 0 && o.merged_vertices == 0) {
    EXPECT_NEAR(area, o.area, 1e-9 * o.area);
  }
}

TEST(Geometry, EllipseIsScaledToDiameterTwoAndCutIntoValidPieces) {
  const SimObject o = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  EXPECT_NEAR(o.diameter, 2.0, 1e-12);
  EXPECT_NEAR(o.length_scale, 1.0 / 3.0, 1e-12);
  ExpectValidPieces(o);
  EXPECT_EQ(o.dropped_pieces, 0);
  // Convex with 40 vertices: at least 40 / 6 pieces of <= 8 vertices.
  EXPECT_GE(o.pieces.size(), 6u);
}

TEST(Geometry, ConcaveObjectsAreTiledByConvexPieces) {
  for (const Object& obj : BuiltinJudgeObjects()) {
    const SimObject o = PrepareObject(obj);
    ExpectValidPieces(o);
    EXPECT_EQ(o.dropped_pieces, 0) << obj.name;
  }
}

TEST(Geometry, MassPropertiesMatchARectangle) {
  // 2 x 1 rectangle, offset: area 2, centroid (4, 1.5), polar moment (4 + 1) * 2 / 12.
  const MassProperties m = ComputeMassProperties({{3, 1}, {5, 1}, {5, 2}, {3, 2}});
  EXPECT_NEAR(m.area, 2.0, 1e-12);
  EXPECT_NEAR(m.centroid.x(), 4.0, 1e-12);
  EXPECT_NEAR(m.centroid.y(), 1.5, 1e-12);
  EXPECT_NEAR(m.inertia, 10.0 / 12.0, 1e-12);
  // Clockwise order gives the same values.
  const MassProperties w = ComputeMassProperties({{3, 2}, {5, 2}, {5, 1}, {3, 1}});
  EXPECT_NEAR(w.area, 2.0, 1e-12);
  EXPECT_NEAR(w.inertia, 10.0 / 12.0, 1e-12);
}

TEST(Geometry, DiscInertiaApproachesHalfMR2) {
  const SimObject o = PrepareObject(MakeDisc(256, 0.05));
  EXPECT_NEAR(o.radius_of_gyration, std::sqrt(0.5), 1e-3);
}

TEST(Geometry, ContactInsideAnEdgeHasTheEdgeNormal) {
  const SimObject o = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  const ContactGeometry g = LocateContact(o, 12.25, 0.02, 0.01);
  const Eigen::Vector2d a = o.points_engine[11];
  const Eigen::Vector2d b = o.points_engine[12];
  const Eigen::Vector2d expected_p = a + 0.25 * (b - a);
  EXPECT_NEAR((g.p_engine - expected_p).norm(), 0.0, 1e-12);
  const Eigen::Vector2d d = (b - a).normalized();
  EXPECT_NEAR(g.normal_engine.dot(d), 0.0, 1e-12);
  // Inward: the centre of mass (origin) is on the normal's side.
  EXPECT_GT(g.normal_engine.dot(-g.p_engine), 0.0);
  EXPECT_NEAR((g.finger_centre_engine - (g.p_engine - 0.03 * g.normal_engine)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(g.moved_out);
  EXPECT_EQ(g.local_faceting, 0.0);
}

TEST(Geometry, ContactAtAVertexHasTheBisectorAndItsFaceting) {
  const SimObject o = PrepareObject(MakeDisc(40, 1.0));
  const ContactGeometry g = LocateContact(o, 5.0, 0.02, 0.01);
  EXPECT_NEAR((g.p_engine - o.points_engine[4]).norm(), 0.0, 1e-12);
  // On a regular polygon the bisector points at the centre.
  EXPECT_NEAR((g.normal_engine + o.points_engine[4].normalized()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(g.local_faceting, std::numbers::pi / 40.0, 1e-9);
}

TEST(Geometry, DiscInAConcaveCornerIsMovedOutUntilItOnlyTouches) {
  // An L-shaped hexagon with a reflex corner at (1, 1).
  const Object l = testing::MakeLShape();
  const SimObject o = PrepareObject(l);
  // s = 3.99: on edge 3 -> 4, very close to the reflex corner (sample 4).
  const ContactGeometry g = LocateContact(o, 3.99, 0.02, 0.01);
  EXPECT_TRUE(g.moved_out);
  EXPECT_GT(g.local_faceting, 0.0);
  // The disc touches the boundary at its reach and nowhere closer.
  double nearest = 1e9;
  for (size_t e = 0; e < o.collision.size(); ++e) {
    const auto& a = o.collision[e];
    const auto& b = o.collision[(e + 1) % o.collision.size()];
    const double t = std::clamp((g.finger_centre_engine - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (g.finger_centre_engine - (a + t * (b - a))).norm());
  }
  EXPECT_NEAR(nearest, 0.03, 1e-6);
}

TEST(Geometry, PositionsOutsideTheBoundaryAreRejected) {
  const SimObject o = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  for (double s : {0.99, 41.0, 1e9, std::nan("")}) {
    try {
      LocateContact(o, s, 0.02, 0.01);
      FAIL() << "accepted s = " << s;
    } catch (const InputError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex("contact position .* outside \\[1, 41\\)"))) << e.what();
    }
  }
}

TEST(Geometry, ArcLengthAndPositionAreInverse) {
  const SimObject o = PrepareObject(BuiltinJudgeObjects()[1]);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(1.0, o.object.size() + 1.0);
  for (int k = 0; k < 200; ++k) {
    const double s = u(rng);
    EXPECT_NEAR(PositionAtArc(o, ArcAtPosition(o, s)), s, 1e-9);
  }
  EXPECT_NEAR(ArcAtPosition(o, 1.0), 0.0, 1e-15);
}

TEST(Geometry, ClockwiseInputGivesTheSameCollisionShape) {
  Object cw = MakeEllipse(40, 1.0, 3.0);
  std::reverse(cw.points.begin(), cw.points.end());
  const SimObject a = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  const SimObject b = PrepareObject(MakeObject(cw.points));
  EXPECT_NEAR(a.area, b.area, 1e-12);
  EXPECT_GT(SignedArea(b.collision), 0.0);
  // Edge 1 -> 2 of the reversed order is edge 39 -> 40 of the original.
  const ContactGeometry ga = LocateContact(a, 39.5, 0.02, 0.01);
  const ContactGeometry gb = LocateContact(b, 1.5, 0.02, 0.01);
  EXPECT_NEAR((ga.p_engine - gb.p_engine).norm(), 0.0, 1e-12);
  EXPECT_NEAR((ga.normal_engine - gb.normal_engine).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace trigrasp::sim
