#pragma once
/// @file preload.hpp
/// The squeeze a grasp starts from: three contact forces in equilibrium,
/// inside their friction cones, chosen as far from slipping as possible.

#include "trigrasp/planner/force_closure.hpp"

#include <Eigen/Core>

#include <array>

namespace trigrasp::sim {

/// Preload forces on the object. Invariant: direction[i] are unit vectors
/// with direction[i] . n_i > 0; when equilibrium is true the forces
/// magnitude[i] * direction[i] sum to zero, their lines meet at
/// meeting_point and each lies strictly inside its friction cone; otherwise
/// they are the inward normals, each of magnitude grip_force.
struct Preload {
  bool equilibrium = false;                                 ///< An equilibrium inside the cones exists.
  std::array<Eigen::Vector2d, 3> direction{};               ///< Unit force directions (on the object).
  std::array<double, 3> magnitude{};                        ///< Force magnitudes; the largest is grip_force.
  Eigen::Vector2d meeting_point = Eigen::Vector2d::Zero();  ///< Where the force lines meet.
  double min_margin = 0.0;  ///< min_i magnitude_i sin(phi - angle to normal_i) / grip_force.
};

/// Maximises the smallest force margin, magnitude_i * sin(phi - alpha_i)
/// with alpha_i the angle of force i from its inward normal, over the
/// meeting point of the three force lines anywhere in the plane (a polar
/// grid over a compactified plane, then a pattern search). The magnitudes
/// follow from equilibrium given the directions and are scaled so the
/// largest is @p grip_force. Falls back to inward normals when no meeting
/// point gives a positive margin. Throws InputError for bad mu or a
/// non-positive grip force.
Preload ComputePreload(const Triple& contacts, double mu, double grip_force);

}  // namespace trigrasp::sim
