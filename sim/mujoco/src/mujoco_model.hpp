#pragma once
// The MuJoCo model of a scene: checking the scene, its MJCF text, compiling
// it (once per object, in a cache) and calling MuJoCo with its errors
// caught. Private to the adapter.

#include "trigrasp/sim_mujoco/mujoco_engine.hpp"

#include <mujoco/mujoco.h>

#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace trigrasp::sim::mujoco_detail {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Installs the process-wide error and warning handlers once (a magic
/// static: threads that build engines at once install them once).
void InstallHandlers();

/// Runs @p call with MuJoCo's errors caught on this thread: false, with
/// MuJoCo's message in @p error, when MuJoCo raised one (the call was cut
/// short where it raised it; what it was building must be thrown away).
bool CallMujoco(void (*call)(void*), void* context, std::string& error);

/// A finger touches (World::FingerTouches) while MuJoCo lists a contact
/// with the object or its disc is within kTouchMargins margins of a piece:
/// a finger resting on a face is held near one margin off by a stiff soft
/// contact, and MuJoCo drops the contact the moment it leaves the margin.
/// Four margins, like Bullet's contact threshold.
inline constexpr double kTouchMargins = 4.0;

/// Joint and geom layout of every model the adapter builds.
inline constexpr int kObjectDofs = 3;                     // x slide, y slide, z hinge: qpos 0..2
inline int FingerBody(int finger) { return 2 + finger; }  // world 0, object 1
inline int FingerJoint(int finger) { return kObjectDofs + finger; }
/// The object is geom 0 (all its pieces, disc_prism.hpp), finger f's geom 1 + f.
inline constexpr int kObjectGeom = 0;
inline int FingerGeom(int finger) { return 1 + finger; }

/// The compiled models of the last few objects, shared by every world of
/// an engine. Thread-safe.
class ModelCache {
 public:
  explicit ModelCache(const MujocoSettings& settings) : settings_(settings) {}
  /// A model of @p scene's object with its fingers at the origin on x
  /// slides (the world places them). Compiles on a miss. Throws SceneError
  /// when MuJoCo refuses the model.
  std::shared_ptr<const mjModel> Get(const PlanarScene& scene);

 private:
  MujocoSettings settings_;
  std::mutex mutex_;
  std::deque<std::pair<std::string, std::shared_ptr<const mjModel>>> entries_;  // newest last
};

/// @p settings in words (EngineInfo::contact_model).
std::string ContactModelText(const MujocoSettings& settings);

/// The MJCF text of @p scene's object under @p settings (fingers at the
/// origin on x slides).
std::string ModelText(const PlanarScene& scene, const MujocoSettings& settings);

}  // namespace trigrasp::sim::mujoco_detail
