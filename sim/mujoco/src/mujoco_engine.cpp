#include "trigrasp/sim_mujoco/mujoco_engine.hpp"

#include "disc_prism.hpp"
#include "mujoco_model.hpp"
#include "trigrasp/engine_api/scene_check.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace trigrasp::sim {
namespace {

using namespace mujoco_detail;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct CopyCall {
  const mjModel* source = nullptr;
  mjModel* model = nullptr;
  mjData* data = nullptr;
};

void CopyAndMakeData(void* context) {
  auto* c = static_cast<CopyCall*>(context);
  c->model = mj_copyModel(nullptr, c->source);
  c->data = mj_makeData(c->model);
}

struct StepCall {
  const mjModel* model = nullptr;
  mjData* data = nullptr;
};

void StepOnce(void* context) {
  auto* c = static_cast<StepCall*>(context);
  mj_step(c->model, c->data);
}

class MujocoWorld final : public World {
 public:
  MujocoWorld(const PlanarScene& scene, const mjModel& compiled, double margin)
      : finger_radius_(scene.finger_radius), margin_(margin) {
    CopyCall call{&compiled, nullptr, nullptr};
    std::string error;
    const bool ok = CallMujoco(&CopyAndMakeData, &call, error);
    model_.reset(call.model);
    data_.reset(call.data);
    if (!ok || !model_ || !data_) throw SceneError("mujoco: could not make the world's model and data: " + error);
    // The fingers of the compiled model sit at the origin on x slides:
    // each is moved to its start, its slide turned to its axis.
    for (int f = 0; f < 3; ++f) {
      const FingerSpec& spec = scene.fingers[static_cast<std::size_t>(f)];
      start_[static_cast<std::size_t>(f)] = spec.start_world;
      axis_[static_cast<std::size_t>(f)] = spec.axis_world;
      mjtNum* pos = model_->body_pos + 3 * FingerBody(f);
      pos[0] = spec.start_world.x();
      pos[1] = spec.start_world.y();
      pos[2] = 0.0;
      mjtNum* axis = model_->jnt_axis + 3 * FingerJoint(f);
      axis[0] = spec.axis_world.x();
      axis[1] = spec.axis_world.y();
      axis[2] = 0.0;
    }
    data_->qpos[0] = scene.object_position_world.x();
    data_->qpos[1] = scene.object_position_world.y();
    data_->qpos[2] = scene.object_angle;
  }

  void SetState(const WorldState& state) {
    data_->qpos[0] = state.object.position.x();
    data_->qpos[1] = state.object.position.y();
    data_->qpos[2] = state.object.angle;
    data_->qvel[0] = state.object.velocity.x();
    data_->qvel[1] = state.object.velocity.y();
    data_->qvel[2] = state.object.angular_velocity;
    for (std::size_t f = 0; f < 3; ++f) {
      const BodyState& s = state.fingers[f];
      data_->qpos[kObjectDofs + f] = (s.position - start_[f]).dot(axis_[f]);
      data_->qvel[kObjectDofs + f] = s.velocity.dot(axis_[f]);
    }
  }

  void SetFingerAxialForce(int finger, double force) override { finger_force_[Index(finger)] = force; }
  void SetObjectWrench(const Eigen::Vector2d& force_world, double torque) override {
    object_force_ = force_world;
    object_torque_ = torque;
  }

  void Step() override {
    mjtNum* applied = data_->qfrc_applied;
    applied[0] = object_force_.x();
    applied[1] = object_force_.y();
    applied[2] = object_torque_;
    for (std::size_t f = 0; f < 3; ++f) applied[kObjectDofs + f] = finger_force_[f];
    finger_force_ = {};
    object_force_.setZero();
    object_torque_ = 0.0;
    if (diverged_) return;  // its states stay non-finite
    StepCall call{model_.get(), data_.get()};
    std::string error;
    if (!CallMujoco(&StepOnce, &call, error)) {
      diverged_ = true;  // cut short inside mj_step: the state is not one
      return;
    }
    for (int i = 0; i < model_->nv; ++i) applied[i] = 0.0;
    // MuJoCo resets the whole state (to qpos0, time 0) on a bad number in
    // qpos, qvel or qacc and only counts the warning: that state must never
    // read as a held grasp. Dropped contacts or constraint rows (the lists
    // are sized for the contacts a grasp can have) would be a wrong one.
    const mjWarningStat* w = data_->warning;
    diverged_ = w[mjWARN_BADQPOS].number > 0 || w[mjWARN_BADQVEL].number > 0 || w[mjWARN_BADQACC].number > 0 ||
                w[mjWARN_CONTACTFULL].number > 0 || w[mjWARN_CNSTRFULL].number > 0;
  }

  BodyState Object() const override {
    BodyState s;
    if (diverged_) return NotFinite();
    const mjtNum* q = data_->qpos;
    const mjtNum* v = data_->qvel;
    s.position = {q[0], q[1]};
    s.angle = q[2];
    s.velocity = {v[0], v[1]};
    s.angular_velocity = v[2];
    return s;
  }

  BodyState Finger(int finger) const override {
    const std::size_t f = Index(finger);
    if (diverged_) return NotFinite();
    BodyState s;
    s.position = start_[f] + data_->qpos[kObjectDofs + f] * axis_[f];
    s.velocity = data_->qvel[kObjectDofs + f] * axis_[f];
    return s;
  }

  bool FingerTouches(int finger) const override {
    if (Contacts(finger).count > 0) return true;
    if (diverged_) return false;
    const std::size_t f = Index(finger);
    const Eigen::Vector2d centre = start_[f] + data_->qpos[kObjectDofs + f] * axis_[f];
    const Eigen::Rotation2D<double> to_body(-data_->qpos[2]);
    const Eigen::Vector2d c = to_body * (centre - Eigen::Vector2d(data_->qpos[0], data_->qpos[1]));
    const double reach = finger_radius_ + kTouchMargins * margin_;
    const std::optional<ObjectOutline> object = FindObjectOutline(*model_, kObjectGeom);
    if (!object) return false;
    for (int i = 0; i < object->count; ++i) {
      if (MeasurePointToPolygon(object->Piece(i), c.x(), c.y(), reach).distance <= reach) return true;
    }
    return false;
  }

  MujocoContacts Contacts(int finger) const {
    const int geom = FingerGeom(static_cast<int>(Index(finger)));
    MujocoContacts out;
    for (int i = 0; i < data_->ncon; ++i) {
      const mjContact& c = data_->contact[i];
      const bool pair = (c.geom1 == geom && c.geom2 == kObjectGeom) || (c.geom2 == geom && c.geom1 == kObjectGeom);
      if (!pair || c.exclude != 0) continue;
      ++out.count;
      out.max_tilt = std::max(out.max_tilt, std::asin(std::min(1.0, std::abs(c.frame[2]))));
      out.max_depth = std::max(out.max_depth, c.includemargin - c.dist);
    }
    return out;
  }

 private:
  static std::size_t Index(int finger) {
    if (finger < 0 || finger > 2) {
      throw std::out_of_range("mujoco: finger index " + std::to_string(finger) + " not in 0..2");
    }
    return static_cast<std::size_t>(finger);
  }
  static BodyState NotFinite() {
    BodyState s;
    s.position = {kNaN, kNaN};
    s.angle = kNaN;
    s.velocity = {kNaN, kNaN};
    s.angular_velocity = kNaN;
    return s;
  }

  double finger_radius_;
  double margin_;
  ModelPtr model_;
  DataPtr data_;
  std::array<Eigen::Vector2d, 3> start_{};
  std::array<Eigen::Vector2d, 3> axis_{};
  std::array<double, 3> finger_force_{};
  Eigen::Vector2d object_force_ = Eigen::Vector2d::Zero();
  double object_torque_ = 0.0;
  bool diverged_ = false;
};

class MujocoEngine final : public Engine {
 public:
  explicit MujocoEngine(const MujocoSettings& settings)
      : settings_(settings), cache_(std::make_shared<ModelCache>(settings)) {
    InstallHandlers();
  }
  EngineInfo Info() const override {
    EngineInfo info;
    info.name = "mujoco";
    info.version = mj_versionString();
    info.planar_native = false;
    info.polygon_skin = settings_.margin;
    info.contact_model = ContactModelText(settings_);
    return info;
  }
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene) const override { return Make(scene); }
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene, const WorldState& state) const override {
    auto world = Make(scene);
    world->SetState(state);
    return world;
  }

 private:
  std::unique_ptr<MujocoWorld> Make(const PlanarScene& scene) const {
    CheckPlanarScene(scene, "mujoco");
    return std::make_unique<MujocoWorld>(scene, *cache_->Get(scene), settings_.margin);
  }

  MujocoSettings settings_;
  std::shared_ptr<ModelCache> cache_;  // logically const: a memo of compiled models
};

}  // namespace

std::unique_ptr<Engine> MakeMujocoEngine(const MujocoSettings& settings) {
  return std::make_unique<MujocoEngine>(settings);
}

MujocoContacts FingerContacts(const World& world, int finger) {
  const auto* w = dynamic_cast<const MujocoWorld*>(&world);
  if (w == nullptr) throw std::invalid_argument("FingerContacts: not a MuJoCo world");
  return w->Contacts(finger);
}

}  // namespace trigrasp::sim
