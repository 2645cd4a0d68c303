#pragma once
// The narrow phase of a finger (a cylinder, axis z) against an object piece
// (a convex prism extruded along z) in closed form, registered in MuJoCo's
// collision table in place of libccd's general convex-convex search, which
// took over half of a trial's time. Private to the adapter.
//
// The object is one mesh geom (the hull of its pieces, which only MuJoCo's
// broad phase sees) carrying its convex pieces in geom_user, written into the
// compiled model (MJCF caps an attribute at 1000 numbers), so they travel
// with mj_copyModel: kPrismTag, the piece count P, the record stride, the
// prisms' half-height, then P records of `stride` entries: the vertex count
// n, a circle around the piece (centre x, y, radius), the n counter-clockwise
// body-frame vertices x0 y0 x1 y1 ..., the outward unit normal of each edge k
// (vertex k to k + 1) nx0 ny0 ..., zero padding.
// One geom for the whole object keeps MuJoCo's per-geom work (kinematics,
// bounding spheres) to one geom a finger, whatever the piece count; the
// contacts are those of one geom per piece, in piece order. A cylinder-mesh
// pair whose mesh carries no pieces, or whose geoms are not both upright
// and overlapping in z, goes to MuJoCo's own function.

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace trigrasp::sim::mujoco_detail {

/// geom_user[0] of the object's geom.
inline constexpr double kPrismTag = 20240222.0;
/// geom_user entries before the pieces: tag, count, stride, half-height.
inline constexpr int kPrismHeader = 4;
/// geom_user entries of one piece record of up to @p n vertices.
inline constexpr int PieceRecordSize(int n) { return 4 + 4 * n; }

/// A point against a convex counter-clockwise polygon, in the polygon's frame.
struct PointToPolygon {
  /// Signed distance to the boundary: positive outside, negative inside.
  double distance = 0.0;
  /// Unit vector from the polygon to the point: from the closest boundary
  /// point (outside), the outward normal of the nearest edge (inside).
  double nx = 0.0;
  double ny = 0.0;
};

/// One convex piece of the object, read from its geom's geom_user.
struct PrismOutline {
  const mjtNum* xy = nullptr;       ///< n body-frame vertices, x0 y0 x1 y1 ..., counter-clockwise, strictly convex
  const mjtNum* normals = nullptr;  ///< n outward unit edge normals (edge k: vertex k to k + 1)
  int n = 0;                        ///< Vertex count.
  double cx = 0.0;                  ///< Centre of a circle holding the piece (body frame).
  double cy = 0.0;
  double radius = 0.0;  ///< Its radius: no vertex is further from the centre.
};

/// The pieces the object's geom carries.
struct ObjectOutline {
  const mjtNum* records = nullptr;  ///< `count` records of `stride` entries
  int count = 0;                    ///< Pieces.
  int stride = 0;                   ///< Entries a record.
  double half_height = 0.0;         ///< Half the prisms' thickness (body z from -half to +half).
  /// Piece @p i (0 <= i < count).
  PrismOutline Piece(int i) const {
    const mjtNum* record = records + static_cast<long>(stride) * i;
    const int n = static_cast<int>(record[0]);
    return {record + 4, record + 4 + 2 * n, n, record[1], record[2], record[3]};
  }
};

/// @p piece against the point (px, py), in the piece's frame. When the
/// point is further out than @p cutoff, returns early with a distance >
/// cutoff (infinity when outside the piece's circle by more than the cutoff;
/// the direction then is an edge normal or zero, not the closest point's).
PointToPolygon MeasurePointToPolygon(const PrismOutline& piece, double px, double py, double cutoff);

/// The pieces geom @p geom carries, or nullopt when it carries none.
std::optional<ObjectOutline> FindObjectOutline(const mjModel& m, int geom);

/// geom_user entries (nuser_geom) the object's geom needs for @p pieces.
int ObjectOutlineSize(const std::vector<std::vector<Eigen::Vector2d>>& pieces);

/// Writes @p pieces (body frame, counter-clockwise, strictly convex) and the
/// prisms' @p half_height into geom_user of geom @p geom of @p m, whose
/// nuser_geom is at least ObjectOutlineSize(pieces).
void StoreObjectOutline(const std::vector<std::vector<Eigen::Vector2d>>& pieces, double half_height, int geom,
                        mjModel& m);

/// Puts the closed-form disc-prism function in mjCOLLISIONFUNC (cylinder,
/// mesh), keeping MuJoCo's as the fallback. Process-wide: call once, before
/// any world steps (InstallHandlers does).
void RegisterDiscPrismCollision();

}  // namespace trigrasp::sim::mujoco_detail
