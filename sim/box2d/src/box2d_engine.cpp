#include "trigrasp/sim_box2d/box2d_engine.hpp"

#include "trigrasp/engine_api/scene_check.hpp"
#include "trigrasp/fault/fault.hpp"
#include "trigrasp/planner/object.hpp"

#include <box2d/box2d.h>

#include <cmath>
#include <numbers>
#include <sstream>

// Box2D 2.4.1 times every b2World::Step for b2World::GetProfile(): seven
// timers a step, each a gettimeofday call, 15-20% of a step of an object
// held by three fingers. trigrasp never reads the profile, so these
// definitions replace the library's (the shared library calls b2Timer
// through its PLT, so the program's definitions take precedence): the
// profile reads 0 and nothing else changes. Were the library ever built to
// bind its own symbols, these would go unused and the steps would only be
// slower.
b2Timer::b2Timer() {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace trigrasp::sim {
namespace {

// The checks b2PolygonShape::Set asserts on, done in double before it sees
// the points: vertex count, welded points, a hull of at least 3 vertices.
void CheckPiece(const std::vector<Eigen::Vector2d>& piece, size_t index) {
  std::ostringstream m;
  if (piece.size() < 3 || piece.size() > static_cast<size_t>(b2_maxPolygonVertices)) {
    m << "box2d: piece " << index << " has " << piece.size() << " vertices (need 3.." << b2_maxPolygonVertices << ")";
    throw SceneError(m.str());
  }
  double area2 = 0.0;
  for (size_t i = 0; i < piece.size(); ++i) {
    const auto& a = piece[i];
    const auto& b = piece[(i + 1) % piece.size()];
    const auto& c = piece[(i + 2) % piece.size()];
    if (!a.allFinite()) {
      m << "box2d: piece " << index << " has a non-finite vertex";
      throw SceneError(m.str());
    }
    for (size_t j = i + 1; j < piece.size(); ++j) {
      if ((a - piece[j]).norm() < 4.0 * 0.5 * b2_linearSlop) {
        m << "box2d: piece " << index << " has vertices " << i << " and " << j << " closer than "
          << 2.0 * b2_linearSlop;
        throw SceneError(m.str());
      }
    }
    if (Cross(b - a, c - b) <= 0) {
      m << "box2d: piece " << index << " is not strictly convex counter-clockwise at vertex " << (i + 1) % piece.size();
      throw SceneError(m.str());
    }
    area2 += Cross(a, b);
  }
  if (!(area2 > 2e-6)) {
    m << "box2d: piece " << index << " has area " << 0.5 * area2;
    throw SceneError(m.str());
  }
}

class Box2dWorld final : public World {
 public:
  explicit Box2dWorld(const PlanarScene& scene)
      : world_(b2Vec2(0.0f, 0.0f)),
        time_step_(static_cast<float>(scene.time_step * (experiment::FaultActive(experiment::Fault::kBox2dTimeStep)
                                                             ? 1.1
                                                             : 1.0))),  // (fault.hpp)
        velocity_iterations_(scene.velocity_iterations), position_iterations_(scene.position_iterations) {
    b2BodyDef ground_def;
    ground_ = world_.CreateBody(&ground_def);

    b2BodyDef object_def;
    object_def.type = b2_dynamicBody;
    object_def.position.Set(static_cast<float>(scene.object_position_world.x()),
                            static_cast<float>(scene.object_position_world.y()));
    object_def.angle = static_cast<float>(scene.object_angle);
    object_def.bullet = false;
    object_def.allowSleep = false;
    object_ = world_.CreateBody(&object_def);
    for (const auto& piece : scene.pieces_body) {
      b2Vec2 v[b2_maxPolygonVertices];
      for (size_t i = 0; i < piece.size(); ++i)
        v[i].Set(static_cast<float>(piece[i].x()), static_cast<float>(piece[i].y()));
      b2PolygonShape shape;
      shape.Set(v, static_cast<int32>(piece.size()));
      b2FixtureDef fd;
      fd.shape = &shape;
      fd.density = 0.0f;  // Mass data is set exactly below.
      // Mixing is sqrt(mu * mu) = mu.
      fd.friction = static_cast<float>(
          scene.mu * experiment::FaultScale(experiment::Fault::kBox2dFrictionLow, 0.9));  // (fault.hpp)
      fd.restitution = 0.0f;
      object_->CreateFixture(&fd);
    }
    b2MassData md;
    md.mass = static_cast<float>(scene.object_mass);
    md.center.SetZero();
    md.I = static_cast<float>(scene.object_inertia);
    object_->SetMassData(&md);

    const float r = static_cast<float>(scene.finger_radius);
    const float density =
        static_cast<float>(scene.finger_mass / (std::numbers::pi * scene.finger_radius * scene.finger_radius));
    for (int f = 0; f < 3; ++f) {
      const FingerSpec& spec = scene.fingers[static_cast<size_t>(f)];
      b2BodyDef bd;
      bd.type = b2_dynamicBody;
      bd.position.Set(static_cast<float>(spec.start_world.x()), static_cast<float>(spec.start_world.y()));
      bd.fixedRotation = true;  // A rolling disc would not resist sliding.
      bd.allowSleep = false;
      fingers_[static_cast<size_t>(f)] = world_.CreateBody(&bd);
      b2CircleShape circle;
      circle.m_radius = r;
      b2FixtureDef fd;
      fd.shape = &circle;
      fd.density = density;
      fd.friction = static_cast<float>(
          scene.mu * experiment::FaultScale(experiment::Fault::kBox2dFrictionLow, 0.9));  // (fault.hpp)
      fd.restitution = 0.0f;
      fd.filter.groupIndex = -1;  // Fingers never collide with each other.
      fingers_[static_cast<size_t>(f)]->CreateFixture(&fd);
      axes_[static_cast<size_t>(f)] =
          b2Vec2(static_cast<float>(spec.axis_world.x()), static_cast<float>(spec.axis_world.y()));
      b2PrismaticJointDef jd;
      jd.Initialize(ground_, fingers_[static_cast<size_t>(f)], fingers_[static_cast<size_t>(f)]->GetPosition(),
                    axes_[static_cast<size_t>(f)]);
      jd.enableLimit = false;
      jd.enableMotor = false;
      world_.CreateJoint(&jd);
    }
  }

  // Moves every body to @p state; the joints keep the axes through the
  // scene's start positions.
  void SetState(const WorldState& state) {
    auto set = [](b2Body* b, const BodyState& s) {
      b->SetTransform(b2Vec2(static_cast<float>(s.position.x()), static_cast<float>(s.position.y())),
                      static_cast<float>(s.angle));
      b->SetLinearVelocity(b2Vec2(static_cast<float>(s.velocity.x()), static_cast<float>(s.velocity.y())));
      b->SetAngularVelocity(static_cast<float>(s.angular_velocity));
    };
    set(object_, state.object);
    for (size_t f = 0; f < 3; ++f) set(fingers_[f], state.fingers[f]);
  }

  void SetFingerAxialForce(int finger, double force) override {
    finger_force_[static_cast<size_t>(finger)] = static_cast<float>(force);
  }
  void SetObjectWrench(const Eigen::Vector2d& force_world, double torque) override {
    object_force_.Set(static_cast<float>(force_world.x()), static_cast<float>(force_world.y()));
    object_torque_ = static_cast<float>(torque);
  }
  void Step() override {
    for (int f = 0; f < 3; ++f) {
      b2Body* b = fingers_[static_cast<size_t>(f)];
      b->ApplyForceToCenter(finger_force_[static_cast<size_t>(f)] * axes_[static_cast<size_t>(f)], true);
      finger_force_[static_cast<size_t>(f)] = 0.0f;
    }
    object_->ApplyForceToCenter(object_force_, true);
    object_->ApplyTorque(object_torque_, true);
    object_force_.SetZero();
    object_torque_ = 0.0f;
    world_.Step(time_step_, velocity_iterations_, position_iterations_);
  }
  BodyState Object() const override { return State(object_); }
  BodyState Finger(int finger) const override { return State(fingers_[static_cast<size_t>(finger)]); }
  bool FingerTouches(int finger) const override {
    for (const b2ContactEdge* e = fingers_[static_cast<size_t>(finger)]->GetContactList(); e; e = e->next) {
      if (e->other == object_ && e->contact->IsTouching() && e->contact->GetManifold()->pointCount > 0) return true;
    }
    return false;
  }

 private:
  static BodyState State(const b2Body* b) {
    BodyState s;
    s.position = {b->GetPosition().x, b->GetPosition().y};
    s.angle = b->GetAngle();
    s.velocity = {b->GetLinearVelocity().x, b->GetLinearVelocity().y};
    s.angular_velocity = b->GetAngularVelocity();
    return s;
  }

  b2World world_;
  b2Body* ground_ = nullptr;
  b2Body* object_ = nullptr;
  std::array<b2Body*, 3> fingers_{};
  std::array<b2Vec2, 3> axes_{};
  std::array<float, 3> finger_force_{};
  b2Vec2 object_force_{0.0f, 0.0f};
  float object_torque_ = 0.0f;
  float time_step_;
  int32 velocity_iterations_;
  int32 position_iterations_;
};

}  // namespace

EngineInfo Box2dEngine::Info() const {
  EngineInfo info;
  info.name = "box2d";
  info.version = TRIGRASP_BOX2D_VERSION;
  info.planar_native = true;
  info.polygon_skin = b2_polygonRadius;
  return info;
}

std::unique_ptr<World> Box2dEngine::CreateWorld(const PlanarScene& scene, const WorldState& state) const {
  auto world = CreateWorld(scene);
  static_cast<Box2dWorld&>(*world).SetState(state);
  return world;
}

std::unique_ptr<World> Box2dEngine::CreateWorld(const PlanarScene& scene) const {
  CheckPlanarScene(scene, "box2d");
  std::ostringstream m;
  if (scene.pieces_body.empty()) throw SceneError("box2d: scene has no object pieces");
  for (size_t i = 0; i < scene.pieces_body.size(); ++i) CheckPiece(scene.pieces_body[i], i);
  if (!(scene.object_mass > 0) || !(scene.object_inertia > 0) || !(scene.finger_mass > 0) ||
      !(scene.finger_radius > 0) || !(scene.time_step > 0) || !(scene.mu > 0) || !std::isfinite(scene.mu)) {
    m << "box2d: scene needs positive mass " << scene.object_mass << ", inertia " << scene.object_inertia
      << ", finger mass " << scene.finger_mass << ", finger radius " << scene.finger_radius << ", time step "
      << scene.time_step << " and mu " << scene.mu;
    throw SceneError(m.str());
  }
  for (const auto& f : scene.fingers) {
    if (!f.start_world.allFinite() || !(std::abs(f.axis_world.norm() - 1.0) < 1e-6)) {
      throw SceneError("box2d: finger needs a finite start and a unit axis");
    }
  }
  return std::make_unique<Box2dWorld>(scene);
}

}  // namespace trigrasp::sim
