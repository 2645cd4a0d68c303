// The Bullet adapter driven directly through the World interface: rest,
// the disc squeeze of ENGINES.md against 3 mu F R, the plane constraint and
// the effective friction coefficient.

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/sim_bullet/bullet_engine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace trigrasp::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// The test objects are 0.1 m across, so the margin is 1e-4 of that scale
// rather than the default sized for objects of diameter 2.
std::unique_ptr<Engine> TestEngine() {
  BulletSettings settings;
  settings.margin = 1e-5;
  return MakeBulletEngine(settings);
}

using Polygon = std::vector<Eigen::Vector2d>;

struct MassProperties {
  double mass = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double inertia = 0.0;  // about the centroid
};

// Exact mass properties of a union of counter-clockwise polygons of uniform
// areal density.
MassProperties ComputeMass(const std::vector<Polygon>& pieces, double density) {
  double area = 0.0, jo = 0.0;
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  for (const Polygon& p : pieces) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d& a = p[i];
      const Eigen::Vector2d& b = p[(i + 1) % p.size()];
      const double c = Cross(a, b);
      area += c / 2.0;
      first += c * (a + b) / 6.0;
      jo += c * (a.squaredNorm() + a.dot(b) + b.squaredNorm()) / 12.0;
    }
  }
  MassProperties m;
  m.mass = density * area;
  m.centroid = first / area;
  m.inertia = density * (jo - area * m.centroid.squaredNorm());
  return m;
}

// Scene from pieces given in any frame: moves them so the centroid is the
// body origin and places the object's centroid at the world origin.
PlanarScene MakeScene(std::vector<Polygon> pieces, double density, double mu, double finger_radius) {
  const MassProperties m = ComputeMass(pieces, density);
  for (Polygon& p : pieces) {
    for (Eigen::Vector2d& v : p) v -= m.centroid;
  }
  PlanarScene s;
  s.pieces_body = std::move(pieces);
  s.object_mass = m.mass;
  s.object_inertia = m.inertia;
  s.mu = mu;
  s.finger_radius = finger_radius;
  s.finger_mass = 0.05 * m.mass;
  return s;
}

// A regular n-gon of radius r cut into fans of at most 8 vertices.
std::vector<Polygon> DiscPieces(int n, double r) {
  std::vector<Polygon> pieces;
  for (int start = 0; start < n; start += 6) {
    Polygon p{Eigen::Vector2d::Zero()};
    for (int k = start; k <= std::min(start + 6, n); ++k) {
      const double t = 2 * kPi * k / n;
      p.emplace_back(r * std::cos(t), r * std::sin(t));
    }
    pieces.push_back(p);
  }
  return pieces;
}

Polygon Box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// Fingers at angles 90 + 120 k degrees, a gap off a circle of radius
// reach, pointing at the origin.
void PlaceFingersAround(PlanarScene& s, double reach) {
  for (int k = 0; k < 3; ++k) {
    const double a = kPi / 2 + 2 * kPi * k / 3;
    const Eigen::Vector2d dir = Direction(a);
    s.fingers[static_cast<std::size_t>(k)].start_world = (reach + s.finger_radius + 0.002) * dir;
    s.fingers[static_cast<std::size_t>(k)].axis_world = -dir;
  }
}

void Drive(World& w, double seconds, double grip, const Eigen::Vector2d& force, double torque, double dt) {
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < steps; ++i) {
    for (int f = 0; f < 3; ++f) w.SetFingerAxialForce(f, grip);
    w.SetObjectWrench(force, torque);
    w.Step();
  }
}

// Disc of diameter 0.1 m and 1 kg squeezed by 2 N fingers, mu 0.5; the
// rotation during 1 s of a pure torque applied after 0.5 s of settling.
struct DiscSqueeze {
  static constexpr double kRadius = 0.05, kGrip = 2.0, kMu = 0.5;
  PlanarScene scene;
  DiscSqueeze() {
    const double area = 128 * 0.5 * kRadius * kRadius * std::sin(2 * kPi / 128);
    scene = MakeScene(DiscPieces(128, kRadius), 1.0 / area, kMu, 0.005);
    PlaceFingersAround(scene, kRadius);
  }
  double Rotation(double torque) const {
    auto w = TestEngine()->CreateWorld(scene);
    Drive(*w, 0.5, kGrip, Eigen::Vector2d::Zero(), 0.0, scene.time_step);
    const double a0 = w->Object().angle;
    Drive(*w, 1.0, kGrip, Eigen::Vector2d::Zero(), torque, scene.time_step);
    return std::abs(w->Object().angle - a0);
  }
};

TEST(BulletWorld, InfoNamesTheEngine) {
  const auto e = TestEngine();
  EXPECT_EQ(e->Info().name, "bullet");
  EXPECT_EQ(e->Info().version, "3.24");
  EXPECT_FALSE(e->Info().planar_native);
  EXPECT_EQ(e->Info().polygon_skin, 1e-5);
}

TEST(BulletWorld, FreePolygonAtRestStaysPut) {
  PlanarScene s = MakeScene({Box(0, 0, 0.2, 0.1), Box(0, 0.1, 0.1, 0.2)}, 50.0, 0.5, 0.01);
  s.object_position_world = {0.3, -0.2};
  s.object_angle = 0.7;
  PlaceFingersAround(s, 1.0);  // far away, untouched
  auto w = TestEngine()->CreateWorld(s);
  Drive(*w, 1.0, 0.0, Eigen::Vector2d::Zero(), 0.0, s.time_step);
  const BodyState o = w->Object();
  EXPECT_NEAR(o.position.x(), 0.3, 1e-12);
  EXPECT_NEAR(o.position.y(), -0.2, 1e-12);
  EXPECT_NEAR(o.angle, 0.7, 1e-12);
  for (int f = 0; f < 3; ++f) EXPECT_FALSE(w->FingerTouches(f));
}

TEST(BulletWorld, SqueezedHexagonAtRestStaysPut) {
  // Fingers on alternate faces of a regular hexagon push through the centre:
  // balanced, so the object must not drift.
  Polygon hex;
  for (int k = 0; k < 6; ++k) {
    const double t = 2 * kPi * k / 6;  // vertices at 60 k degrees: faces face 90, 210, 330
    hex.emplace_back(0.06 * std::cos(t), 0.06 * std::sin(t));
  }
  PlanarScene s = MakeScene({hex}, 200.0, 0.5, 0.005);
  PlaceFingersAround(s, 0.06 * std::cos(kPi / 6));
  auto w = TestEngine()->CreateWorld(s);
  Drive(*w, 1.0, 2.0, Eigen::Vector2d::Zero(), 0.0, s.time_step);
  for (int f = 0; f < 3; ++f) EXPECT_TRUE(w->FingerTouches(f)) << "finger " << f;
  const BodyState o = w->Object();
  EXPECT_LT(o.position.norm(), 1e-5);
  EXPECT_LT(std::abs(o.angle), 1e-5);
  EXPECT_LT(o.velocity.norm(), 1e-5);
  // The fingers rest on the faces: centre at face distance + radius + margin.
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(w->Finger(f).position.norm(), 0.06 * std::cos(kPi / 6) + 0.005 + 1e-5, 2e-5);
  }
}

TEST(BulletWorld, DiscHoldsBelowThreeMuFRAndSlipsAbove) {
  const DiscSqueeze disc;
  EXPECT_LT(disc.Rotation(0.14), 0.02);
  EXPECT_GT(disc.Rotation(0.16), 0.5);
}

TEST(BulletWorld, DiscTorqueThresholdWithinTenPercentOfTheory) {
  const DiscSqueeze disc;
  const double theory = 3 * DiscSqueeze::kMu * DiscSqueeze::kGrip * DiscSqueeze::kRadius;
  double hold = 0.5 * theory, slip = 1.5 * theory;
  ASSERT_LT(disc.Rotation(hold), 0.02);
  ASSERT_GT(disc.Rotation(slip), 0.02);
  for (int i = 0; i < 7; ++i) {
    const double mid = 0.5 * (hold + slip);
    (disc.Rotation(mid) < 0.02 ? hold : slip) = mid;
  }
  const double threshold = 0.5 * (hold + slip);
  RecordProperty("torque_threshold_over_3muFR", std::to_string(threshold / theory));
  EXPECT_NEAR(threshold / theory, 1.0, 0.1);
}

TEST(BulletWorld, PlaneConstraintKeepsZAndTiltZero) {
  const DiscSqueeze disc;
  auto w = TestEngine()->CreateWorld(disc.scene);
  Drive(*w, 0.5, 2.0, Eigen::Vector2d::Zero(), 0.0, disc.scene.time_step);
  // Slip the grasp with an off-axis push and a torque: contacts at every
  // angle, object spinning and sliding.
  Drive(*w, 0.5, 2.0, Eigen::Vector2d(1.5, -2.5), 0.3, disc.scene.time_step);
  const OutOfPlane out = ObjectOutOfPlane(*w);
  EXPECT_EQ(out.z, 0.0);
  EXPECT_EQ(out.tilt, 0.0);
  EXPECT_GT(w->Object().position.norm(), 0.01);  // it did move
}

// A block between two fingers pressing with N on opposite faces, pushed
// along the faces: two contacts resist up to 2 mu N.
double BlockSlide(double mu, double normal, double push) {
  PlanarScene s = MakeScene({Box(-0.05, -0.05, 0.05, 0.05)}, 100.0, mu, 0.005);
  s.fingers[0] = {{-0.05 - 0.005 - 0.002, 0.0}, {1.0, 0.0}};
  s.fingers[1] = {{0.05 + 0.005 + 0.002, 0.0}, {-1.0, 0.0}};
  s.fingers[2] = {{0.0, 1.0}, {0.0, -1.0}};  // far away, no force
  auto w = TestEngine()->CreateWorld(s);
  const int settle = 120, hold = 240;
  for (int i = 0; i < settle + hold; ++i) {
    w->SetFingerAxialForce(0, normal);
    w->SetFingerAxialForce(1, normal);
    w->SetObjectWrench({0.0, i < settle ? 0.0 : push}, 0.0);
    w->Step();
  }
  return w->Object().position.y();
}

TEST(BulletWorld, FrictionIsExactlyMu) {
  for (const double mu : {0.2, 0.5, 1.0}) {
    const double limit = 2 * mu * 3.0;
    EXPECT_LT(std::abs(BlockSlide(mu, 3.0, 0.98 * limit)), 1e-3) << "mu " << mu;
    EXPECT_GT(BlockSlide(mu, 3.0, 1.02 * limit), 3e-3) << "mu " << mu;
  }
}

TEST(BulletWorld, FrictionBreakawayWithinOnePercentOfMuN) {
  const double mu = 0.5, normal = 3.0, limit = 2 * mu * normal;
  double hold = 0.5 * limit, slip = 1.5 * limit;
  for (int i = 0; i < 10; ++i) {
    const double mid = 0.5 * (hold + slip);
    (std::abs(BlockSlide(mu, normal, mid)) < 1e-3 ? hold : slip) = mid;
  }
  const double breakaway = 0.5 * (hold + slip);
  RecordProperty("breakaway_over_2muN", std::to_string(breakaway / limit));
  EXPECT_NEAR(breakaway / limit, 1.0, 0.01);
}

TEST(BulletWorld, RejectsABadScene) {
  PlanarScene s = MakeScene({Box(0, 0, 1, 1)}, 1.0, 0.5, 0.01);
  s.mu = 0.0;
  EXPECT_THROW(TestEngine()->CreateWorld(s), SceneError);
}

TEST(BulletWorld, OutOfPlaneRejectsOtherWorlds) {
  struct Other : World {
    void SetFingerAxialForce(int, double) override {}
    void SetObjectWrench(const Eigen::Vector2d&, double) override {}
    void Step() override {}
    BodyState Object() const override { return {}; }
    BodyState Finger(int) const override { return {}; }
    bool FingerTouches(int) const override { return false; }
  };
  EXPECT_THROW(ObjectOutOfPlane(Other{}), std::invalid_argument);
}

}  // namespace
}  // namespace trigrasp::sim
