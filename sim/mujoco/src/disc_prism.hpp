#pragma once
// The narrow phase of a finger (a cylinder, axis z) against an object piece
// (a convex prism extruded along z) in closed form, registered in MuJoCo's
// collision table in place of libccd's general convex-convex search, which
// took over half of a trial's time. Private to the adapter.
//
// A piece's geom carries its own outline in geom_user (so it travels with
// mj_copyModel): kPrismTag, the vertex count n, the prism's half-height, the
// n counter-clockwise body-frame vertices x0 y0 x1 y1 ..., then the outward
// unit normal of each edge k (vertex k to k + 1), nx0 ny0 ... A cylinder-mesh
// pair whose mesh has no such data, or whose geoms are not both upright and
// overlapping in z, goes to MuJoCo's own function.

#include <mujoco/mujoco.h>

#include <optional>

namespace trigrasp::sim::mujoco_detail {

/// geom_user[0] of a piece's geom.
inline constexpr double kPrismTag = 20240222.0;
/// geom_user entries before the vertices: tag, count, half-height.
inline constexpr int kPrismHeader = 3;
/// geom_user entries of a piece of @p n vertices (vertices and normals).
inline constexpr int PrismUserSize(int n) { return kPrismHeader + 4 * n; }

/// A point against a convex counter-clockwise polygon, in the polygon's frame.
struct PointToPolygon {
  /// Signed distance to the boundary: positive outside, negative inside.
  double distance = 0.0;
  /// Unit vector from the polygon to the point: from the closest boundary
  /// point (outside), the outward normal of the nearest edge (inside).
  double nx = 0.0;
  double ny = 0.0;
};

/// A piece geom's outline, read from its geom_user.
struct PrismOutline {
  const mjtNum* xy = nullptr;       ///< n body-frame vertices, x0 y0 x1 y1 ..., counter-clockwise, strictly convex
  const mjtNum* normals = nullptr;  ///< n outward unit edge normals (edge k: vertex k to k + 1)
  int n = 0;                        ///< Vertex count.
  double half_height = 0.0;         ///< Half the prism's thickness (body z from -half to +half).
};

/// @p piece against the point (px, py), in the piece's frame. When the
/// point is further out than @p cutoff, returns early with a distance >
/// cutoff (the direction then is an edge normal, not the closest point's).
PointToPolygon MeasurePointToPolygon(const PrismOutline& piece, double px, double py, double cutoff);

/// The outline geom @p geom carries, or nullopt when it carries none.
std::optional<PrismOutline> FindPrismOutline(const mjModel& m, int geom);

/// Puts the closed-form disc-prism function in mjCOLLISIONFUNC (cylinder,
/// mesh), keeping MuJoCo's as the fallback. Process-wide: call once, before
/// any world steps (InstallHandlers does).
void RegisterDiscPrismCollision();

}  // namespace trigrasp::sim::mujoco_detail
