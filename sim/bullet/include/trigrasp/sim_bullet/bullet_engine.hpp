#pragma once
/// @file bullet_engine.hpp
/// The Bullet 3.24 engine adapter (double-precision build). The plane is a
/// constraint of a 3D engine: the object is a compound of convex-hull prisms
/// extruded from the scene's pieces with linear factor (1, 1, 0) and angular
/// factor (0, 0, 1); each finger is a sphere of the finger radius centred in
/// the plane z = 0, held on its axis by a one-row constraint to a static
/// anchor (the one row of a slider that acts on a body that cannot rotate or
/// leave the plane).

#include "trigrasp/engine_api/engine.hpp"

#include <memory>

namespace trigrasp::sim {

/// Tuning of the Bullet adapter; the defaults are what the conformance
/// suite and the cross-engine report use.
struct BulletSettings {
  /// Collision margin of the object's hulls (engine units). Bullet adds it
  /// outside each hull, so fingers rest this far off the true face; it is
  /// reported as EngineInfo::polygon_skin. 1e-3 is 1e-3 of the radius of an
  /// object scaled to a diameter of 2.
  double margin = 1e-3;
  /// Solver iterations: at least this many, or the scene's
  /// velocity_iterations when that is larger.
  int min_solver_iterations = 20;
};

/// Builds the Bullet engine. Each world owns every Bullet object it uses,
/// the static body its finger constraints are anchored to included (Bullet's
/// shared btTypedConstraint::getFixedBody() is not used: its constraint
/// lists would be edited by every world at once). Bullet itself only bumps
/// a few global statistics counters, which nothing reads, so separate
/// worlds may be created, stepped and destroyed on separate threads. The one
/// process-wide setting the adapter makes, Bullet's compound child callback,
/// is installed once, as the first world is built, and reads only the
/// tables of the world whose shapes it is given.
std::unique_ptr<Engine> MakeBulletEngine(const BulletSettings& settings = {});

/// The object's full 3D pose in a Bullet world, for checking the plane
/// constraint: position z and the tilt (the angle between the body z axis and
/// the world z axis, rad), both 0 while the constraint holds.
struct OutOfPlane {
  double z = 0.0;     ///< Centre-of-mass height above the plane.
  double tilt = 0.0;  ///< Angle between body and world z axes (rad).
};

/// Out-of-plane pose of the object of @p world. Throws std::invalid_argument
/// when @p world was not created by MakeBulletEngine().
OutOfPlane ObjectOutOfPlane(const World& world);

}  // namespace trigrasp::sim
