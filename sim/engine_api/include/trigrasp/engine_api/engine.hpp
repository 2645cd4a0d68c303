#pragma once
/// @file engine.hpp
/// The small interface every physics engine adapter implements. The trial
/// protocol (sim/protocol) is written once above it: it prepares and
/// validates the geometry, computes the preload, drives the fingers and the
/// disturbance step by step, and judges the outcome. An adapter only builds a
/// world from a validated PlanarScene and steps it.
///
/// Units: engine units throughout (the protocol scales the object to an
/// engine-friendly size and converts back). Frames: "world" is the fixed
/// plane; the object body frame has its origin at the centre of mass.
///
/// Threading contract (every adapter; the conformance suite checks it under
/// ThreadSanitizer in CI): an Engine is immutable after construction, so one
/// Engine may be shared by many threads and CreateWorld called on it
/// concurrently; each World owns every library object it uses, so different
/// Worlds may be created, stepped and destroyed on different threads at the
/// same time and give the same states as when run one after another. One
/// World must not be used by two threads at once.
///
/// Error contract (every adapter; the conformance suite checks it): a scene
/// that breaks the PlanarScene invariants the adapter can see makes
/// CreateWorld throw SceneError, whose message starts with the engine's name;
/// the CLI reports it as bad input (exit 2) in every engine. Never an abort,
/// never another exception type for a bad scene. Misuse of a World (a finger
/// index outside 0..2) throws std::out_of_range.
///
/// A third engine is one folder beside sim/box2d and sim/bullet (a target
/// trigrasp::sim_<name> implementing Engine and World), one CMake option and
/// one line in the registry (sim/engines/src/engines.cpp); docs/protocol.md says what
/// it has to pass.

#include "trigrasp/planner/object.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// A scene an engine cannot build: it breaks the PlanarScene invariants (a
/// non-convex or degenerate piece, a non-positive mass, inertia, radius,
/// time step or mu, no pieces, a finger without a unit axis). An InputError,
/// so every command reports it as bad input (exit 2) whatever the engine.
class SceneError : public InputError {
 public:
  using InputError::InputError;
};

/// What an engine is and can do (in the spirit of OMPL's PlannerSpecs).
struct EngineInfo {
  std::string name;           ///< "box2d", "bullet", ...
  std::string version;        ///< Library version, e.g. "2.4.1".
  bool planar_native = true;  ///< false when the plane is a constraint of a 3D engine.
  /// Collision skin the engine keeps outside polygon faces (engine units):
  /// a finger rests this far off the true face (Box2D's b2_polygonRadius).
  /// The protocol places fingers finger_radius + polygon_skin off the face.
  double polygon_skin = 0.0;
  /// The adapter's contact and solver settings where they are its own
  /// choice (MuJoCo's cone, condim, solref, solimp, ...), in words, for the
  /// result files; empty when there are none to record.
  std::string contact_model;
};

/// One disc finger. Invariant: axis is a unit vector; the finger moves
/// freely along axis and is held rigidly across it and in rotation.
struct FingerSpec {
  Eigen::Vector2d start_world = Eigen::Vector2d::Zero();  ///< Centre at creation.
  Eigen::Vector2d axis_world = Eigen::Vector2d::UnitX();  ///< Approach direction (towards the object).
};

/// A validated scene. Invariants, guaranteed by the protocol before an
/// adapter sees it: every piece is convex, counter-clockwise, has 3..8
/// vertices, no two vertices closer than 0.01 engine units (4x the distance
/// at which Box2D welds points), no three consecutive vertices collinear,
/// area > 1e-6; the pieces tile the object polygon (slivers thinner than
/// that may be dropped); mass, inertia > 0 are the exact values of
/// the polygon about its centre of mass (at the body origin); fingers do not
/// overlap the object.
struct PlanarScene {
  std::vector<std::vector<Eigen::Vector2d>> pieces_body;            ///< Convex pieces, body frame.
  Eigen::Vector2d object_position_world = Eigen::Vector2d::Zero();  ///< Initial centre of mass.
  double object_angle = 0.0;                                        ///< Initial orientation (rad).
  double object_mass = 1.0;                                         ///< Exact mass.
  double object_inertia = 1.0;                                      ///< Exact inertia about the centre of mass.
  double mu = 0.5;                    ///< Effective finger-object friction (the adapter handles mixing).
  double finger_radius = 0.02;        ///< Disc (or sphere/cylinder) radius.
  double finger_mass = 0.05;          ///< Mass of each finger.
  std::array<FingerSpec, 3> fingers;  ///< The three fingers.
  double time_step = 1.0 / 240.0;     ///< Fixed step (s).
  int velocity_iterations = 8;        ///< Solver iterations (where the engine has them).
  int position_iterations = 3;        ///< Position iterations (where the engine has them).
};

/// Pose and velocity of a body, world frame.
struct BodyState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< Centre of mass (object) or centre (finger).
  double angle = 0.0;                                  ///< Orientation (rad).
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< Linear velocity.
  double angular_velocity = 0.0;                       ///< Angular velocity.
};

/// Where every body of a world is and how it moves, world frame: what a
/// world branched off another starts from.
struct WorldState {
  BodyState object;                  ///< The object.
  std::array<BodyState, 3> fingers;  ///< The fingers, in the scene's order.
};

/// A world built from one scene. Forces set before Step() act during that
/// step only and must be set again for the next (the protocol re-applies them
/// every step).
class World {
 public:
  virtual ~World() = default;
  /// Force along finger @p finger's axis (0..2, scene order; positive pushes
  /// towards the object), acting during the next Step() only.
  virtual void SetFingerAxialForce(int finger, double force) = 0;
  /// External wrench on the object at its centre of mass, world frame,
  /// acting during the next Step() only.
  virtual void SetObjectWrench(const Eigen::Vector2d& force_world, double torque) = 0;
  /// Advances one time step of scene.time_step with the forces set since the
  /// last step; then clears them.
  virtual void Step() = 0;
  /// The object's state now (centre of mass, world frame).
  virtual BodyState Object() const = 0;
  /// Finger @p finger's state now (0..2, scene order; its centre).
  virtual BodyState Finger(int finger) const = 0;
  /// Whether finger @p finger touches the object now: after the last Step()
  /// the engine's narrow phase holds a contact point between the two. No
  /// impulse is required: Box2D counts a touching contact with at least one
  /// manifold point; Bullet a manifold point with positive applied normal
  /// impulse or a separation of at most four collision margins (its contact
  /// threshold). Before the first Step() it may be false even at contact.
  virtual bool FingerTouches(int finger) const = 0;
  /// Every body's state now.
  WorldState State() const { return {Object(), {Finger(0), Finger(1), Finger(2)}}; }
};

/// An engine: a factory of worlds.
class Engine {
 public:
  virtual ~Engine() = default;
  /// Name, version and capabilities; the same on every call.
  virtual EngineInfo Info() const = 0;
  /// Builds a fresh world: every body at rest at the scene's start poses, no
  /// force set. Must never abort on a scene that satisfies the PlanarScene
  /// invariants. @throws SceneError for a scene that breaks them.
  virtual std::unique_ptr<World> CreateWorld(const PlanarScene& scene) const = 0;
  /// Builds a fresh world of @p scene whose bodies start in @p state (a
  /// state of a world of the same scene): the fingers keep the axes through
  /// the scene's start positions; contact and joint solver caches start
  /// empty, as in any new world. Precondition: every value of @p state is
  /// finite (the protocol checks each state it reads). Throws what
  /// CreateWorld(scene) throws (SceneError).
  virtual std::unique_ptr<World> CreateWorld(const PlanarScene& scene, const WorldState& state) const = 0;
};

}  // namespace trigrasp::sim
