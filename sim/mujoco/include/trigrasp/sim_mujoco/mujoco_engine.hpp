#pragma once
/// @file mujoco_engine.hpp
/// The MuJoCo 2.2.2 engine adapter. The plane is built from joints: the
/// object is one body on an x slide, a y slide and a z hinge (in that order,
/// so the slides stay along the world axes), its convex pieces prisms
/// extruded along z, carried by one mesh geom, its mass and planar inertia
/// exactly the scene's; each finger is a cylinder (axis z) on one slide joint
/// along its approach axis. Contacts are only finger-object
/// (contype/conaffinity bits), found in closed form (the disc against each
/// piece), zero gravity.
/// MuJoCo's contact is soft: docs/protocol.md section 8 gives the contact
/// parameters below and the judge's figures that chose them.

#include "trigrasp/engine_api/engine.hpp"

#include <memory>

namespace trigrasp::sim {

/// The contact model and solver of the MuJoCo adapter; the defaults are what
/// the conformance suite, the judge and the cross-engine report use.
struct MujocoSettings {
  /// Friction cone: false for MuJoCo's pyramidal cone, true for the elliptic
  /// one. In the plane the pyramid's in-plane edges are exactly n +- mu t.
  bool elliptic_cone = false;
  /// Contact dimensionality: 3 (normal and two tangential friction
  /// directions; the out-of-plane one meets no degree of freedom).
  int condim = 3;
  /// solref: the contact's time constant, in time steps (2, the smallest
  /// MuJoCo keeps stable), and its damping ratio (critical).
  double time_constant_steps = 2.0;
  double damping_ratio = 1.0;
  /// solimp: impedance at zero and at `width` penetration past the margin,
  /// and the width (engine units). Near 1: a near-rigid contact, whose
  /// friction creeps by (1 - d) / d of its load (MuJoCo's default 0.9-0.95
  /// let grasps with clear friction margins creep out while settling).
  double impedance_min = 0.9999;
  double impedance_max = 0.99999;
  double impedance_width = 0.001;
  /// Contact margin (engine units): contacts act from this distance, so a
  /// finger rests about this far off the face (EngineInfo::polygon_skin);
  /// a finger within four margins touches (World::FingerTouches).
  double margin = 1e-3;
  /// Iterations of MuJoCo's no-slip post-pass (0: none).
  int noslip_iterations = 0;
  /// Newton solver iterations and tolerance.
  int solver_iterations = 100;
  double solver_tolerance = 1e-10;
};

/// Builds the MuJoCo engine. The first call installs MuJoCo's process-wide
/// error and warning handlers and its (cylinder, mesh) collision function,
/// once: nothing is printed or written to
/// MUJOCO_LOG.TXT, an error inside MuJoCo returns to the adapter call that
/// raised it (through a jump buffer of the calling thread, so threads never
/// share one) and becomes a SceneError (building a world) or a diverged
/// world (stepping), never an exit. A world whose step MuJoCo finds
/// unstable (a bad qpos, qvel or qacc, after which MuJoCo silently resets
/// its state) reports non-finite states from then on, which the protocol
/// turns into a NonFiniteStateError naming the engine.
///
/// The engine compiles the model of an object (its pieces, masses, mu, the
/// finger radius, the time step) once and keeps the last few compiled
/// models; each world copies one and places its fingers, so the settle and
/// the holds of a grasp, and the grasps of one object, compile once. The
/// cache is the only state worlds share; it is locked.
std::unique_ptr<Engine> MakeMujocoEngine(const MujocoSettings& settings = {});

/// The contacts MuJoCo holds in @p world between finger @p finger and the
/// object after the last step: the largest tilt of a contact normal out of
/// the plane (rad; 0 for a cylinder on a vertical face) and their count.
/// Throws std::invalid_argument when @p world was not created by
/// MakeMujocoEngine().
struct MujocoContacts {
  int count = 0;           ///< Contacts of the finger with the object.
  double max_tilt = 0.0;   ///< Largest angle of a normal out of the plane (rad).
  double max_depth = 0.0;  ///< Largest penetration past the margin (engine units, >= 0).
};
MujocoContacts FingerContacts(const World& world, int finger);

}  // namespace trigrasp::sim
