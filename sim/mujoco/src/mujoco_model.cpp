#include "mujoco_model.hpp"

#include "disc_prism.hpp"

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace trigrasp::sim::mujoco_detail {
namespace {

// Where MuJoCo's error handler returns to: the innermost CallMujoco of this
// thread, or none. Thread-local, so the one process-wide handler never
// touches another thread's state.
thread_local std::jmp_buf* t_jump = nullptr;
thread_local char t_message[512] = "";

// MuJoCo's default error handler prints, appends to MUJOCO_LOG.TXT and
// exits; this one keeps the message and returns to the adapter.
void OnError(const char* message) {
  std::snprintf(t_message, sizeof t_message, "%s", message);
  if (t_jump != nullptr) std::longjmp(*t_jump, 1);
  // Raised outside every adapter call (no MuJoCo function is called
  // outside one): MuJoCo then carries on after mju_error as it does with a
  // handler that returns.
}

// Warnings that have an mjData are counted in mjData.warning, which the
// worlds read after every step; the text would only be printed and logged.
void OnWarning(const char*) {}

void AppendBytes(std::string& key, double v) {
  char bytes[sizeof v];
  std::memcpy(bytes, &v, sizeof v);
  key.append(bytes, sizeof v);
}

// The scene's fields a compiled model depends on (not the fingers' or the
// object's start poses, which each world sets).
std::string ObjectKey(const PlanarScene& s) {
  std::string key;
  for (const auto& piece : s.pieces_body) {
    AppendBytes(key, static_cast<double>(piece.size()));
    for (const auto& p : piece) {
      AppendBytes(key, p.x());
      AppendBytes(key, p.y());
    }
  }
  for (double v : {s.object_mass, s.object_inertia, s.mu, s.finger_radius, s.finger_mass, s.time_step}) {
    AppendBytes(key, v);
  }
  return key;
}

// Contacts one finger can hold with the object at once (a disc touches
// the few pieces that meet where it rests), and what that sizes.
constexpr int kContactsPerFinger = 8;

struct LoadCall {
  const mjVFS* vfs = nullptr;
  char* error = nullptr;
  int error_size = 0;
  mjModel* model = nullptr;
};

void Load(void* context) {
  auto* c = static_cast<LoadCall*>(context);
  c->model = mj_loadXML("trigrasp.xml", c->vfs, c->error, c->error_size);
}

ModelPtr Compile(const std::string& text) {
  // mjVFS holds 2000 names of 1000 bytes: never on a thread's stack.
  const auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "trigrasp.xml", static_cast<int>(text.size())) != 0) {
    throw SceneError("mujoco: the model text could not be put in MuJoCo's virtual file system");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "trigrasp.xml")], text.data(), text.size());
  char error[1000] = "";
  LoadCall call{vfs.get(), error, static_cast<int>(sizeof error), nullptr};
  std::string raised;
  const bool ok = CallMujoco(&Load, &call, raised);
  mj_deleteVFS(vfs.get());
  if (!ok) throw SceneError("mujoco: the model did not compile: " + raised);
  if (call.model == nullptr) throw SceneError(std::string("mujoco: the model did not load: ") + error);
  return ModelPtr(call.model);
}

}  // namespace

void InstallHandlers() {
  static const bool installed = [] {
    mju_user_error = &OnError;
    mju_user_warning = &OnWarning;
    RegisterDiscPrismCollision();
    return true;
  }();
  (void)installed;
}

bool CallMujoco(void (*call)(void*), void* context, std::string& error) {
  std::jmp_buf jump;
  std::jmp_buf* const outer = t_jump;
  t_jump = &jump;
  if (setjmp(jump) != 0) {
    t_jump = outer;
    error = t_message;
    return false;
  }
  call(context);
  t_jump = outer;
  return true;
}

std::string ContactModelText(const MujocoSettings& s) {
  std::ostringstream x;
  x.precision(17);
  x << (s.elliptic_cone ? "elliptic" : "pyramidal") << " cone, condim " << s.condim << ", solref ("
    << s.time_constant_steps << " time steps, damping ratio " << s.damping_ratio << "), solimp (" << s.impedance_min
    << ", " << s.impedance_max << ", " << s.impedance_width << "), margin " << s.margin << ", touch within "
    << kTouchMargins << " margins, noslip iterations " << s.noslip_iterations << ", Newton solver "
    << s.solver_iterations << " iterations, tolerance " << s.solver_tolerance
    << ", Euler integrator at the protocol's time step, friction mu on both geoms (MuJoCo takes the max)";
  return x.str();
}

// The prism is twice as thick as the finger cylinder, so a finger meets
// only its side walls; both stay thin so their bounding spheres (which
// MuJoCo tests before the narrow phase) stay close to the object.
namespace {
double FingerHalfHeight(const PlanarScene& scene) { return 2.0 * scene.finger_radius; }
double PrismHalfHeight(const PlanarScene& scene) { return 2.0 * FingerHalfHeight(scene); }
}  // namespace

std::string ModelText(const PlanarScene& scene, const MujocoSettings& s) {
  std::ostringstream x;
  x.precision(17);
  const double finger_half_height = FingerHalfHeight(scene);
  const double prism_half = PrismHalfHeight(scene);
  const int contacts = 3 * kContactsPerFinger;
  const int rows = contacts * 2 * (s.condim - 1);
  x << "<mujoco model=\"trigrasp\">\n"
    << "<compiler inertiafromgeom=\"false\" angle=\"radian\"/>\n"
    << "<option timestep=\"" << scene.time_step << "\" gravity=\"0 0 0\" integrator=\"Euler\" cone=\""
    << (s.elliptic_cone ? "elliptic" : "pyramidal") << "\" solver=\"Newton\" iterations=\"" << s.solver_iterations
    << "\" tolerance=\"" << s.solver_tolerance << "\" noslip_iterations=\"" << s.noslip_iterations << "\"/>\n"
    << "<size nconmax=\"" << contacts << "\" njmax=\"" << rows << "\" nstack=\"" << 20000 + 40 * rows
    << "\" nuser_geom=\"" << ObjectOutlineSize(scene.pieces_body) << "\"/>\n"
    << "<default><geom condim=\"" << s.condim << "\" friction=\"" << scene.mu << " 0 0\" solref=\""
    << s.time_constant_steps * scene.time_step << " " << s.damping_ratio << "\" solimp=\"" << s.impedance_min << " "
    << s.impedance_max << " " << s.impedance_width << "\" margin=\"" << s.margin
    << "\" gap=\"0\"/></default>\n<asset>\n";
  // One mesh of every piece's prism: MuJoCo takes its hull, which only its
  // broad phase uses (the pieces are in the geom's user data).
  x << "<mesh name=\"object\" vertex=\"";
  for (const auto& piece : scene.pieces_body) {
    for (const auto& p : piece) {
      x << p.x() << " " << p.y() << " " << -prism_half << " " << p.x() << " " << p.y() << " " << prism_half << " ";
    }
  }
  x << "\"/>\n";
  const double I = scene.object_inertia;
  x << "</asset>\n<worldbody>\n<body name=\"object\">\n"
    << "<joint type=\"slide\" axis=\"1 0 0\"/><joint type=\"slide\" axis=\"0 1 0\"/>"
    << "<joint type=\"hinge\" axis=\"0 0 1\"/>\n"
    << "<inertial pos=\"0 0 0\" mass=\"" << scene.object_mass << "\" diaginertia=\"" << I << " " << I << " " << I
    << "\"/>\n";
  // The object's geom collides with fingers only (type 1 meets affinity 1);
  // its pieces go into its user data once compiled (ModelCache::Get).
  x << "<geom type=\"mesh\" mesh=\"object\" contype=\"1\" conaffinity=\"0\"/>\n";
  x << "</body>\n";
  const double finger_inertia = 0.5 * scene.finger_mass * scene.finger_radius * scene.finger_radius;
  for (int f = 0; f < 3; ++f) {
    x << "<body name=\"finger" << f << "\" pos=\"0 0 0\"><joint type=\"slide\" axis=\"1 0 0\"/>"
      << "<inertial pos=\"0 0 0\" mass=\"" << scene.finger_mass << "\" diaginertia=\"" << finger_inertia << " "
      << finger_inertia << " " << finger_inertia << "\"/>"
      << "<geom type=\"cylinder\" size=\"" << scene.finger_radius << " " << finger_half_height
      << "\" contype=\"0\" conaffinity=\"1\"/></body>\n";
  }
  x << "</worldbody>\n</mujoco>\n";
  return x.str();
}

std::shared_ptr<const mjModel> ModelCache::Get(const PlanarScene& scene) {
  constexpr std::size_t kKept = 16;
  std::string key = ObjectKey(scene);
  const std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->first == key) return it->second;
  }
  // Compiled under the lock: a second thread asking for the same object
  // waits for this model instead of compiling its own.
  ModelPtr compiled = Compile(ModelText(scene, settings_));
  StoreObjectOutline(scene.pieces_body, PrismHalfHeight(scene), kObjectGeom, *compiled);
  std::shared_ptr<const mjModel> model(compiled.release(), ModelDeleter());
  if (entries_.size() == kKept) entries_.pop_front();
  entries_.emplace_back(std::move(key), model);
  return model;
}

}  // namespace trigrasp::sim::mujoco_detail
