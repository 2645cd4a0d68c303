#include "trigrasp/sim_bullet/bullet_engine.hpp"
#include "trigrasp/fault/fault.hpp"

#include "trigrasp/engine_api/scene_check.hpp"

#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef BT_USE_DOUBLE_PRECISION
#error "trigrasp_sim_bullet must be built against bullet-float64 (BT_USE_DOUBLE_PRECISION)"
#endif

namespace trigrasp::sim {
namespace {

btVector3 ToBt(const Eigen::Vector2d& v, double z = 0.0) { return {v.x(), v.y(), z}; }

// Rotation about z of a transform's basis.
double AngleOf(const btTransform& t) {
  const btMatrix3x3& m = t.getBasis();
  return std::atan2(m[1][0], m[0][0]);
}

// The turn of one step in [-pi, pi). Not WrapAngle (planar.hpp): this one
// rounds the turn to pi's ulp on the way, and the committed Bullet results
// (results/paper, results/margin) were made with it.
double WrapPi(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

// Holds a finger on the line through its start along its axis: one
// constraint row, the in-plane direction across the axis. A finger body has
// linear factor (1, 1, 0) and angular factor 0, so of the four rows a
// btSliderConstraint gives it (two angular, across the axis in the plane and
// along z) this is the only one that moves anything: the others apply
// exactly zero impulses every iteration, and cost a third of the solver's
// time. The row is the slider's own, term for term (btSliderConstraint::
// getInfo2NonVirtual with the anchor static and the finger's frame at its
// centre of mass: direction = column 1 of the slider frame, error =
// fps * erp * direction . (centre - start), default cfm and no limits), so
// trajectories are bitwise those of the slider (checked on the judge's and
// the cross-engine sets).
class FingerAxisConstraint final : public btTypedConstraint {
 public:
  FingerAxisConstraint(btRigidBody& anchor, btRigidBody& finger, const Eigen::Vector2d& axis, const btVector3& start)
      : btTypedConstraint(SLIDER_CONSTRAINT_TYPE, anchor, finger), across_(-axis.y(), axis.x(), 0.0), start_(start) {}

  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = 1;
    info->nub = 1;
  }
  void getInfo2(btConstraintInfo2* info) override {
    for (int i = 0; i < 3; ++i) {
      info->m_J1linearAxis[i] = across_[i];
      info->m_J2linearAxis[i] = -across_[i];
    }
    const btVector3 offset = m_rbB.getCenterOfMassTransform().getOrigin() - start_;
    info->m_constraintError[0] = info->fps * info->erp * across_.dot(offset);
  }
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0.0; }

 private:
  btVector3 across_;  // unit, in the plane, across the axis
  btVector3 start_;   // the finger's centre at creation, world frame
};

// Which (finger, piece) pairs the compound collision may skip in the coming
// step. Bullet tests the bounding box of every piece of a compound against
// each finger every step; for a finger that only ever touches a few of many
// pieces that test is most of the collision time. A world marks the pairs
// whose boxes cannot overlap before each step, and the process-wide
// gCompoundChildShapePairCallback (installed once) drops exactly those, so
// Bullet computes the same contacts as without it.
struct ChildCulling {
  std::array<std::vector<std::uint8_t>, 3> keep;  ///< keep[finger][piece]: let Bullet test the pair.
};

btShapePairCallback g_previous_child_callback = nullptr;

bool KeepCompoundChild(const btCollisionShape* other, const btCollisionShape* child) {
  const auto* culling = static_cast<const ChildCulling*>(child->getUserPointer());
  if (culling != nullptr && other->getUserPointer() == culling &&
      !culling
           ->keep[static_cast<std::size_t>(other->getUserIndex())][static_cast<std::size_t>(child->getUserIndex())]) {
    return false;
  }
  return g_previous_child_callback == nullptr || g_previous_child_callback(other, child);
}

// Installs KeepCompoundChild on first use; a magic static, so worlds created
// on several threads at once install it once and all see it installed.
void InstallChildCulling() {
  static const bool installed = [] {
    g_previous_child_callback = gCompoundChildShapePairCallback;
    gCompoundChildShapePairCallback = &KeepCompoundChild;
    return true;
  }();
  (void)installed;
}

class BulletWorld final : public World {
 public:
  BulletWorld(const PlanarScene& scene, const BulletSettings& settings);
  ~BulletWorld() override;
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  void SetFingerAxialForce(int finger, double force) override;
  void SetObjectWrench(const Eigen::Vector2d& force_world, double torque) override;
  void Step() override;
  BodyState Object() const override;
  BodyState Finger(int finger) const override;
  bool FingerTouches(int finger) const override;
  OutOfPlane ObjectOutOfPlane() const;
  // Moves every body to @p state; the constraints keep the axes through the
  // scene's start positions.
  void SetState(const WorldState& state);

 private:
  static btDefaultCollisionConstructionInfo SmallPools();
  void CheckFinger(int finger) const;
  // Marks in culling_ the (finger, piece) pairs whose bounding boxes cannot
  // overlap at the current poses (what collision detection sees next).
  void MarkFarPieces();

  double time_step_;
  double touch_distance_;
  std::array<Eigen::Vector2d, 3> axes_;
  std::array<double, 3> finger_force_{};
  Eigen::Vector2d object_force_ = Eigen::Vector2d::Zero();
  double object_torque_ = 0.0;
  double object_angle_ = 0.0;  // unwrapped, continuous across +-pi

  // Declaration order is construction order; the destructor takes bodies
  // and constraints out of the world before any of these die.
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;

  std::vector<std::unique_ptr<btConvexHullShape>> hulls_;
  std::unique_ptr<btCompoundShape> object_shape_;
  // One sphere per finger (not one shared): the culling callback tells the
  // fingers apart by their shape's user index.
  std::array<std::unique_ptr<btSphereShape>, 3> finger_shapes_;
  ChildCulling culling_;
  // Per piece, body frame: the centre of its bounding box and the squared
  // distance from a finger centre beyond which the piece's box, at any
  // rotation about z, and the finger's box cannot overlap.
  std::vector<btVector3> piece_box_centres_;
  std::vector<double> piece_far_squared_;
  std::unique_ptr<btRigidBody> object_;
  // Body A of the finger constraints: static, never added to the world. One per
  // world, because Bullet's btTypedConstraint::getFixedBody() is a single
  // process-wide body whose constraint lists every world would edit at once.
  btRigidBody anchor_{0.0, nullptr, nullptr};
  std::array<std::unique_ptr<btRigidBody>, 3> fingers_;
  std::array<std::unique_ptr<FingerAxisConstraint>, 3> axis_constraints_;
};

btDefaultCollisionConstructionInfo BulletWorld::SmallPools() {
  // Four bodies need a handful of manifolds; the default pools of 4096
  // dominate world creation.
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

BulletWorld::BulletWorld(const PlanarScene& scene, const BulletSettings& settings)
    : time_step_(scene.time_step), config_(SmallPools()), dispatcher_(&config_),
      world_(&dispatcher_, &broadphase_, &solver_, &config_) {
  if (!(settings.margin > 0.0) || !(scene.time_step > 0.0) || !(scene.object_mass > 0.0) ||
      !(scene.object_inertia > 0.0) || !(scene.finger_radius > 0.0) || !(scene.finger_mass > 0.0) ||
      !(scene.mu > 0.0) || scene.pieces_body.empty()) {
    throw SceneError("bullet: scene violates the PlanarScene invariants (time_step " + std::to_string(scene.time_step) +
                     ", mass " + std::to_string(scene.object_mass) + ", inertia " +
                     std::to_string(scene.object_inertia) + ", mu " + std::to_string(scene.mu) + ")");
  }
  world_.setGravity(btVector3(0, 0, 0));
  btContactSolverInfo& info = world_.getSolverInfo();
  info.m_numIterations = std::max(settings.min_solver_iterations, scene.velocity_iterations) /
                         (experiment::FaultActive(experiment::Fault::kBulletIterations) ? 2 : 1);  // (fault.hpp)
  // Full warm start: the fingers are light and held by a constraint that is not
  // warm started, so a damped contact warm start leaks grip every step.
  info.m_warmstartingFactor = 1.0;

  double radius = 0.0;
  for (const auto& piece : scene.pieces_body) {
    for (const auto& p : piece) radius = std::max(radius, p.norm());
  }
  const double margin = settings.margin;
  // Contacts within a few margins count as touching (Bullet keeps points up
  // to the breaking threshold).
  touch_distance_ = 4.0 * margin;
  // The prism is thick enough that a finger sphere in z = 0 only meets its
  // side walls.
  const double half_thickness = std::max(4.0 * scene.finger_radius, 0.25 * radius);

  // Merging the pieces into larger hulls (Bullet has no vertex cap) was
  // measured: no faster, since support-point cost grows as pairs drop.
  const auto& pieces = scene.pieces_body;
  object_shape_ = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false, static_cast<int>(pieces.size()));
  InstallChildCulling();
  for (int i = 0; i < 3; ++i) {
    auto& shape = finger_shapes_[static_cast<std::size_t>(i)];
    shape = std::make_unique<btSphereShape>(
        scene.finger_radius *
        (experiment::FaultActive(experiment::Fault::kBulletFingerRadius) ? 1.1 : 1.0));  // (fault.hpp)
    shape->setUserPointer(&culling_);
    shape->setUserIndex(i);
    culling_.keep[static_cast<std::size_t>(i)].assign(pieces.size(), 1);
  }
  btVector3 finger_box_min;
  btVector3 finger_box_max;
  finger_shapes_[0]->getAabb(btTransform::getIdentity(), finger_box_min, finger_box_max);
  const double finger_half = 0.5 * (finger_box_max.x() - finger_box_min.x());
  for (const auto& piece : pieces) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (const auto& p : piece) {
      hull->addPoint(ToBt(p, -half_thickness), false);
      hull->addPoint(ToBt(p, half_thickness), false);
    }
    hull->setMargin(margin);
    hull->recalcLocalAabb();
    hull->setUserPointer(&culling_);
    hull->setUserIndex(static_cast<int>(hulls_.size()));
    // Bullet's box of the piece at pose (R, t) is centred at R c + t with
    // half extents |R| h: within |h| of the centre along x and along y for a
    // rotation about z. Boxes that overlap have centres within
    // sqrt(2) (|h| + finger half extent); the factor covers rounding.
    btVector3 box_min;
    btVector3 box_max;
    hull->getAabb(btTransform::getIdentity(), box_min, box_max);
    const double half = std::hypot(0.5 * (box_max.x() - box_min.x()), 0.5 * (box_max.y() - box_min.y()));
    piece_box_centres_.push_back(0.5 * (box_min + box_max));
    piece_far_squared_.push_back(2.0 * (half + finger_half) * (half + finger_half) * (1.0 + 1e-6));
    object_shape_->addChildShape(btTransform::getIdentity(), hull.get());
    hulls_.push_back(std::move(hull));
  }
  object_shape_->setMargin(margin);

  // Exact planar inertia about z (the scene's); the tilt axes are locked, so
  // their entries only need to be positive.
  const btVector3 inertia(scene.object_inertia, scene.object_inertia, scene.object_inertia);
  btTransform object_pose;
  object_pose.setIdentity();
  object_pose.setOrigin(ToBt(scene.object_position_world));
  object_pose.setRotation(btQuaternion(btVector3(0, 0, 1), scene.object_angle));
  btRigidBody::btRigidBodyConstructionInfo object_info(scene.object_mass, nullptr, object_shape_.get(), inertia);
  object_info.m_startWorldTransform = object_pose;
  object_info.m_friction = 1.0;  // Bullet multiplies the two coefficients.
  object_info.m_restitution = 0.0;
  object_ = std::make_unique<btRigidBody>(object_info);
  object_->setLinearFactor(btVector3(1, 1, 0));
  object_->setAngularFactor(btVector3(0, 0, 1));
  object_->setActivationState(DISABLE_DEACTIVATION);
  object_->setFlags(object_->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  world_.addRigidBody(object_.get());
  object_angle_ = scene.object_angle;

  for (int i = 0; i < 3; ++i) {
    const FingerSpec& spec = scene.fingers[static_cast<std::size_t>(i)];
    axes_[static_cast<std::size_t>(i)] = spec.axis_world.normalized();
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(ToBt(spec.start_world));
    btRigidBody::btRigidBodyConstructionInfo finger_info(
        scene.finger_mass, nullptr, finger_shapes_[static_cast<std::size_t>(i)].get(), btVector3(1, 1, 1));
    finger_info.m_startWorldTransform = pose;
    finger_info.m_friction = scene.mu;
    finger_info.m_restitution = 0.0;
    auto finger = std::make_unique<btRigidBody>(finger_info);
    finger->setLinearFactor(btVector3(1, 1, 0));
    finger->setAngularFactor(btVector3(0, 0, 0));
    finger->setActivationState(DISABLE_DEACTIVATION);
    finger->setFlags(finger->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    world_.addRigidBody(finger.get());

    auto axis_constraint =
        std::make_unique<FingerAxisConstraint>(anchor_, *finger, axes_[static_cast<std::size_t>(i)], pose.getOrigin());
    world_.addConstraint(axis_constraint.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
    fingers_[static_cast<std::size_t>(i)] = std::move(finger);
    axis_constraints_[static_cast<std::size_t>(i)] = std::move(axis_constraint);
  }
}

BulletWorld::~BulletWorld() {
  for (auto& c : axis_constraints_) world_.removeConstraint(c.get());
  for (auto& f : fingers_) world_.removeRigidBody(f.get());
  world_.removeRigidBody(object_.get());
}

void BulletWorld::CheckFinger(int finger) const {
  if (finger < 0 || finger > 2) {
    throw std::out_of_range("bullet: finger index " + std::to_string(finger) + " not in 0..2");
  }
}

void BulletWorld::SetFingerAxialForce(int finger, double force) {
  CheckFinger(finger);
  finger_force_[static_cast<std::size_t>(finger)] = force;
}

void BulletWorld::SetObjectWrench(const Eigen::Vector2d& force_world, double torque) {
  object_force_ = force_world;
  object_torque_ = torque;
}

void BulletWorld::Step() {
  for (std::size_t i = 0; i < 3; ++i) {
    fingers_[i]->applyCentralForce(ToBt(axes_[i] * finger_force_[i]));
    finger_force_[i] = 0.0;
  }
  object_->applyCentralForce(ToBt(object_force_));
  // applyTorque bypasses the friction rows (the object creeps while held);
  // an impulse of T dt before the step is seen by the contact solver.
  object_->applyTorqueImpulse(btVector3(0, 0, object_torque_ * time_step_));
  object_force_.setZero();
  object_torque_ = 0.0;

  MarkFarPieces();
  const double before = AngleOf(object_->getCenterOfMassTransform());
  // maxSubSteps = 0: exactly one internal step of time_step_, no
  // accumulation or interpolation.
  world_.stepSimulation(time_step_, 0, time_step_);
  const double after = AngleOf(object_->getCenterOfMassTransform());
  object_angle_ += WrapPi(after - before);
}

void BulletWorld::SetState(const WorldState& state) {
  auto set = [](btRigidBody& b, const BodyState& s) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(ToBt(s.position));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), s.angle));
    b.setCenterOfMassTransform(t);
    b.setLinearVelocity(ToBt(s.velocity));
    b.setAngularVelocity(btVector3(0, 0, s.angular_velocity));
  };
  set(*object_, state.object);
  object_angle_ = state.object.angle;
  for (std::size_t f = 0; f < 3; ++f) {
    BodyState finger = state.fingers[f];
    finger.angle = 0.0;  // Fingers never turn.
    finger.angular_velocity = 0.0;
    set(*fingers_[f], finger);
  }
}

void BulletWorld::MarkFarPieces() {
  const btTransform& t = object_->getCenterOfMassTransform();
  // The bound assumes a rotation about z only, which the angular factor
  // keeps exact; should the body ever tilt, Bullet tests every pair.
  const btMatrix3x3& r = t.getBasis();
  const bool planar = r[0][2] == 0.0 && r[1][2] == 0.0;
  for (std::size_t f = 0; f < 3; ++f) {
    auto& keep = culling_.keep[f];
    const btVector3 centre = t.invXform(fingers_[f]->getCenterOfMassPosition());
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const btVector3 d = piece_box_centres_[i] - centre;
      keep[i] = !planar || d.x() * d.x() + d.y() * d.y() <= piece_far_squared_[i];
    }
  }
}

BodyState BulletWorld::Object() const {
  const btTransform& t = object_->getCenterOfMassTransform();
  BodyState s;
  s.position = {t.getOrigin().x(), t.getOrigin().y()};
  s.angle = object_angle_;
  s.velocity = {object_->getLinearVelocity().x(), object_->getLinearVelocity().y()};
  s.angular_velocity = object_->getAngularVelocity().z();
  return s;
}

BodyState BulletWorld::Finger(int finger) const {
  CheckFinger(finger);
  const btRigidBody& f = *fingers_[static_cast<std::size_t>(finger)];
  BodyState s;
  s.position = {f.getCenterOfMassPosition().x(), f.getCenterOfMassPosition().y()};
  s.velocity = {f.getLinearVelocity().x(), f.getLinearVelocity().y()};
  return s;
}

bool BulletWorld::FingerTouches(int finger) const {
  CheckFinger(finger);
  const btCollisionObject* f = fingers_[static_cast<std::size_t>(finger)].get();
  const btCollisionObject* o = object_.get();
  const int n = dispatcher_.getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* man = dispatcher_.getManifoldByIndexInternal(m);
    const bool pair = (man->getBody0() == f && man->getBody1() == o) || (man->getBody0() == o && man->getBody1() == f);
    if (!pair) continue;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& p = man->getContactPoint(k);
      if (p.getAppliedImpulse() > 0.0 || p.getDistance() <= touch_distance_) return true;
    }
  }
  return false;
}

OutOfPlane BulletWorld::ObjectOutOfPlane() const {
  const btTransform& t = object_->getCenterOfMassTransform();
  const btVector3 body_z = t.getBasis().getColumn(2);
  OutOfPlane out;
  out.z = t.getOrigin().z();
  out.tilt = std::atan2(std::hypot(body_z.x(), body_z.y()), body_z.z());
  return out;
}

class BulletEngine final : public Engine {
 public:
  explicit BulletEngine(const BulletSettings& settings) : settings_(settings) {}
  EngineInfo Info() const override {
    EngineInfo info;
    info.name = "bullet";
    info.version = std::to_string(btGetVersion() / 100) + "." + std::to_string(btGetVersion() % 100);
    info.planar_native = false;
    info.polygon_skin = settings_.margin;
    return info;
  }
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene) const override {
    CheckPlanarScene(scene, "bullet");
    return std::make_unique<BulletWorld>(scene, settings_);
  }
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene, const WorldState& state) const override {
    CheckPlanarScene(scene, "bullet");
    auto world = std::make_unique<BulletWorld>(scene, settings_);
    world->SetState(state);
    return world;
  }

 private:
  BulletSettings settings_;
};

}  // namespace

std::unique_ptr<Engine> MakeBulletEngine(const BulletSettings& settings) {
  return std::make_unique<BulletEngine>(settings);
}

OutOfPlane ObjectOutOfPlane(const World& world) {
  const auto* bullet = dynamic_cast<const BulletWorld*>(&world);
  if (bullet == nullptr) throw std::invalid_argument("ObjectOutOfPlane: not a Bullet world");
  return bullet->ObjectOutOfPlane();
}

}  // namespace trigrasp::sim
