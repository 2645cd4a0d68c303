#include "disc_prism.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace trigrasp::sim::mujoco_detail {
namespace {

// MuJoCo's own cylinder-mesh function (libccd's search), for pairs that are
// not a finger on a piece.
mjfCollision g_general = nullptr;

// Upright: the geom's z axis is the world's (a hinge about z keeps it so up
// to rounding of the quaternion).
bool Upright(const mjtNum* xmat) { return std::abs(xmat[8] - 1.0) < 1e-9; }

// MuJoCo's convention (mjfCollision): geom1 is the lower type (the
// cylinder), the normal points from geom1 to geom2, dist is the signed
// distance of the surfaces (negative: penetration), pos lies midway between
// them, and a pair further apart than the margin gives no contact.
int CollideDiscPrism(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const std::optional<ObjectOutline> object = FindObjectOutline(*m, g2);
  const int body = m->geom_bodyid[g2];
  const mjtNum* R = d->xmat + 9 * body;
  const mjtNum* o = d->xpos + 3 * body;
  const mjtNum* disc_mat = d->geom_xmat + 9 * g1;
  const mjtNum* c = d->geom_xpos + 3 * g1;
  const double radius = m->geom_size[3 * g1];
  const double half_height = m->geom_size[3 * g1 + 1];
  const double dx = c[0] - o[0];
  const double dy = c[1] - o[1];
  const double dz = c[2] - o[2];
  if (!object || !Upright(R) || !Upright(disc_mat) || std::abs(dz) + half_height > object->half_height) {
    return g_general(m, d, con, g1, g2, margin);
  }
  // The disc's centre in the body frame (R is row-major: body to world).
  const double px = R[0] * dx + R[3] * dy + R[6] * dz;
  const double py = R[1] * dx + R[4] * dy + R[7] * dz;
  int contacts = 0;
  for (int i = 0; i < object->count && contacts < mjMAXCONPAIR; ++i) {
    const PointToPolygon near = MeasurePointToPolygon(object->Piece(i), px, py, radius + margin);
    const double dist = near.distance - radius;
    if (dist > margin) continue;
    // From the disc to the piece, in the world frame.
    const double wx = -(R[0] * near.nx + R[1] * near.ny);
    const double wy = -(R[3] * near.nx + R[4] * near.ny);
    const double wz = -(R[6] * near.nx + R[7] * near.ny);
    const double to_middle = radius + 0.5 * dist;
    mjContact& k = con[contacts++];
    k.dist = dist;
    k.pos[0] = c[0] + wx * to_middle;
    k.pos[1] = c[1] + wy * to_middle;
    k.pos[2] = c[2] + wz * to_middle;
    k.frame[0] = wx;
    k.frame[1] = wy;
    k.frame[2] = wz;
    k.frame[3] = k.frame[4] = k.frame[5] = 0.0;  // MuJoCo completes the frame
  }
  return contacts;
}

}  // namespace

PointToPolygon MeasurePointToPolygon(const PrismOutline& piece, double px, double py, double cutoff) {
  // Further from the piece's circle than the cutoff: further from the piece.
  const double ux = px - piece.cx;
  const double uy = py - piece.cy;
  const double reach = piece.radius + cutoff;
  if (ux * ux + uy * uy > reach * reach) return {std::numeric_limits<double>::infinity(), 0.0, 0.0};
  const mjtNum* xy = piece.xy;
  const int n = piece.n;
  // The edge the point is furthest outside of (inside: the nearest edge).
  PointToPolygon out;
  out.distance = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const double nx = piece.normals[2 * k];
    const double ny = piece.normals[2 * k + 1];
    const double s = (px - xy[2 * k]) * nx + (py - xy[2 * k + 1]) * ny;
    if (s > cutoff) return {s, nx, ny};  // the distance is at least s
    if (s > out.distance) out = {s, nx, ny};
  }
  if (out.distance <= 0.0) return out;
  // Outside: the closest boundary point lies on an edge the point is
  // outside of.
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const int next = k + 1 == n ? 0 : k + 1;
    const double ax = xy[2 * k];
    const double ay = xy[2 * k + 1];
    if ((px - ax) * piece.normals[2 * k] + (py - ay) * piece.normals[2 * k + 1] <= 0.0) continue;
    const double ex = xy[2 * next] - ax;
    const double ey = xy[2 * next + 1] - ay;
    const double t = std::clamp(((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    const double rx = px - (ax + t * ex);
    const double ry = py - (ay + t * ey);
    const double squared = rx * rx + ry * ry;
    if (squared < best && squared > 0.0) {  // 0 only by rounding: keep the edge's normal
      best = squared;
      const double length = std::sqrt(squared);
      out = {length, rx / length, ry / length};
    }
  }
  return out;
}

std::optional<ObjectOutline> FindObjectOutline(const mjModel& m, int geom) {
  if (m.nuser_geom < kPrismHeader) return std::nullopt;
  const mjtNum* user = m.geom_user + static_cast<std::ptrdiff_t>(m.nuser_geom) * geom;
  if (user[0] != kPrismTag || !(user[1] >= 1.0) || !(user[2] >= PieceRecordSize(3)) ||
      kPrismHeader + user[1] * user[2] > m.nuser_geom) {
    return std::nullopt;
  }
  return ObjectOutline{user + kPrismHeader, static_cast<int>(user[1]), static_cast<int>(user[2]), user[3]};
}

namespace {
int RecordSize(const std::vector<std::vector<Eigen::Vector2d>>& pieces) {
  std::size_t most = 0;
  for (const auto& piece : pieces) most = std::max(most, piece.size());
  return PieceRecordSize(static_cast<int>(most));
}
}  // namespace

int ObjectOutlineSize(const std::vector<std::vector<Eigen::Vector2d>>& pieces) {
  return kPrismHeader + static_cast<int>(pieces.size()) * RecordSize(pieces);
}

void StoreObjectOutline(const std::vector<std::vector<Eigen::Vector2d>>& pieces, double half_height, int geom,
                        mjModel& m) {
  const int stride = RecordSize(pieces);
  mjtNum* user = m.geom_user + static_cast<std::ptrdiff_t>(m.nuser_geom) * geom;
  std::fill(user, user + m.nuser_geom, 0.0);
  user[0] = kPrismTag;
  user[1] = static_cast<double>(pieces.size());
  user[2] = stride;
  user[3] = half_height;
  mjtNum* record = user + kPrismHeader;
  for (const auto& piece : pieces) {
    const std::size_t n = piece.size();
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& p : piece) centre += p;
    centre /= static_cast<double>(n);
    double radius = 0.0;
    for (const auto& p : piece) radius = std::max(radius, (p - centre).norm());
    record[0] = static_cast<double>(n);
    record[1] = centre.x();
    record[2] = centre.y();
    record[3] = radius * (1.0 + 1e-9);  // rounding of the test never cuts a piece
    mjtNum* vertices = record + 4;
    mjtNum* normals = vertices + 2 * n;
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d edge = piece[(k + 1) % n] - piece[k];
      vertices[2 * k] = piece[k].x();
      vertices[2 * k + 1] = piece[k].y();
      normals[2 * k] = edge.y() / edge.norm();
      normals[2 * k + 1] = -edge.x() / edge.norm();
    }
    record += stride;
  }
}

void RegisterDiscPrismCollision() {
  g_general = mjCOLLISIONFUNC[mjGEOM_CYLINDER][mjGEOM_MESH];
  mjCOLLISIONFUNC[mjGEOM_CYLINDER][mjGEOM_MESH] = &CollideDiscPrism;
}

}  // namespace trigrasp::sim::mujoco_detail
