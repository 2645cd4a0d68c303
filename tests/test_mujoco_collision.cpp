// The MuJoCo adapter's closed-form finger-object narrow phase
// (sim/mujoco/src/disc_prism.hpp): the disc-polygon distance against brute
// force, the contacts a world lists against the geometry of the scene
// (under rotation and translation of the object), and MuJoCo's own
// cylinder-mesh function still serving models without the adapter's data.

#include "disc_prism.hpp"
#include "trigrasp/engine_api/scene_check.hpp"
#include "trigrasp/sim_mujoco/mujoco_engine.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace trigrasp::sim {
namespace {

using mujoco_detail::FindObjectOutline;
using mujoco_detail::MeasurePointToPolygon;
using mujoco_detail::ObjectOutlineSize;
using mujoco_detail::StoreObjectOutline;
using Polygon = std::vector<Eigen::Vector2d>;

constexpr double kPi = std::numbers::pi;

// A strictly convex counter-clockwise polygon: points on an ellipse at
// sorted random angles at least 0.3 rad apart.
Polygon RandomConvexPolygon(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> axis(0.2, 1.0);
  const double a = axis(rng), b = axis(rng);
  std::vector<double> angles;
  std::uniform_real_distribution<double> step(0.3, 1.2);
  for (double t = step(rng); t < 2.0 * kPi - 0.3; t += step(rng)) angles.push_back(t);
  while (angles.size() < 3) angles = {0.0, 2.0, 4.0};
  Polygon p;
  for (double t : angles) p.emplace_back(a * std::cos(t), b * std::sin(t));
  return p;
}

// Brute force: the signed distance from p to the boundary of the convex
// polygon (negative inside), from every edge's segment and line.
double BruteSignedDistance(const Polygon& poly, const Eigen::Vector2d& p) {
  double to_boundary = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d a = poly[k], e = poly[(k + 1) % poly.size()] - a;
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    to_boundary = std::min(to_boundary, (a + t * e - p).norm());
    inside = inside && e.x() * (p - a).y() - e.y() * (p - a).x() > 0.0;
  }
  return inside ? -to_boundary : to_boundary;
}

// A compiled model whose geom 0 carries the pieces (the adapter's layout),
// without MJCF: a bare model of one geom and nuser_geom entries.
struct Outlines {
  std::vector<mjtNum> user;
  mjModel model{};
  explicit Outlines(const std::vector<Polygon>& pieces) {
    model.nuser_geom = ObjectOutlineSize(pieces);
    user.assign(static_cast<std::size_t>(model.nuser_geom), 0.0);
    model.geom_user = user.data();
    StoreObjectOutline(pieces, 0.1, 0, model);
  }
};

TEST(DiscPrismDistance, MatchesBruteForceInsideAndOutside) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Polygon poly = RandomConvexPolygon(rng);
    const Outlines o({poly});
    const auto object = FindObjectOutline(o.model, 0);
    ASSERT_TRUE(object.has_value());
    ASSERT_EQ(object->count, 1);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector2d p(coord(rng), coord(rng));
      const double brute = BruteSignedDistance(poly, p);
      const auto near = MeasurePointToPolygon(object->Piece(0), p.x(), p.y(), 10.0);
      ASSERT_NEAR(near.distance, brute, 1e-12) << "trial " << trial << " point " << p.transpose();
      // The engine API's distance (0 inside) agrees too.
      EXPECT_NEAR(std::max(0.0, near.distance), DistanceToPiece(poly, p), 1e-12);
      // The direction is a unit vector from the boundary to the point:
      // stepping back along it by the distance lands on the boundary.
      EXPECT_NEAR(std::hypot(near.nx, near.ny), 1.0, 1e-12);
      const Eigen::Vector2d foot = p - near.distance * Eigen::Vector2d(near.nx, near.ny);
      EXPECT_NEAR(BruteSignedDistance(poly, foot), 0.0, 1e-9);
      (brute < 0.0 ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 1000);
}

TEST(DiscPrismDistance, PointsFurtherThanTheCutoffReturnEarlyAndFar) {
  const Polygon square{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const Outlines o({square});
  const auto piece = FindObjectOutline(o.model, 0)->Piece(0);
  EXPECT_GT(MeasurePointToPolygon(piece, 3.0, 3.0, 0.5).distance, 0.5);
  EXPECT_NEAR(MeasurePointToPolygon(piece, 1.2, 0.0, 0.5).distance, 0.2, 1e-15);
}

TEST(DiscPrismDistance, AGeomWithoutTheDataHasNoOutline) {
  std::vector<mjtNum> user(8, 0.0);
  mjModel model{};
  model.nuser_geom = 8;
  model.geom_user = user.data();
  EXPECT_FALSE(FindObjectOutline(model, 0).has_value());
  model.nuser_geom = 0;
  EXPECT_FALSE(FindObjectOutline(model, 0).has_value());
}

// A scene of two unit squares side by side, joined at x = 0 (a 2 x 1 box),
// with finger 1 at `gap` off the right face of the right square, the others
// far away; the object at `position`, turned by `angle`.
PlanarScene TwoSquares(double gap, const Eigen::Vector2d& position, double angle) {
  PlanarScene s;
  s.pieces_body = {{{-1, -0.5}, {0, -0.5}, {0, 0.5}, {-1, 0.5}}, {{0, -0.5}, {1, -0.5}, {1, 0.5}, {0, 0.5}}};
  s.object_position_world = position;
  s.object_angle = angle;
  s.object_mass = 2.0;
  s.object_inertia = 2.0 * (1.0 + 4.0) / 12.0;
  const Eigen::Rotation2D<double> turn(angle);
  const auto place = [&](const Eigen::Vector2d& body, const Eigen::Vector2d& axis_body) {
    return FingerSpec{position + turn * body, turn * axis_body};
  };
  s.fingers[0] = place({1.0 + s.finger_radius + gap, 0.1}, {-1, 0});
  s.fingers[1] = place({-0.5, 3.0}, {0, -1});
  s.fingers[2] = place({-0.5, -3.0}, {0, 1});
  return s;
}

TEST(DiscPrismContacts, OneContactWithinTheMarginNoneBeyondItUnderRotation) {
  const auto engine = MakeMujocoEngine();
  const double margin = MujocoSettings{}.margin;
  for (const double angle : {0.0, 0.7, -2.9}) {
    const Eigen::Vector2d position(0.3 * angle, -0.2);
    for (const double gap : {0.5 * margin, 0.9 * margin}) {
      const auto world = engine->CreateWorld(TwoSquares(gap, position, angle));
      world->Step();
      const MujocoContacts c = FingerContacts(*world, 0);
      EXPECT_EQ(c.count, 1) << "angle " << angle << " gap " << gap;
      EXPECT_EQ(c.max_tilt, 0.0);
      // includemargin - dist: the margin less the gap, as the disc barely moved.
      EXPECT_NEAR(c.max_depth, margin - gap, 0.05 * margin);
      EXPECT_EQ(FingerContacts(*world, 1).count, 0);
    }
    const auto far = engine->CreateWorld(TwoSquares(2.0 * margin, position, angle));
    far->Step();
    EXPECT_EQ(FingerContacts(*far, 0).count, 0) << "angle " << angle;
  }
}

TEST(DiscPrismContacts, ADiscOnTheJoinOfTwoPiecesTouchesBoth) {
  const auto engine = MakeMujocoEngine();
  PlanarScene s = TwoSquares(1.0, Eigen::Vector2d::Zero(), 0.0);
  // Finger 2 pushes down onto the top face where the two squares meet.
  s.fingers[1] = {Eigen::Vector2d(0.0, 0.5 + s.finger_radius + 0.5 * MujocoSettings{}.margin), {0, -1}};
  const auto world = engine->CreateWorld(s);
  world->Step();
  EXPECT_EQ(FingerContacts(*world, 1).count, 2);
}

// MuJoCo's own function still serves a cylinder-mesh pair of a model the
// adapter did not build (no pieces in geom_user).
TEST(DiscPrismContacts, OtherModelsKeepMujocosOwnCylinderMeshCollision) {
  const auto engine = MakeMujocoEngine();  // installs the collision function
  const char* xml =
      "<mujoco><asset><mesh name=\"box\" vertex=\"-1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 "
      "1\"/></asset><worldbody><geom type=\"mesh\" mesh=\"box\"/><body pos=\"1.15 0 0\"><freejoint/>"
      "<geom type=\"cylinder\" size=\"0.2 0.5\"/></body></worldbody></mujoco>";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  ASSERT_EQ(mj_makeEmptyFileVFS(&vfs, "m.xml", static_cast<int>(std::strlen(xml))), 0);
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, "m.xml")], xml, std::strlen(xml));
  char error[500] = "";
  mjModel* m = mj_loadXML("m.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  ASSERT_EQ(d->ncon, 1);
  EXPECT_NEAR(d->contact[0].dist, -0.05, 1e-3);  // the cylinder 0.05 into the box's face
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace
}  // namespace trigrasp::sim
