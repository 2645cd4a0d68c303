#pragma once
/// @file scene_check.hpp
/// The PlanarScene invariants every engine needs, checked in one place
/// before an adapter builds anything: part of the engine API, so an adapter
/// calls it without linking the protocol.

#include "trigrasp/engine_api/engine.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// Distance from @p point to the convex counter-clockwise @p piece (both in
/// one frame): 0 when the point is inside it.
inline double DistanceToPiece(std::span<const Eigen::Vector2d> piece, const Eigen::Vector2d& point) {
  bool inside = true;
  double distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < piece.size(); ++k) {
    const Eigen::Vector2d& a = piece[k];
    const Eigen::Vector2d e = piece[(k + 1) % piece.size()] - a;
    const Eigen::Vector2d d = point - a;
    inside = inside && e.x() * d.y() - e.y() * d.x() > 0.0;
    const double t = std::clamp(d.dot(e) / e.squaredNorm(), 0.0, 1.0);
    distance = std::min(distance, (a + t * e - point).norm());
  }
  return inside ? 0.0 : distance;
}

/// Throws SceneError, its message starting with "<engine>: ", for a scene
/// an engine cannot build: no pieces; a piece with fewer than 3 vertices, a
/// non-finite vertex, three consecutive vertices that do not turn strictly
/// counter-clockwise (degenerate, repeated or concave) or an area of at
/// most 1e-6; a mass, inertia, finger mass, finger radius, time step or mu
/// that is not positive and finite, or a non-finite object pose; a finger
/// whose start is not finite or whose axis is not a unit vector; a finger
/// inside the object (its centre inside a piece, or closer to one than half
/// its radius: the protocol places each disc a radius and a skin off the
/// sample polygon, whose simplified pieces differ from it by far less).
/// Engine-specific limits (Box2D's 8 vertices) stay with the adapter.
inline void CheckPlanarScene(const PlanarScene& scene, const std::string& engine) {
  std::ostringstream m;
  m << engine << ": ";
  const auto fail = [&m]() { throw SceneError(m.str()); };
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  if (scene.pieces_body.empty()) {
    m << "scene has no object pieces";
    fail();
  }
  for (std::size_t i = 0; i < scene.pieces_body.size(); ++i) {
    const auto& piece = scene.pieces_body[i];
    if (piece.size() < 3) {
      m << "piece " << i << " has " << piece.size() << " vertices (need at least 3)";
      fail();
    }
    double area2 = 0.0;
    for (std::size_t k = 0; k < piece.size(); ++k) {
      const Eigen::Vector2d& a = piece[k];
      const Eigen::Vector2d& b = piece[(k + 1) % piece.size()];
      const Eigen::Vector2d& c = piece[(k + 2) % piece.size()];
      if (!a.allFinite()) {
        m << "piece " << i << " has a non-finite vertex " << k;
        fail();
      }
      if (!(cross(b - a, c - b) > 0.0)) {
        m << "piece " << i << " is degenerate or not strictly convex counter-clockwise at vertex "
          << (k + 1) % piece.size();
        fail();
      }
      area2 += cross(a, b);
    }
    if (!(area2 > 2e-6)) {
      m << "piece " << i << " has area " << 0.5 * area2 << " (need > 1e-6)";
      fail();
    }
  }
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(scene.object_mass) || !positive(scene.object_inertia) || !positive(scene.finger_mass) ||
      !positive(scene.finger_radius) || !positive(scene.time_step) || !positive(scene.mu) ||
      !scene.object_position_world.allFinite() || !std::isfinite(scene.object_angle)) {
    m << "scene needs positive finite mass " << scene.object_mass << ", inertia " << scene.object_inertia
      << ", finger mass " << scene.finger_mass << ", finger radius " << scene.finger_radius << ", time step "
      << scene.time_step << " and mu " << scene.mu << ", and a finite object pose";
    fail();
  }
  const Eigen::Rotation2D<double> to_body(-scene.object_angle);
  for (std::size_t f = 0; f < 3; ++f) {
    const FingerSpec& spec = scene.fingers[f];
    if (!spec.start_world.allFinite() || !(std::abs(spec.axis_world.norm() - 1.0) < 1e-6)) {
      m << "finger " << f + 1 << " needs a finite start and a unit axis";
      fail();
    }
    const Eigen::Vector2d c = to_body * (spec.start_world - scene.object_position_world);
    for (std::size_t i = 0; i < scene.pieces_body.size(); ++i) {
      const double distance = DistanceToPiece(scene.pieces_body[i], c);
      if (distance < 0.5 * scene.finger_radius) {
        m << "finger " << f + 1 << " is inside the object (piece " << i << "): its centre is "
          << (distance == 0.0 ? "inside the piece" : std::to_string(distance) + " from it") << ", its radius "
          << scene.finger_radius;
        fail();
      }
    }
  }
}

}  // namespace trigrasp::sim
