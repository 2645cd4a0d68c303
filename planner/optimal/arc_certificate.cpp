#include "trigrasp/planner/arc_certificate.hpp"

#include "trigrasp/planner/flat_map.hpp"
#include "trigrasp/planner/rounding.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

namespace trigrasp {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The signed quality of a triple is computed to well within this: five
// orders above the rounding of its few dozen operations on O(1) values.
constexpr double kQualityRounding = 1e-9;

// The piece whose Lipschitz radius is the largest of a box's three (the
// first on a tie): the one that keeps the Lipschitz test from proving the
// box, split first by Collect and by Trim's node tree. @p bounds: pointers
// to their PieceBounds.
template <class Bounds>
std::size_t LargestRadius(const Bounds& bounds) {
  std::size_t widest = 0;
  for (std::size_t k = 1; k < 3; ++k) {
    if (bounds[k]->radius > bounds[widest]->radius) widest = k;
  }
  return widest;
}

// Widens every interval of an enclosure by @p tol on both sides.
void Widen(WrenchEnclosure& e, double tol) {
  for (auto* part : {&e.wr, &e.wl, &e.apex, &e.diff}) {
    for (RealInterval& x : *part) x = {RoundDown(x.lo - tol), RoundUp(x.hi + tol)};
  }
}

// Range of A cos x + B sin x over [lo, hi] (hi - lo < 2 pi), before widening.
RealInterval SinusoidRange(double A, double B, double lo, double hi) {
  const double r = std::hypot(A, B);
  const double v0 = A * std::cos(lo) + B * std::sin(lo);
  const double v1 = A * std::cos(hi) + B * std::sin(hi);
  RealInterval out{std::min(v0, v1), std::max(v0, v1)};
  if (r == 0.0) return out;
  const double alpha = std::atan2(B, A);  // the maximum is at x = alpha (mod 2 pi)
  auto hits = [&](double x) {             // whether x + 2 pi k lies in [lo, hi] for some k
    const double k = std::ceil((lo - x) / kTwoPi);
    return x + k * kTwoPi <= hi;
  };
  if (hits(alpha)) out.hi = r;
  if (hits(alpha + std::numbers::pi)) out.lo = -r;
  return out;
}

void Join(WrenchEnclosure& into, const WrenchEnclosure& e, bool& empty) {
  into = empty ? e : Hull(into, e);
  empty = false;
}

}  // namespace

ArcCertifier::ArcCertifier(const Object& object, const GraspPredicate& predicate)
    : object_(&object), phi_(FrictionHalfAngle(predicate.mu())), min_quality_(predicate.min_quality()),
      shifts_(predicate.shifts()), frame_(ObjectWrenchFrame(object)),
      axis_angle_(std::atan2(frame_.axis.y(), frame_.axis.x())) {
  if (predicate.size() != object.size()) {
    throw InputError("arc certificate: the predicate has " + std::to_string(predicate.size()) +
                     " samples, the object " + std::to_string(object.size()));
  }
  const int n = object.size();
  edge_theta_.resize(static_cast<size_t>(n));
  for (int u = 0; u < n; ++u) {
    const Eigen::Vector2d d = object.points[static_cast<size_t>((u + 1) % n)] - object.points[static_cast<size_t>(u)];
    // Inward: to the left of the direction of travel when counter-clockwise.
    const Eigen::Vector2d in =
        object.counter_clockwise ? Eigen::Vector2d(-d.y(), d.x()) : Eigen::Vector2d(d.y(), -d.x());
    edge_theta_[static_cast<size_t>(u)] = std::atan2(in.y(), in.x());
  }
  cones_.resize(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) {
    const double a = edge_theta_[static_cast<size_t>((v + n - 1) % n)];
    const double b = edge_theta_[static_cast<size_t>(v)];
    const double d = std::remainder(b - a, kTwoPi);  // in [-pi, pi]
    cones_[static_cast<size_t>(v)] = d >= 0 ? RealInterval{a, a + d} : RealInterval{a + d, a};
  }
  // Wrench path lengths, unrolled over two turns: edge_path_[k] sums the
  // edges 0 .. k-1 (|dp| / L each), cone_path_[k] the cones of vertices
  // 0 .. k-1 (width times the largest speed sqrt(1 + |q|^2)).
  edge_path_.assign(2 * static_cast<size_t>(n) + 1, 0.0);
  cone_path_.assign(2 * static_cast<size_t>(n) + 1, 0.0);
  for (int k = 0; k < 2 * n; ++k) {
    const int u = k % n;
    const Eigen::Vector2d d = object.points[static_cast<size_t>((u + 1) % n)] - object.points[static_cast<size_t>(u)];
    edge_path_[static_cast<size_t>(k) + 1] = edge_path_[static_cast<size_t>(k)] + d.norm() / frame_.length;
    const RealInterval& c = cones_[static_cast<size_t>(u)];
    cone_path_[static_cast<size_t>(k) + 1] = cone_path_[static_cast<size_t>(k)] + (c.hi - c.lo) * ConeSpeed(u);
  }
}

double ArcCertifier::ConeSpeed(int v) const {
  const Eigen::Vector2d q = (object_->points[static_cast<size_t>(v)] - frame_.origin) / frame_.length;
  return std::sqrt(1.0 + q.squaredNorm());
}

RealInterval ArcCertifier::VertexCone(int v) const { return cones_[static_cast<size_t>(v)]; }

WrenchEnclosure ArcCertifier::EnclosePointContact(const Eigen::Vector2d& p, double theta) const {
  const auto w = PrimitiveWrenches(Contact{p, theta}, phi_, frame_);
  WrenchEnclosure e = EnclosePoint(w[0], w[1]);
  // The wrenches took a libm sine and cosine (within an ulp) and a few
  // operations on the lever arm: 64 ulps of the largest term bounds it.
  const double lever = (p - frame_.origin).norm() / frame_.length;
  Widen(e, 0x1p-46 * (1.0 + lever));
  return e;
}

WrenchEnclosure ArcCertifier::EncloseSegment(int u, double t0, double t1) const {
  const int n = object_->size();
  const Eigen::Vector2d a = object_->points[static_cast<size_t>(u)];
  const Eigen::Vector2d b = object_->points[static_cast<size_t>((u + 1) % n)];
  const double theta = edge_theta_[static_cast<size_t>(u)];
  // With the normal fixed, every wrench coordinate, the apex w_r x w_l =
  // sin 2 phi ((p - o)_y / L, -(p - o)_x / L, 1) and the difference are affine
  // in the position along the edge: the hull of the two ends encloses them.
  WrenchEnclosure e = EnclosePointContact(a + t0 * (b - a), theta);
  if (t1 > t0) e = Hull(e, EnclosePointContact(a + t1 * (b - a), theta));
  return e;
}

WrenchEnclosure ArcCertifier::EncloseCone(int v, const RealInterval& cone_world) const {
  // In the frame's coordinates (PrimitiveWrenches): positions and normals
  // turned by -alpha, alpha the angle of its axis.
  const Eigen::Vector2d q =
      InFrameAxes(frame_, object_->points[static_cast<size_t>(v)] - frame_.origin) / frame_.length;
  const RealInterval cone{cone_world.lo - axis_angle_, cone_world.hi - axis_angle_};
  const double s = std::sin(phi_);
  WrenchEnclosure e;
  // w(psi) = (cos psi, sin psi, q_x sin psi - q_y cos psi), psi = theta -+ phi.
  for (int side = 0; side < 2; ++side) {
    const double shift = side == 0 ? -phi_ : phi_;
    auto& w = side == 0 ? e.wr : e.wl;
    w[0] = SinusoidRange(1.0, 0.0, cone.lo + shift, cone.hi + shift);
    w[1] = SinusoidRange(0.0, 1.0, cone.lo + shift, cone.hi + shift);
    w[2] = SinusoidRange(-q.y(), q.x(), cone.lo + shift, cone.hi + shift);
  }
  // w_l - w_r = 2 sin phi (-sin theta, cos theta, q_x cos theta + q_y sin theta).
  e.diff[0] = SinusoidRange(0.0, -2.0 * s, cone.lo, cone.hi);
  e.diff[1] = SinusoidRange(2.0 * s, 0.0, cone.lo, cone.hi);
  e.diff[2] = SinusoidRange(2.0 * s * q.x(), 2.0 * s * q.y(), cone.lo, cone.hi);
  // The apex does not depend on the normal: sin 2 phi (q_y, -q_x, 1).
  const double s2 = std::sin(2.0 * phi_);
  e.apex[0] = {s2 * q.y(), s2 * q.y()};
  e.apex[1] = {-s2 * q.x(), -s2 * q.x()};
  e.apex[2] = {s2, s2};
  Widen(e, 0x1p-44 * (1.0 + q.norm()));
  return e;
}

// Enclosures of the whole pieces of one arc, computed once: the cone of
// every vertex and the whole of every edge, by unwrapped index from first,
// in segment trees, so that the hull of any range of them costs O(log n)
// Hulls and at most 4 n enclosures of memory (a sparse table's two Hulls
// cost n log n: gigabytes for an arc of 10^5 samples).
struct ArcCertifier::PieceCache {
  long long first = 0;
  std::optional<EnclosureTree> cones;
  std::optional<EnclosureTree> edges;

  // The hull of pieces lo .. hi (unwrapped indices, lo <= hi), or nullopt
  // when the cache does not hold them all.
  std::optional<WrenchEnclosure> Range(const EnclosureTree& t, long long lo, long long hi) const {
    const long long i = lo - first, j = hi - first;
    if (i < 0 || j >= t.size()) return std::nullopt;
    return t.Range(static_cast<int>(i), static_cast<int>(j) + 1);
  }
};

WrenchEnclosure ArcCertifier::EncloseCached(const PositionArc& arc, const PieceCache* cache, bool cones) const {
  const int n = object_->size();
  // 0-based and unwrapped from here on; with a cache, relative to its first piece.
  double x0 = arc.begin - 1.0;
  if (cache) {
    double d = std::fmod(x0 - static_cast<double>(cache->first), static_cast<double>(n));
    if (d < 0) d += n;
    x0 = static_cast<double>(cache->first) + d;
  }
  const double x1 = x0 + arc.length;
  WrenchEnclosure e;
  bool empty = true;
  auto segment = [&](long long u) {
    const double t0 = std::max(x0 - static_cast<double>(u), 0.0);
    const double t1 = std::min(x1 - static_cast<double>(u), 1.0);
    Join(e, EncloseSegment(static_cast<int>(u % n), t0, std::max(t0, t1)), empty);
  };
  // Edges first_edge .. last_edge: the two ends in part, those between whole.
  const long long first_edge = static_cast<long long>(std::floor(x0));
  const long long last_edge = std::max(first_edge, static_cast<long long>(std::ceil(x1)) - 1);
  segment(first_edge);
  if (last_edge > first_edge) segment(last_edge);
  if (last_edge > first_edge + 1) {
    const auto whole = cache ? cache->Range(*cache->edges, first_edge + 1, last_edge - 1) : std::nullopt;
    if (whole) {
      Join(e, *whole, empty);
    } else {
      for (long long u = first_edge + 1; u < last_edge; ++u)
        Join(e, EncloseSegment(static_cast<int>(u % n), 0.0, 1.0), empty);
    }
  }
  const long long v0 = static_cast<long long>(std::ceil(x0)), v1 = static_cast<long long>(std::floor(x1));
  if (cones && v1 >= v0) {
    const auto all = cache ? cache->Range(*cache->cones, v0, v1) : std::nullopt;
    if (all) {
      Join(e, *all, empty);
    } else {
      for (long long v = v0; v <= v1; ++v) {
        const int vertex = static_cast<int>(v % n);
        Join(e, EncloseCone(vertex, VertexCone(vertex)), empty);
      }
    }
  }
  return e;
}

WrenchEnclosure ArcCertifier::Enclose(const PositionArc& arc) const { return EncloseCached(arc, nullptr, true); }

Contact ArcCertifier::ContactAt(double s) const {
  const int n = object_->size();
  s = WrapPosition(s, n);
  const int u = std::min(static_cast<int>(std::floor(s)) - 1, n - 1);
  const double t = s - (u + 1);
  if (t == 0.0) {
    const RealInterval cone = VertexCone(u);
    return Contact{object_->points[static_cast<size_t>(u)], 0.5 * (cone.lo + cone.hi)};
  }
  const Eigen::Vector2d a = object_->points[static_cast<size_t>(u)];
  const Eigen::Vector2d b = object_->points[static_cast<size_t>((u + 1) % n)];
  return Contact{a + t * (b - a), edge_theta_[static_cast<size_t>(u)]};
}

// One finger's part of a box: the contacts of an arc (with or without its
// vertices' cones), or one vertex with the normals of part of its cone.
struct ArcCertifier::Piece {
  PositionArc arc;
  bool cones = true;  // the arc's vertices with their cones (else edge normals only)
  int vertex = -1;    // >= 0: only this vertex, normals in cone
  RealInterval cone;
  PositionArc extent(int) const { return vertex >= 0 ? PositionArc{vertex + 1.0, 0.0} : arc; }
};

WrenchEnclosure ArcCertifier::EnclosePiece(const Piece& piece, const PieceCache* cache) const {
  return piece.vertex >= 0 ? EncloseCone(piece.vertex, piece.cone) : EncloseCached(piece.arc, cache, piece.cones);
}

// The centre contact of a piece and a bound on the distance in wrench
// space from its primitive wrenches to those of any contact of the piece:
// the wrench path length from the centre to the farther end (|dp| / L along
// an edge: the force is fixed and the torque moves by (dp x f) / L; at a
// vertex, sqrt(1 + |q|^2) per radian of normal, the largest speed of
// (cos psi, sin psi, q x (cos psi, sin psi))).
Contact ArcCertifier::Centre(const Piece& piece, double& radius) const {
  const int n = object_->size();
  if (piece.vertex >= 0) {
    radius = 0.5 * (piece.cone.hi - piece.cone.lo) * ConeSpeed(piece.vertex);
    return Contact{object_->points[static_cast<size_t>(piece.vertex)], 0.5 * (piece.cone.lo + piece.cone.hi)};
  }
  // Unrolled from the arc's first edge, which lies in [0, n).
  const double x0 = piece.arc.begin - 1.0;
  const double xc = x0 + 0.5 * piece.arc.length;
  const double x1 = x0 + piece.arc.length;
  // Path length from a to b (unwrapped, 0 <= a <= b < 2 n): edge parts and
  // the cones passed (also for a piece without its vertices' cones: the
  // normal still turns through them between its edges), with the cone of a
  // vertex at a or b only when vertex_a or vertex_b (a piece without its
  // cones holds a vertex at one of its ends with its edge's normal alone).
  // The prefix sums round to about 1e-14, far below the 1e-9 that Decide
  // keeps.
  auto path = [&](double a, double b, bool vertex_a, bool vertex_b) {
    const long long ua = static_cast<long long>(std::floor(a)), ub = static_cast<long long>(std::floor(b));
    auto edge = [&](long long u) {
      return edge_path_[static_cast<size_t>(u) + 1] - edge_path_[static_cast<size_t>(u)];
    };
    double len = ua == ub ? (b - a) * edge(ua)
                          : (static_cast<double>(ua + 1) - a) * edge(ua) +
                                (edge_path_[static_cast<size_t>(ub)] - edge_path_[static_cast<size_t>(ua) + 1]) +
                                (b - static_cast<double>(ub)) * (ub < 2 * n ? edge(ub) : 0.0);
    long long v0 = static_cast<long long>(std::ceil(a)), v1 = ub;  // vertices v0 .. v1
    if (!vertex_a && static_cast<double>(v0) == a) ++v0;
    if (!vertex_b && static_cast<double>(v1) == b) --v1;
    if (v1 >= v0) len += cone_path_[static_cast<size_t>(v1) + 1] - cone_path_[static_cast<size_t>(v0)];
    return len;
  };
  radius = std::max(path(x0, xc, piece.cones, true), path(xc, x1, true, piece.cones));
  return ContactAt(xc + 1.0);
}

// What Decide needs of one piece: the primitive wrenches of its centre
// contact, the radius about them (Centre), and its enclosure once asked
// for. Trim keeps one per node of its subdivision, since a node's piece
// meets many others.
struct ArcCertifier::PieceBound {
  std::array<Eigen::Vector3d, 2> wrenches;
  double radius = 0.0;
  std::optional<WrenchEnclosure> enclosure;
};

// Trim's tables (their use is described there): what is known of each node
// box whose own bounds were tried, and the bounds of each finger's nodes.
struct ArcCertifier::TrimMemory::Tables {
  FlatMap<std::array<std::uint64_t, 3>, std::int8_t> memo;
  std::array<FlatMap<std::uint64_t, PieceBound>, 3> node_bounds;  // per finger, by node key
};

ArcCertifier::TrimMemory::TrimMemory() = default;
ArcCertifier::TrimMemory::~TrimMemory() = default;
ArcCertifier::TrimMemory::TrimMemory(TrimMemory&&) noexcept = default;
ArcCertifier::TrimMemory& ArcCertifier::TrimMemory::operator=(TrimMemory&&) noexcept = default;

ArcCertifier::PieceBound ArcCertifier::BoundPiece(const Piece& piece) const {
  PieceBound b;
  b.wrenches = PrimitiveWrenches(Centre(piece, b.radius), phi_, frame_);
  return b;
}

BoxVerdict ArcCertifier::Decide(const std::array<Piece, 3>& box, const std::array<const PieceCache*, 3>& caches,
                                const std::array<PieceBound*, 3>& bounds, std::size_t& first_shift) const {
  std::array<Eigen::Vector3d, 6> w;
  double radius = 0.0;
  for (size_t f = 0; f < 3; ++f) {
    w[2 * f] = bounds[f]->wrenches[0];
    w[2 * f + 1] = bounds[f]->wrenches[1];
    radius = std::max(radius, bounds[f]->radius);
  }
  // The signed quality is 1-Lipschitz in the wrenches (grasp_quality.hpp):
  // every triple of the box is within radius of the centre's value.
  const double g = SignedQuality(w);
  if (g - radius > min_quality_ + kQualityRounding) return BoxVerdict::kAllPass;
  // The centre triple is a triple of the box (its contacts lie on the
  // pieces, unless a piece leaves its vertices' cones out): when it fails,
  // so does the box, found without splitting it down to where every triple
  // fails.
  const bool centre_inside =
      std::all_of(box.begin(), box.end(), [](const Piece& p) { return p.cones || p.vertex >= 0; });
  if (g + radius < min_quality_ - kQualityRounding || (centre_inside && g < min_quality_ - kQualityRounding)) {
    return BoxVerdict::kNonePass;
  }
  // The interval bounds: they refute a box in which no triple is force
  // closure, and prove one in which every triple is, with the margin's
  // shifted wrenches too (every vertex v of P_Q strictly inside the hull:
  // the hull contains P_Q, hence the ball of radius Q). A shifted bound
  // that fails refutes nothing: the ball can fit where P_Q does not. The
  // shifts are tried in cyclic order from the one that failed last, since
  // neighbouring boxes tend to fail at the same vertex (the verdict does
  // not depend on the order).
  for (size_t f = 0; f < 3; ++f) {
    if (!bounds[f]->enclosure) bounds[f]->enclosure = EnclosePiece(box[f], caches[f]);
  }
  const WrenchEnclosure& a = *bounds[0]->enclosure;
  const WrenchEnclosure& b = *bounds[1]->enclosure;
  const WrenchEnclosure& c = *bounds[2]->enclosure;
  const BoxVerdict plain = BoundTriple(a, b, c);
  if (plain != BoxVerdict::kAllPass) return plain;
  const std::size_t m = shifts_.size();
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t k = (first_shift + i) % m;
    const Eigen::Vector3d& v = shifts_[k];
    if (BoundTriple(ShiftEnclosure(a, v), ShiftEnclosure(b, v), ShiftEnclosure(c, v)) != BoxVerdict::kAllPass) {
      first_shift = k;
      return BoxVerdict::kUnsure;
    }
  }
  return BoxVerdict::kAllPass;
}

void ArcCertifier::Collect(const std::array<Piece, 3>& box, const std::array<const PieceCache*, 3>& caches,
                           const std::array<PieceBound*, 3>& bounds, const ArcOptions& options, int max_leaves,
                           long long& boxes, std::vector<ArcBox>& out, std::size_t& first_shift) const {
  if (static_cast<int>(out.size()) >= max_leaves || boxes >= options.max_boxes) return;
  const int n = object_->size();
  ++boxes;
  const BoxVerdict v = Decide(box, caches, bounds, first_shift);
  if (v == BoxVerdict::kAllPass) return;
  auto fail = [&] { out.push_back({box[0].extent(n), box[1].extent(n), box[2].extent(n)}); };
  if (v == BoxVerdict::kNonePass) return fail();
  // A sub-box changes one piece: the other two keep their bounds (and the
  // enclosures Decide filled in), so only the new piece is bounded.
  auto recurse = [&](size_t f, const Piece& p) {
    std::array<Piece, 3> b = box;
    b[f] = p;
    PieceBound bound = BoundPiece(p);
    std::array<PieceBound*, 3> sub = bounds;
    sub[f] = &bound;
    Collect(b, caches, sub, options, max_leaves, boxes, out, first_shift);
  };
  // The three ways of splitting a piece, each false when it cannot:
  // an arc halved (at the nearest sample inside when it spans more than an
  // edge, so that a vertex is not cut from its cone) down to
  // options.resolution; a short arc's vertices, each with its cone, split
  // off the rest (edge normals only); a cone halved down to
  // options.cone_resolution.
  auto arc_splits = [&](size_t k) { return box[k].vertex < 0 && box[k].arc.length > options.resolution; };
  auto width = [&](size_t k) { return box[k].cone.hi - box[k].cone.lo; };
  auto cone_splits = [&](size_t k) { return box[k].vertex >= 0 && width(k) > options.cone_resolution; };
  auto split_arc = [&](size_t k) {
    if (!arc_splits(k)) return false;
    const PositionArc& arc = box[k].arc;
    double half = 0.5 * arc.length;
    if (arc.length > 1.0) {
      const double mid = std::round(arc.begin + half);
      half = std::clamp(mid - arc.begin, 0.5 * options.resolution, arc.length - 0.5 * options.resolution);
    }
    Piece p = box[k];
    p.arc.length = half;
    recurse(k, p);
    p.arc.begin = WrapPosition(arc.begin + half, n);
    p.arc.length = arc.length - half;
    recurse(k, p);
    return true;
  };
  auto split_vertices = [&](size_t k) {
    const Piece& p = box[k];
    if (p.vertex >= 0 || !p.cones) return false;
    const double x0 = p.arc.begin - 1.0;
    const long long v0 = static_cast<long long>(std::ceil(x0));
    if (static_cast<double>(v0) > x0 + p.arc.length) return false;  // no vertex on it
    Piece edges = p;
    edges.cones = false;
    recurse(k, edges);
    for (long long v = v0; static_cast<double>(v) <= x0 + p.arc.length; ++v) {
      Piece c;
      c.vertex = static_cast<int>(v % n);
      c.cone = VertexCone(c.vertex);
      recurse(k, c);
    }
    return true;
  };
  auto split_cone = [&](size_t k) {
    if (!cone_splits(k)) return false;
    const Piece& p = box[k];
    Piece c = p;
    const double mid = 0.5 * (p.cone.lo + p.cone.hi);
    c.cone.hi = mid;
    recurse(k, c);
    c.cone = {mid, p.cone.hi};
    recurse(k, c);
    return true;
  };
  // The piece farthest from its centre in wrench space first (its radius
  // is the Lipschitz bound's), in whichever way it can be split.
  const size_t widest = LargestRadius(bounds);
  if (split_arc(widest) || split_vertices(widest) || split_cone(widest)) return;
  // Otherwise, for the interval bounds: the longest arc, then a short arc's
  // vertices, then the widest cone.
  size_t f = 3;
  for (size_t k = 0; k < 3; ++k) {
    if (arc_splits(k) && (f == 3 || box[k].arc.length > box[f].arc.length)) f = k;
  }
  if (f < 3) {
    split_arc(f);
    return;
  }
  for (size_t k = 0; k < 3; ++k) {
    if (split_vertices(k)) return;
  }
  for (size_t k = 0; k < 3; ++k) {
    if (cone_splits(k) && (f == 3 || width(k) > width(f))) f = k;
  }
  if (f < 3) {
    split_cone(f);
    return;
  }
  fail();
}

std::vector<ArcBox> ArcCertifier::FailingBoxes(const ArcBox& arcs, const ArcOptions& options, int max_leaves,
                                               long long& boxes) const {
  std::vector<ArcBox> out;
  std::array<Piece, 3> box;
  for (size_t f = 0; f < 3; ++f) box[f].arc = arcs[f];
  std::array<PieceBound, 3> bounds{BoundPiece(box[0]), BoundPiece(box[1]), BoundPiece(box[2])};
  std::size_t first_shift = 0;
  Collect(box, {nullptr, nullptr, nullptr}, {&bounds[0], &bounds[1], &bounds[2]}, options, max_leaves, boxes, out,
          first_shift);
  if (boxes >= options.max_boxes) return {arcs};
  return out;
}

// Trim's search. Every check is answered over one fixed dyadic subdivision
// of the arcs given (node (level, k) of finger f: offsets [k w, (k + 1) w],
// w = its length / 2^level), with the verdict of every node box remembered:
// a proven box proves each of its sub-boxes, so a check after a small
// change of the ends re-proves only the nodes near the ends that moved.
class ArcCertifier::TrimSearch {
 public:
  TrimSearch(const ArcCertifier& certifier, const ArcBox& arcs, const ArcOptions& options, TrimMemory::Tables& tables);

  // The steps of Trim: the arcs given when they pass; else the anchor (0),
  // the uniform shrink about it (1) and each end extended back (2).
  ArcCertificate Run();

 private:
  // Sub-arcs by their offsets from the begin of the arcs given: [b, e].
  using Offsets = std::array<std::array<double, 2>, 3>;
  struct Node {
    int level = 0;
    long long k = 0;
    double lo = 0.0, hi = 0.0;  // offsets
  };
  using Nodes = std::array<Node, 3>;
  static constexpr int kMaxLevel = 48;

  // The pieces of the arcs given, enclosed once for every check.
  void CachePieces();
  ArcBox BoxOf(const Offsets& o) const;
  std::array<Piece, 3> PiecesOf(const Offsets& o) const;
  static std::array<std::uint64_t, 3> KeyOf(const Nodes& nodes);
  static Offsets SpanOf(const Nodes& nodes);
  // A node's halves, split as Collect splits an arc: at the nearest sample
  // when it spans more than an edge, so that a vertex stays at an end.
  std::array<Node, 2> Children(std::size_t f, const Node& node) const;
  // What is known of a node box, its own bounds tried once: 1 when every
  // triple passes, 0 when one fails, -1 while unsure and not split. Valid
  // until the next insertion into the memo.
  std::int8_t& Known(const Nodes& nodes);
  // Whether every triple of a node box passes (remembered).
  bool Prove(const Nodes& nodes);
  // Whether every triple of the query box q (offsets) inside a node box
  // passes. A node box inside q is proven; one reaching out of q passes
  // when its own bounds prove it (a proof of a box reaching out of q is
  // reused by every later check inside it), and is otherwise split at its
  // widest finger not inside q, without proving the part outside q (which
  // can fail where q passes); at the finest level it is proven whole.
  bool Query(const Nodes& nodes, const Offsets& q);
  // The contacts at an end of a checked arc: the edge point, or at a vertex
  // the two ends of its cone (its edges' normals).
  std::vector<Contact> EndContacts(std::size_t f, double offset) const;
  // Whether a triple of contacts at the corners of a checked box fails
  // (the passing set usually ends at a corner first): then the box fails,
  // found by a few exact qualities instead of a search through its proofs.
  bool CornerFails(const Offsets& o) const;
  // A check passes when the certificate proves it within its share of the
  // boxes (round_boxes, and what is left of max_boxes); one that runs out
  // counts as failing, so the arcs returned are always proven.
  bool Passes(const Offsets& o);
  // Every arc shrunk about its anchor to 1 - lambda of its length.
  Offsets Shrunk(double lambda) const;
  // Step 0, when the middles fail: the points half an edge either side of
  // the middles, the triple nearest them first; false (the anchor left at
  // the middles) when none passes.
  bool AnchorBesideMiddles();
  // Step 1: the smallest uniform shrink about the anchor that passes.
  Offsets ShrinkUniformly();
  // Step 2: each end of @p best extended back towards the arc given.
  Offsets ExtendEnds(Offsets best);

  const ArcCertifier& c_;
  const ArcBox& arcs_;
  const ArcOptions& options_;
  const int n_;
  std::array<PieceCache, 3> caches_;
  std::array<const PieceCache*, 3> cache_ptrs_{};
  ArcCertificate out_;
  ArcOptions bounded_;  // max_boxes: where the current check stops
  // What is known of each node box whose own bounds were tried (Known),
  // and the bounds of each finger's nodes.
  FlatMap<std::array<std::uint64_t, 3>, std::int8_t>& memo_;
  std::array<FlatMap<std::uint64_t, PieceBound>, 3>& node_bounds_;
  std::size_t first_shift_ = 0;  // Decide's first margin shift
  // The point of each arc that the shrink closes on (offsets): its middle,
  // or the first triple of points next to the middles that passes.
  std::array<double, 3> anchor_{};
};

ArcCertifier::TrimSearch::TrimSearch(const ArcCertifier& certifier, const ArcBox& arcs, const ArcOptions& options,
                                     TrimMemory::Tables& tables)
    : c_(certifier), arcs_(arcs), options_(options), n_(certifier.object_->size()), bounded_(options),
      memo_(tables.memo), node_bounds_(tables.node_bounds) {
  CachePieces();
  memo_.Clear();
  for (auto& bounds : node_bounds_) bounds.Clear();
  for (std::size_t f = 0; f < 3; ++f) anchor_[f] = 0.5 * arcs_[f].length;
}

void ArcCertifier::TrimSearch::CachePieces() {
  for (size_t f = 0; f < 3; ++f) {
    PieceCache& c = caches_[f];
    const double x0 = arcs_[f].begin - 1.0;
    c.first = static_cast<long long>(std::floor(x0));
    const long long last = static_cast<long long>(std::floor(x0 + arcs_[f].length)) + 1;
    std::vector<WrenchEnclosure> cones, edges;
    for (long long k = c.first; k <= last; ++k) {
      cones.push_back(c_.EncloseCone(static_cast<int>(k % n_), c_.VertexCone(static_cast<int>(k % n_))));
      edges.push_back(c_.EncloseSegment(static_cast<int>(k % n_), 0.0, 1.0));
    }
    c.cones.emplace(std::move(cones));
    c.edges.emplace(std::move(edges));
    cache_ptrs_[f] = &caches_[f];
  }
}

ArcBox ArcCertifier::TrimSearch::BoxOf(const Offsets& o) const {
  ArcBox box;
  for (size_t f = 0; f < 3; ++f) box[f] = {WrapPosition(arcs_[f].begin + o[f][0], n_), o[f][1] - o[f][0]};
  return box;
}

std::array<ArcCertifier::Piece, 3> ArcCertifier::TrimSearch::PiecesOf(const Offsets& o) const {
  std::array<Piece, 3> box;
  const ArcBox b = BoxOf(o);
  for (size_t f = 0; f < 3; ++f) box[f].arc = b[f];
  return box;
}

std::array<std::uint64_t, 3> ArcCertifier::TrimSearch::KeyOf(const Nodes& nodes) {
  std::array<std::uint64_t, 3> key{};
  for (size_t f = 0; f < 3; ++f)
    key[f] = static_cast<std::uint64_t>(nodes[f].level) << 56 | static_cast<std::uint64_t>(nodes[f].k);
  return key;
}

ArcCertifier::TrimSearch::Offsets ArcCertifier::TrimSearch::SpanOf(const Nodes& nodes) {
  Offsets o;
  for (size_t f = 0; f < 3; ++f) o[f] = {nodes[f].lo, nodes[f].hi};
  return o;
}

std::array<ArcCertifier::TrimSearch::Node, 2> ArcCertifier::TrimSearch::Children(size_t f, const Node& node) const {
  const double len = node.hi - node.lo;
  double half = 0.5 * len;
  if (len > 1.0) {
    const double begin = arcs_[f].begin + node.lo;
    half = std::clamp(std::round(begin + half) - begin, 0.5 * options_.resolution, len - 0.5 * options_.resolution);
  }
  return std::array<Node, 2>{Node{node.level + 1, 2 * node.k, node.lo, node.lo + half},
                             Node{node.level + 1, 2 * node.k + 1, node.lo + half, node.hi}};
}

std::int8_t& ArcCertifier::TrimSearch::Known(const Nodes& nodes) {
  const auto key = KeyOf(nodes);
  auto [known_value, fresh] = memo_.TryEmplace(key);
  if (!fresh) return *known_value;
  *known_value = -1;
  const std::array<Piece, 3> box = PiecesOf(SpanOf(nodes));
  ++out_.boxes;
  std::array<PieceBound*, 3> bounds;
  for (size_t f = 0; f < 3; ++f) {  // three maps: no insertion moves another's values
    auto [b, new_bound] = node_bounds_[f].TryEmplace(key[f]);
    if (new_bound) *b = c_.BoundPiece(box[f]);
    bounds[f] = b;
  }
  const BoxVerdict verdict = c_.Decide(box, cache_ptrs_, bounds, first_shift_);
  if (verdict != BoxVerdict::kUnsure) *known_value = verdict == BoxVerdict::kAllPass;
  return *known_value;
}

bool ArcCertifier::TrimSearch::Prove(const Nodes& nodes) {
  if (out_.boxes >= bounded_.max_boxes) return false;
  if (const std::int8_t k = Known(nodes); k >= 0) return k == 1;
  const Offsets o = SpanOf(nodes);
  bool result = true;
  // The node's piece bounds, which Known(nodes) above stored.
  const auto key = KeyOf(nodes);
  std::array<PieceBound*, 3> bounds;
  for (size_t g = 0; g < 3; ++g) bounds[g] = node_bounds_[g].Find(key[g]);
  // The finger to split: the one whose piece is farthest from its centre
  // in wrench space (its radius is the Lipschitz bound's), the first on a
  // tie. When that piece is at the finest level (its radius is then its
  // vertices' cones), halving the others cannot prove the box by that
  // bound: Collect splits its cones off first.
  const size_t widest = LargestRadius(bounds);
  const bool splittable = o[widest][1] - o[widest][0] > options_.resolution && nodes[widest].level < kMaxLevel;
  if (!splittable) {  // the finest level: vertices and cones, as FailingBoxes splits them
    std::vector<ArcBox> failing;
    c_.Collect(PiecesOf(o), cache_ptrs_, bounds, bounded_, 1, out_.boxes, failing, first_shift_);
    result = failing.empty();
  } else {
    for (const Node& c : Children(widest, nodes[widest])) {
      Nodes sub = nodes;
      sub[widest] = c;
      if (!Prove(sub)) {
        result = false;
        break;
      }
    }
  }
  if (out_.boxes >= bounded_.max_boxes) return false;  // unknown, not remembered
  Known(nodes) = result;  // looked up again: the map may have rehashed while the halves were proven
  return result;
}

bool ArcCertifier::TrimSearch::Query(const Nodes& nodes, const Offsets& q) {
  const Offsets sp = SpanOf(nodes);
  for (size_t f = 0; f < 3; ++f) {
    if (sp[f][1] < q[f][0] || sp[f][0] > q[f][1]) return true;  // no triple of q here
  }
  size_t f = 3;
  for (size_t g = 0; g < 3; ++g) {
    const bool inside = sp[g][0] >= q[g][0] && sp[g][1] <= q[g][1];
    if (!inside && (f == 3 || sp[g][1] - sp[g][0] > sp[f][1] - sp[f][0])) f = g;
  }
  if (f == 3) return Prove(nodes);  // the node box lies in q
  if (out_.boxes >= bounded_.max_boxes) return false;
  if (Known(nodes) == 1) return true;
  // At the finest level the node itself: proving a little more than the
  // part inside q costs at most a resolution step at the ends of q, and
  // the proof is remembered for the next check, which moves an end a
  // little (a part clipped to q would be decided again every time).
  if (sp[f][1] - sp[f][0] <= options_.resolution || nodes[f].level >= kMaxLevel) return Prove(nodes);
  for (const Node& c : Children(f, nodes[f])) {
    Nodes sub = nodes;
    sub[f] = c;
    if (!Query(sub, q)) return false;
  }
  return true;
}

std::vector<Contact> ArcCertifier::TrimSearch::EndContacts(size_t f, double offset) const {
  const double s = WrapPosition(arcs_[f].begin + offset, n_);
  std::vector<Contact> at;
  if (s == std::floor(s)) {
    const int v = (static_cast<int>(s) - 1 + n_) % n_;
    const RealInterval cone = c_.VertexCone(v);
    for (double theta : {cone.lo, cone.hi}) at.push_back(Contact{c_.object_->points[static_cast<size_t>(v)], theta});
  } else {
    at.push_back(c_.ContactAt(s));
  }
  return at;
}

bool ArcCertifier::TrimSearch::CornerFails(const Offsets& o) const {
  std::array<std::vector<Contact>, 3> ends;
  for (size_t f = 0; f < 3; ++f) {
    for (double offset : {o[f][0], o[f][1]}) {
      for (const Contact& c : EndContacts(f, offset)) ends[f].push_back(c);
    }
  }
  std::array<Eigen::Vector3d, 6> w;
  for (const Contact& a : ends[0]) {
    const auto wa = PrimitiveWrenches(a, c_.phi_, c_.frame_);
    w[0] = wa[0], w[1] = wa[1];
    for (const Contact& b : ends[1]) {
      const auto wb = PrimitiveWrenches(b, c_.phi_, c_.frame_);
      w[2] = wb[0], w[3] = wb[1];
      for (const Contact& c : ends[2]) {
        const auto wc = PrimitiveWrenches(c, c_.phi_, c_.frame_);
        w[4] = wc[0], w[5] = wc[1];
        if (SignedQuality(w) < c_.min_quality_ - kQualityRounding) return true;
      }
    }
  }
  return false;
}

bool ArcCertifier::TrimSearch::Passes(const Offsets& o) {
  ++out_.rounds;
  if (CornerFails(o)) return false;
  bounded_.max_boxes = std::min(options_.max_boxes, out_.boxes + options_.round_boxes);
  Nodes root;
  for (size_t f = 0; f < 3; ++f) root[f] = Node{0, 0, 0.0, arcs_[f].length};
  return Query(root, o) && out_.boxes < bounded_.max_boxes;
}

ArcCertifier::TrimSearch::Offsets ArcCertifier::TrimSearch::Shrunk(double lambda) const {
  Offsets o;
  for (size_t f = 0; f < 3; ++f)
    o[f] = {lambda * anchor_[f], arcs_[f].length - lambda * (arcs_[f].length - anchor_[f])};
  return o;
}

bool ArcCertifier::TrimSearch::AnchorBesideMiddles() {
  // A middle at a vertex has the vertex's whole cone of normals, and on a
  // faceted outline that cone can fail where the edges beside it pass:
  // then the points half an edge either side of the middles (edge
  // midpoints when the middle is a vertex).
  const std::array<double, 3> steps = {0.0, -0.5, 0.5};
  std::vector<std::array<double, 3>> candidates;
  for (double a : steps) {
    for (double b : steps) {
      for (double c : steps) candidates.push_back({a, b, c});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) {
    return std::abs(x[0]) + std::abs(x[1]) + std::abs(x[2]) < std::abs(y[0]) + std::abs(y[1]) + std::abs(y[2]);
  });
  const std::array<double, 3> middle = anchor_;
  for (size_t i = 1; i < candidates.size(); ++i) {
    for (size_t f = 0; f < 3; ++f) anchor_[f] = std::clamp(middle[f] + candidates[i][f], 0.0, arcs_[f].length);
    if (Passes(Shrunk(1.0))) return true;
  }
  anchor_ = middle;
  return false;
}

ArcCertifier::TrimSearch::Offsets ArcCertifier::TrimSearch::ShrinkUniformly() {
  // Sub-boxes of a proven box are proven, so passing is monotone in
  // lambda: bisection.
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < options_.shrink_steps; ++it) {
    const double mid = 0.5 * (lo + hi);
    (Passes(Shrunk(mid)) ? hi : lo) = mid;
  }
  return Shrunk(hi);
}

ArcCertifier::TrimSearch::Offsets ArcCertifier::TrimSearch::ExtendEnds(Offsets best) {
  // As far as the certificate allows (bisection, the other ends fixed),
  // once round: a second round could not get further, as every end it
  // revisits failed its bisection with the others no longer than they are
  // now. The shortest arc first: it is the grasp's shortest region, and the
  // checks after it are bounded by what the others leave room for.
  std::array<size_t, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return best[x][1] - best[x][0] < best[y][1] - best[y][0]; });
  for (const size_t f : order) {
    for (size_t side = 0; side < 2; ++side) {
      const double limit = side == 0 ? 0.0 : arcs_[f].length;
      double ok = best[f][side];
      double bad = limit;
      if (ok == limit) continue;
      Offsets trial = best;
      trial[f][side] = limit;
      if (Passes(trial)) {
        best = trial;
        continue;
      }
      for (int it = 0; it < options_.extend_steps; ++it) {
        const double mid = 0.5 * (ok + bad);
        trial[f][side] = mid;
        (Passes(trial) ? ok : bad) = mid;
      }
      best[f][side] = ok;
    }
  }
  return best;
}

ArcCertificate ArcCertifier::TrimSearch::Run() {
  Offsets full;
  for (size_t f = 0; f < 3; ++f) full[f] = {0.0, arcs_[f].length};
  Offsets best = full;
  if (!Passes(full)) {
    // 0. The anchor: the middles, or a triple of points beside them.
    if (!Passes(Shrunk(1.0)) && !AnchorBesideMiddles()) {
      out_.arcs = BoxOf(Shrunk(1.0));
      return out_;  // no triple of points at or beside the middles passes
    }
    best = ExtendEnds(ShrinkUniformly());  // 1. and 2.
  }
  out_.arcs = BoxOf(best);
  out_.certified = true;  // every box that best took passed a check
  return out_;
}

ArcCertificate ArcCertifier::Trim(const ArcBox& arcs, const ArcOptions& options, TrimMemory* memory) const {
  // The tables in the caller's memory when given (TrimSearch empties them first).
  TrimMemory own;
  TrimMemory& tables = memory ? *memory : own;
  if (!tables.tables_) tables.tables_ = std::make_unique<TrimMemory::Tables>();
  return TrimSearch(*this, arcs, options, *tables.tables_).Run();
}

ArcCertificate CertifyArcs(const Object& object, const GraspPredicate& predicate, const CyclicInterval& I,
                           const CyclicInterval& J, const CyclicInterval& K, const ArcOptions& options) {
  const int n = object.size();
  const ArcCertifier certifier(object, predicate);
  return certifier.Trim({SampleArc(I, n), SampleArc(J, n), SampleArc(K, n)}, options);
}

}  // namespace trigrasp
