#pragma once
/// @file box2d_engine.hpp
/// The Box2D 2.4.1 adapter: each convex piece is a polygon fixture of one
/// dynamic body whose mass data is set to the exact values; each finger is a
/// circle on a body that cannot rotate, held by a prismatic joint to the
/// ground along its axis; zero gravity; fingers do not collide with each
/// other.

#include "trigrasp/engine_api/engine.hpp"

namespace trigrasp::sim {

class Box2dEngine final : public Engine {
 public:
  EngineInfo Info() const override;
  /// Throws InputError when the scene breaks a PlanarScene invariant that
  /// would make Box2D assert (so it never aborts the process).
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene) const override;
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene, const WorldState& state) const override;
};

}  // namespace trigrasp::sim
