#pragma once
/// @file geometry.hpp
/// The object as a physics engine sees it: the sample polygon scaled to an
/// engine-friendly size, cut into convex pieces an engine accepts, its exact
/// mass properties, and boundary positions s mapped to contact points and
/// the contact normals the engine's collision produces there.

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/object.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace trigrasp::sim {

/// Options of PrepareObject.
struct GeometryOptions {
  double diameter = 2.0;             ///< Engine-unit diameter the object is scaled to.
  double min_vertex_spacing = 0.01;  ///< Engine units; closer samples are merged for collision.
  int max_piece_vertices = 8;        ///< Box2D's b2_maxPolygonVertices.
  double min_piece_area = 1e-6;      ///< Engine units^2; thinner slivers are dropped.
  /// Most vertices the collision polygon may keep after merging: the convex
  /// decomposition is quadratic in them and every piece is a body fixture.
  int max_collision_vertices = 2000;
};

/// A prepared object. Engine coordinates are p_engine = (p_object -
/// origin_object) * length_scale, so the centre of mass of the sample
/// polygon (uniform density) is at the engine origin. Invariants:
/// points_engine follows the samples in the caller's order; collision is
/// counter-clockwise with vertex spacing >= min_vertex_spacing and no
/// collinear vertices; every piece satisfies the PlanarScene invariants.
struct SimObject {
  Object object;                                            ///< The sampled object, object units.
  double length_scale = 1.0;                                ///< Engine units per object unit.
  Eigen::Vector2d origin_object = Eigen::Vector2d::Zero();  ///< Centre of mass, object units.
  std::vector<Eigen::Vector2d> points_engine;               ///< Samples in engine units, caller's order.
  std::vector<double> arc_engine;          ///< Arc length at each sample from sample 1 (N+1 entries, last = perimeter).
  std::vector<Eigen::Vector2d> collision;  ///< Collision polygon, CCW, engine units.
  std::vector<std::vector<Eigen::Vector2d>> pieces;  ///< Convex pieces of the collision polygon.
  int dropped_pieces = 0;                            ///< Slivers left out of pieces.
  int merged_vertices = 0;                           ///< Samples merged or removed for collision.
  double area = 0.0;                                 ///< Engine units^2 (= mass at density 1).
  double inertia = 0.0;                              ///< About the centre of mass, density 1.
  double radius_of_gyration = 0.0;                   ///< rho = sqrt(inertia / area), engine units.
  double diameter = 0.0;                             ///< Largest distance between samples, engine units.
};

/// Scales, validates and decomposes an object in O(N log N) before the
/// decomposition. Throws InputError when the collision polygon degenerates
/// (fewer than 3 vertices left after merging) or keeps more than
/// options.max_collision_vertices, or the decomposition fails (a
/// self-touching boundary).
SimObject PrepareObject(const Object& object, const GeometryOptions& options = {});

/// Where a finger touches the object at boundary position s, as the engine
/// sees it. A position in the interior of an edge of the sample polygon has
/// that edge's inward normal; at a vertex (integer s) the normal is the
/// bisector of the two adjacent edge normals (a disc centred on the bisector
/// touches exactly the vertex, on the rounded skin). Where a disc placed on
/// that normal would overlap the boundary elsewhere (inside a concave corner)
/// it is moved out along the normal until it only touches, and the contact
/// is the nearest boundary point with the normal from it to the disc centre.
struct ContactGeometry {
  double s = 1.0;                                                  ///< 1-based boundary position in [1, N+1).
  Eigen::Vector2d p_engine = Eigen::Vector2d::Zero();              ///< Contact point on the collision polygon.
  Eigen::Vector2d normal_engine = Eigen::Vector2d::UnitX();        ///< Unit inward normal.
  Eigen::Vector2d finger_centre_engine = Eigen::Vector2d::Zero();  ///< Disc centre touching there.
  bool moved_out = false;                                          ///< The disc was moved out of a concave corner.
  /// Half the exterior angle at the nearest vertex (rad) when the contact is
  /// within a quarter finger radius of it or the disc was moved out, else 0.
  double local_faceting = 0.0;
};

/// Contact geometry at s for a disc of @p finger_radius resting @p skin off
/// the faces (engine units). Throws InputError unless 1 <= s < N+1.
ContactGeometry LocateContact(const SimObject& object, double s, double finger_radius, double skin);

/// The analytic contact (point and inward normal angle) in engine units.
Contact ToContact(const ContactGeometry& g);

/// Arc length (engine units) from sample 1 to position s, in [0, perimeter).
double ArcAtPosition(const SimObject& object, double s);
/// The position at arc length a (taken modulo the perimeter).
double PositionAtArc(const SimObject& object, double a);

/// Exact area, centroid and polar second moment about the centroid of a
/// simple polygon (either orientation; area returned positive).
struct MassProperties {
  double area = 0.0;                                   ///< Positive area.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< Centre of area.
  double inertia = 0.0;                                ///< Polar moment about the centroid, density 1.
};
MassProperties ComputeMassProperties(const std::vector<Eigen::Vector2d>& polygon);

/// Convex decomposition of a simple counter-clockwise polygon: ear clipping
/// (best-shaped ear first), then greedy merging across diagonals while the
/// union stays convex with at most @p max_vertices vertices (Hertel-Mehlhorn).
/// Throws InputError when no ear can be found (not a simple polygon).
std::vector<std::vector<Eigen::Vector2d>> DecomposeConvex(const std::vector<Eigen::Vector2d>& ccw, int max_vertices);

}  // namespace trigrasp::sim
