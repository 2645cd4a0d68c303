#include "trigrasp/sim/geometry.hpp"

#include "trigrasp/planner/planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <list>
#include <map>
#include <sstream>

namespace trigrasp::sim {
namespace {

// Sine of the turn at b (positive for a left turn), 0 for a degenerate edge.
double TurnSine(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d e1 = b - a;
  const Eigen::Vector2d e2 = c - b;
  const double l = e1.norm() * e2.norm();
  return l > 0 ? Cross(e1, e2) / l : 0.0;
}

constexpr double kCollinearSine = 1e-9;

// Removes vertices closer than spacing to their predecessor and collinear
// vertices until neither remains. Returns the number removed. Each pass
// visits the vertices in order and compacts the kept ones in place (as
// erasing each and looking at the same index again would, in O(N) a pass
// rather than O(N) an erase).
int CleanPolygon(std::vector<Eigen::Vector2d>& poly, double spacing) {
  int removed = 0;
  bool changed = true;
  while (changed && poly.size() >= 3) {
    changed = false;
    const size_t n = poly.size();
    const Eigen::Vector2d last = poly[n - 1];  // The first vertex's predecessor, until it is itself visited.
    size_t kept = 0;
    for (size_t i = 0; i < n; ++i) {
      if (kept + (n - i) < 3) {  // Too few left to remove more: keep the rest.
        for (; i < n; ++i) poly[kept++] = poly[i];
        break;
      }
      const Eigen::Vector2d& prev = kept > 0 ? poly[kept - 1] : last;
      const Eigen::Vector2d& next = i + 1 < n ? poly[i + 1] : poly[0];
      if ((poly[i] - prev).norm() < spacing || std::abs(TurnSine(prev, poly[i], next)) < kCollinearSine) {
        ++removed;
        changed = true;
      } else {
        poly[kept++] = poly[i];
      }
    }
    poly.resize(kept);
  }
  return removed;
}

bool InTriangleOrOnBoundary(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                            const Eigen::Vector2d& c) {
  const double d1 = Cross(b - a, p - a);
  const double d2 = Cross(c - b, p - b);
  const double d3 = Cross(a - c, p - c);
  const double eps = 1e-14;
  return d1 >= -eps && d2 >= -eps && d3 >= -eps;
}

double MinAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  auto angle = [](const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return std::atan2(std::abs(Cross(u - o, v - o)), (u - o).dot(v - o));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  int edge = 0;    // Edge from vertex edge to edge+1.
  double t = 0.0;  // Parameter along it.
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
};

Nearest NearestOnPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  Nearest best;
  const int n = static_cast<int>(poly.size());
  for (int e = 0; e < n; ++e) {
    const Eigen::Vector2d& a = poly[static_cast<size_t>(e)];
    const Eigen::Vector2d& b = poly[static_cast<size_t>((e + 1) % n)];
    const Eigen::Vector2d d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d q = a + t * d;
    const double dist = (p - q).norm();
    if (dist < best.distance) best = Nearest{dist, e, t, q};
  }
  return best;
}

bool InsidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool inside = false;
  const size_t n = poly.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

Eigen::Vector2d InwardEdgeNormal(const std::vector<Eigen::Vector2d>& ccw, int e) {
  const int n = static_cast<int>(ccw.size());
  const Eigen::Vector2d d = (ccw[static_cast<size_t>((e + 1) % n)] - ccw[static_cast<size_t>(e)]).normalized();
  return {-d.y(), d.x()};  // Left of a counter-clockwise edge is inside.
}

// Checks and repairs one convex piece; false when it must be dropped.
bool FinishPiece(std::vector<Eigen::Vector2d>& piece, const GeometryOptions& options) {
  // Vertices of a piece need not be consecutive on the polygon: a thin neck
  // can bring two of them close. Remove the later one of any close pair.
  for (size_t i = 0; i < piece.size(); ++i) {
    for (size_t j = i + 1; j < piece.size();) {
      if ((piece[i] - piece[j]).norm() < options.min_vertex_spacing) {
        piece.erase(piece.begin() + static_cast<std::ptrdiff_t>(j));
      } else {
        ++j;
      }
    }
  }
  CleanPolygon(piece, options.min_vertex_spacing);
  if (piece.size() < 3 || static_cast<int>(piece.size()) > options.max_piece_vertices) return false;
  for (size_t i = 0; i < piece.size(); ++i) {
    const size_t n = piece.size();
    if (TurnSine(piece[(i + n - 1) % n], piece[i], piece[(i + 1) % n]) <= kCollinearSine) return false;
  }
  return ComputeMassProperties(piece).area >= options.min_piece_area;
}

}  // namespace

MassProperties ComputeMassProperties(const std::vector<Eigen::Vector2d>& polygon) {
  // Shoelace sums about the first vertex for accuracy.
  MassProperties m;
  const size_t n = polygon.size();
  if (n < 3) return m;
  const Eigen::Vector2d& o = polygon[0];
  double a2 = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double j = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = polygon[i] - o;
    const Eigen::Vector2d q = polygon[(i + 1) % n] - o;
    const double w = Cross(p, q);
    a2 += w;
    c += w * (p + q);
    j += w * (p.squaredNorm() + p.dot(q) + q.squaredNorm());
  }
  const double area = 0.5 * a2;
  m.area = std::abs(area);
  if (m.area == 0.0) return m;
  const Eigen::Vector2d centroid = c / (3.0 * a2);
  // Polar moment about o, then moved to the centroid (parallel axis).
  const double j_o = j / 12.0 * (area < 0 ? -1.0 : 1.0);
  m.centroid = centroid + o;
  m.inertia = j_o - m.area * centroid.squaredNorm();
  return m;
}

std::vector<std::vector<Eigen::Vector2d>> DecomposeConvex(const std::vector<Eigen::Vector2d>& ccw, int max_vertices) {
  const int n = static_cast<int>(ccw.size());
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> prev(static_cast<size_t>(n)), next(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    prev[static_cast<size_t>(i)] = (i + n - 1) % n;
    next[static_cast<size_t>(i)] = (i + 1) % n;
  }
  std::vector<char> alive(static_cast<size_t>(n), 1);
  std::vector<double> quality(static_cast<size_t>(n), -1.0);
  auto P = [&](int i) -> const Eigen::Vector2d& { return ccw[static_cast<size_t>(i)]; };
  auto evaluate = [&](int i) {
    const int a = prev[static_cast<size_t>(i)];
    const int c = next[static_cast<size_t>(i)];
    quality[static_cast<size_t>(i)] = -1.0;
    if (TurnSine(P(a), P(i), P(c)) <= kCollinearSine) return;
    for (int k = next[static_cast<size_t>(c)]; k != a; k = next[static_cast<size_t>(k)]) {
      // Vertices equal to a corner (a self-touching boundary) also block.
      if (InTriangleOrOnBoundary(P(k), P(a), P(i), P(c))) return;
    }
    quality[static_cast<size_t>(i)] = MinAngle(P(a), P(i), P(c));
  };
  for (int i = 0; i < n; ++i) evaluate(i);
  int remaining = n;
  while (remaining > 3) {
    int best = -1;
    for (int i = 0; i < n; ++i) {
      if (alive[static_cast<size_t>(i)] && quality[static_cast<size_t>(i)] >= 0 &&
          (best < 0 || quality[static_cast<size_t>(i)] > quality[static_cast<size_t>(best)])) {
        best = i;
      }
    }
    if (best < 0) {
      throw InputError("convex decomposition: no ear left with " + std::to_string(remaining) +
                       " vertices (the boundary touches itself or is degenerate)");
    }
    const int a = prev[static_cast<size_t>(best)];
    const int c = next[static_cast<size_t>(best)];
    triangles.push_back({a, best, c});
    alive[static_cast<size_t>(best)] = 0;
    next[static_cast<size_t>(a)] = c;
    prev[static_cast<size_t>(c)] = a;
    --remaining;
    evaluate(a);
    evaluate(c);
  }
  {
    int a = 0;
    while (!alive[static_cast<size_t>(a)]) ++a;
    const int b = next[static_cast<size_t>(a)];
    const int c = next[static_cast<size_t>(b)];
    triangles.push_back({a, b, c});
  }

  // Hertel-Mehlhorn: merge pieces across shared diagonals while convex.
  std::vector<std::vector<int>> pieces;
  pieces.reserve(triangles.size());
  for (const auto& t : triangles) pieces.push_back({t[0], t[1], t[2]});
  std::vector<char> piece_alive(pieces.size(), 1);
  auto key = [](int u, int v) { return std::pair<int, int>(std::min(u, v), std::max(u, v)); };
  auto convex_cleaned = [&](const std::vector<int>& idx, std::vector<int>& out) {
    out.clear();
    const size_t m = idx.size();
    for (size_t i = 0; i < m; ++i) {
      const double s = TurnSine(P(idx[(i + m - 1) % m]), P(idx[i]), P(idx[(i + 1) % m]));
      if (s < -kCollinearSine) return false;
      if (s > kCollinearSine) out.push_back(idx[i]);
    }
    return out.size() >= 3;
  };
  bool merged = true;
  while (merged) {
    merged = false;
    std::map<std::pair<int, int>, std::vector<int>> owners;
    for (size_t p = 0; p < pieces.size(); ++p) {
      if (!piece_alive[p]) continue;
      const auto& v = pieces[p];
      for (size_t i = 0; i < v.size(); ++i) owners[key(v[i], v[(i + 1) % v.size()])].push_back(static_cast<int>(p));
    }
    for (const auto& [edge, who] : owners) {
      if (who.size() != 2) continue;
      const int pa = who[0];
      const int pb = who[1];
      if (!piece_alive[static_cast<size_t>(pa)] || !piece_alive[static_cast<size_t>(pb)]) continue;
      const auto& A = pieces[static_cast<size_t>(pa)];
      const auto& B = pieces[static_cast<size_t>(pb)];
      // Orient: in A the edge runs u -> v, in B v -> u.
      size_t ia = 0;
      while (!(key(A[ia], A[(ia + 1) % A.size()]) == edge)) ++ia;
      const int u = A[ia];
      const int v = A[(ia + 1) % A.size()];
      std::vector<int> joined;
      for (size_t k = 0; k < A.size(); ++k) joined.push_back(A[(ia + 1 + k) % A.size()]);  // v ... u
      size_t ib = 0;
      while (B[ib] != u) ++ib;
      for (size_t k = 1; k + 1 < B.size(); ++k) joined.push_back(B[(ib + k) % B.size()]);
      if (B[(ib + B.size() - 1) % B.size()] != v) continue;  // Not opposite orientation: skip.
      std::vector<int> cleaned;
      if (!convex_cleaned(joined, cleaned) || static_cast<int>(cleaned.size()) > max_vertices) continue;
      pieces[static_cast<size_t>(pa)] = cleaned;
      piece_alive[static_cast<size_t>(pb)] = 0;
      merged = true;
      break;  // Owners are stale now.
    }
  }
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (size_t p = 0; p < pieces.size(); ++p) {
    if (!piece_alive[p]) continue;
    std::vector<Eigen::Vector2d> poly;
    for (int i : pieces[p]) poly.push_back(P(i));
    out.push_back(std::move(poly));
  }
  return out;
}

SimObject PrepareObject(const Object& object, const GeometryOptions& options) {
  SimObject so;
  so.object = object;
  const int n = object.size();
  const double diameter = Diameter(object.points);
  if (!(diameter > 0) || !std::isfinite(diameter)) {
    throw InputError(object.name + ": degenerate object (diameter " + std::to_string(diameter) + ")");
  }
  so.length_scale = options.diameter / diameter;
  const MassProperties m_object = ComputeMassProperties(object.points);
  so.origin_object = m_object.centroid;
  so.points_engine.reserve(static_cast<size_t>(n));
  for (const auto& p : object.points) so.points_engine.emplace_back((p - so.origin_object) * so.length_scale);
  so.arc_engine.assign(static_cast<size_t>(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    so.arc_engine[static_cast<size_t>(i) + 1] =
        so.arc_engine[static_cast<size_t>(i)] +
        (so.points_engine[static_cast<size_t>((i + 1) % n)] - so.points_engine[static_cast<size_t>(i)]).norm();
  }
  const MassProperties m = ComputeMassProperties(so.points_engine);
  so.area = m.area;
  so.inertia = m.inertia;
  so.radius_of_gyration = std::sqrt(m.inertia / m.area);
  so.diameter = diameter * so.length_scale;

  so.collision = so.points_engine;
  if (SignedArea(so.collision) < 0) std::reverse(so.collision.begin(), so.collision.end());
  so.merged_vertices = CleanPolygon(so.collision, options.min_vertex_spacing);
  if (so.collision.size() < 3) {
    throw InputError(object.name + ": the collision polygon degenerates after merging samples closer than " +
                     std::to_string(options.min_vertex_spacing / so.length_scale) + " object units");
  }
  if (static_cast<int>(so.collision.size()) > options.max_collision_vertices) {
    throw InputError(object.name + ": the collision polygon keeps " + std::to_string(so.collision.size()) +
                     " vertices after merging samples closer than 0.5% of the diameter, at most " +
                     std::to_string(options.max_collision_vertices) + " are simulated");
  }
  for (auto& piece : DecomposeConvex(so.collision, options.max_piece_vertices)) {
    if (FinishPiece(piece, options)) {
      so.pieces.push_back(std::move(piece));
    } else {
      ++so.dropped_pieces;
    }
  }
  if (so.pieces.empty()) throw InputError(object.name + ": no usable convex piece");
  return so;
}

double ArcAtPosition(const SimObject& object, double s) {
  const int n = object.object.size();
  const int u = std::clamp(static_cast<int>(std::floor(s)) - 1, 0, n - 1);
  const double t = s - (u + 1);
  const double len = object.arc_engine[static_cast<size_t>(u) + 1] - object.arc_engine[static_cast<size_t>(u)];
  return object.arc_engine[static_cast<size_t>(u)] + t * len;
}

double PositionAtArc(const SimObject& object, double a) {
  const int n = object.object.size();
  const double perimeter = object.arc_engine.back();
  a = std::fmod(a, perimeter);
  if (a < 0) a += perimeter;
  const auto it = std::upper_bound(object.arc_engine.begin(), object.arc_engine.end(), a);
  const int u = std::clamp(static_cast<int>(it - object.arc_engine.begin()) - 1, 0, n - 1);
  const double len = object.arc_engine[static_cast<size_t>(u) + 1] - object.arc_engine[static_cast<size_t>(u)];
  const double t = std::clamp((a - object.arc_engine[static_cast<size_t>(u)]) / len, 0.0, 1.0);
  double s = u + 1 + t;
  if (s >= n + 1) s = 1.0;
  return s;
}

ContactGeometry LocateContact(const SimObject& object, double s, double finger_radius, double skin) {
  const int n = object.object.size();
  if (!std::isfinite(s) || s < 1.0 || s >= n + 1.0) {
    std::ostringstream m;
    m << object.object.name << ": contact position " << s << " outside [1, " << n + 1 << ")";
    throw InputError(m.str());
  }
  ContactGeometry g;
  g.s = s;
  const int u = std::min(static_cast<int>(std::floor(s)) - 1, n - 1);
  const double t = s - (u + 1);
  const Eigen::Vector2d a = object.points_engine[static_cast<size_t>(u)];
  const Eigen::Vector2d b = object.points_engine[static_cast<size_t>((u + 1) % n)];
  const Eigen::Vector2d p = a + t * (b - a);
  const auto& poly = object.collision;
  const int m = static_cast<int>(poly.size());
  const Nearest near = NearestOnPolygon(poly, p);
  g.p_engine = near.q;
  const double vertex_tol = 1e-9;
  if (near.t <= vertex_tol || near.t >= 1.0 - vertex_tol) {
    const int v = near.t <= vertex_tol ? near.edge : (near.edge + 1) % m;
    g.normal_engine = (InwardEdgeNormal(poly, (v + m - 1) % m) + InwardEdgeNormal(poly, v)).normalized();
    g.p_engine = poly[static_cast<size_t>(v)];
  } else {
    g.normal_engine = InwardEdgeNormal(poly, near.edge);
  }
  const double reach = finger_radius + skin;
  g.finger_centre_engine = g.p_engine - g.normal_engine * reach;
  auto clear = [&](const Eigen::Vector2d& c) {
    return !InsidePolygon(poly, c) && NearestOnPolygon(poly, c).distance >= reach * (1.0 - 1e-9);
  };
  if (!clear(g.finger_centre_engine)) {
    // Inside a concave corner: move out along the normal until the disc only touches.
    double lo = reach;
    double hi = 2.0 * reach;
    while (!clear(g.p_engine - g.normal_engine * hi) && hi < 4.0 * object.diameter) hi *= 2.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (clear(g.p_engine - g.normal_engine * mid) ? hi : lo) = mid;
    }
    g.finger_centre_engine = g.p_engine - g.normal_engine * hi;
    const Nearest touch = NearestOnPolygon(poly, g.finger_centre_engine);
    g.p_engine = touch.q;
    g.normal_engine = (touch.q - g.finger_centre_engine).normalized();
    g.moved_out = true;
  }
  // Local faceting: half the exterior angle at the nearest collision vertex.
  int nearest_vertex = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < m; ++v) {
    const double d = (poly[static_cast<size_t>(v)] - g.p_engine).norm();
    if (d < best) {
      best = d;
      nearest_vertex = v;
    }
  }
  // A disc on a face touches a vertex only within the contact tolerance
  // (a quarter of its radius) or when it sits in a concave corner.
  if (best <= 0.25 * finger_radius || g.moved_out) {
    const Eigen::Vector2d e1 =
        poly[static_cast<size_t>(nearest_vertex)] - poly[static_cast<size_t>((nearest_vertex + m - 1) % m)];
    const Eigen::Vector2d e2 =
        poly[static_cast<size_t>((nearest_vertex + 1) % m)] - poly[static_cast<size_t>(nearest_vertex)];
    g.local_faceting = 0.5 * std::abs(std::atan2(Cross(e1, e2), e1.dot(e2)));
  }
  return g;
}

Contact ToContact(const ContactGeometry& g) {
  return Contact{g.p_engine, std::atan2(g.normal_engine.y(), g.normal_engine.x())};
}

}  // namespace trigrasp::sim
