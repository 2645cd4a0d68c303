#include "trigrasp/planner/grasp_quality.hpp"

#include "trigrasp/planner/planar.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

namespace trigrasp {
namespace {

// Relative tolerance for "on the plane" and "at the origin"; wrenches have
// unit force parts, so absolute and relative scales agree.
constexpr double kEps = 1e-12;

void CheckFrame(const WrenchFrame& frame) {
  if (!std::isfinite(frame.length) || !(frame.length > 0.0) || !frame.origin.allFinite()) {
    std::ostringstream m;
    m << "wrench frame length must be finite and > 0 with a finite origin, got length " << frame.length;
    throw InputError(m.str());
  }
  if (!frame.axis.allFinite() || !(std::abs(frame.axis.squaredNorm() - 1.0) < 1e-12)) {
    std::ostringstream m;
    m << "wrench frame axis must be a unit vector, got (" << frame.axis.x() << ", " << frame.axis.y() << ")";
    throw InputError(m.str());
  }
}

}  // namespace

std::array<Eigen::Vector3d, 2> PrimitiveWrenches(const Contact& c, double phi, const WrenchFrame& frame) {
  std::array<Eigen::Vector3d, 2> w;
  const Eigen::Vector2d r = InFrameAxes(frame, c.p - frame.origin) / frame.length;
  for (int s = 0; s < 2; ++s) {
    const double a = c.theta + (s == 0 ? -phi : phi);
    const Eigen::Vector2d f = InFrameAxes(frame, Direction(a));
    w[static_cast<size_t>(s)] = Eigen::Vector3d(f.x(), f.y(), Cross(r, f));
  }
  return w;
}

WrenchFrame ObjectWrenchFrame(const Object& object) {
  // Area, centroid and polar moment of the polygon by the shoelace sums.
  const auto& p = object.points;
  const size_t n = p.size();
  double a2 = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& u = p[i];
    const Eigen::Vector2d& v = p[(i + 1) % n];
    const double cr = Cross(u, v);
    a2 += cr;
    c += cr * (u + v);
  }
  if (!(std::abs(a2) > 0.0)) throw InputError(object.name + ": zero area, no wrench frame");
  c /= 3.0 * a2;
  // Second moments about c: the polar one times 12, and times 12 (xx, yy)
  // and 24 (xy). j equals sxx + syy; it is summed on its own so that the
  // frame's length keeps the rounding it had before the axis was added.
  double j = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d u = p[i] - c;
    const Eigen::Vector2d v = p[(i + 1) % n] - c;
    const double cr = Cross(u, v);
    j += cr * (u.squaredNorm() + u.dot(v) + v.squaredNorm());
    sxx += cr * (u.x() * u.x() + u.x() * v.x() + v.x() * v.x());
    syy += cr * (u.y() * u.y() + u.y() * v.y() + v.y() * v.y());
    sxy += cr * (2.0 * u.x() * u.y() + u.x() * v.y() + v.x() * u.y() + 2.0 * v.x() * v.y());
  }
  const double area = 0.5 * a2;
  const double inertia = j / 12.0;
  // The major axis: angle 0.5 atan2(2 Ixy, Ixx - Iyy) with the moments of a
  // counter-clockwise polygon (a clockwise one negates them all).
  const double sign = a2 > 0.0 ? 1.0 : -1.0;
  const double angle = 0.5 * std::atan2(sign * sxy / 12.0, sign * (sxx - syy) / 12.0);
  return WrenchFrame{c, std::sqrt(inertia / area), Direction(angle)};
}

double LargestBallRadius(const Eigen::Vector3d* w, int n) {
  double best = std::numeric_limits<double>::infinity();
  bool any_facet = false;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      for (int c = b + 1; c < n; ++c) {
        Eigen::Vector3d nrm = (w[b] - w[a]).cross(w[c] - w[a]);
        const double len = nrm.norm();
        if (len <= kEps) continue;  // collinear triple spans no plane
        nrm /= len;
        bool above = false, below = false;
        for (int k = 0; k < n; ++k) {
          if (k == a || k == b || k == c) continue;
          const double d = nrm.dot(w[k] - w[a]);
          if (d > kEps) {
            above = true;
          } else if (d < -kEps) {
            below = true;
          }
          if (above && below) break;
        }
        if (above && below) continue;      // not a supporting plane
        if (!above && !below) return 0.0;  // every point coplanar: a flat hull
        const Eigen::Vector3d outward = above ? Eigen::Vector3d(-nrm) : nrm;
        const double offset = outward.dot(w[a]);
        if (offset <= kEps) return 0.0;  // origin on or beyond this facet
        any_facet = true;
        best = std::min(best, offset);
      }
    }
  }
  return any_facet ? best : 0.0;
}

double LargestBallRadius(const std::array<Eigen::Vector3d, 6>& w) { return LargestBallRadius(w.data(), 6); }

namespace {

// Squared distance from the origin to triangle abc (closest-point regions,
// C. Ericson, Real-Time Collision Detection, 5.1.5).
double SquaredDistanceToTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (a + (d1 / (d1 - d3)) * ab).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (a + (d2 / (d2 - d6)) * ac).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)).squaredNorm();
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return std::min({a.squaredNorm(), b.squaredNorm(), c.squaredNorm()});
  return (a + (vb / denom) * ab + (vc / denom) * ac).squaredNorm();
}

}  // namespace

double SignedQuality(const std::array<Eigen::Vector3d, 6>& w) {
  const double inside = LargestBallRadius(w);
  if (inside > 0.0) return inside;
  // Outside (or on the boundary): every point of the hull lies in some
  // triangle of three of the wrenches, so the nearest is on one of the 20.
  double best = std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < 6; ++a) {
    for (size_t b = a + 1; b < 6; ++b)
      for (size_t c = b + 1; c < 6; ++c) best = std::min(best, SquaredDistanceToTriangle(w[a], w[b], w[c]));
  }
  return -std::sqrt(best);
}

double FerrariCannyQuality(const Triple& contacts, double mu, const WrenchFrame& frame) {
  const double phi = FrictionHalfAngle(mu);
  CheckFrame(frame);
  std::array<Eigen::Vector3d, 6> w;
  for (size_t k = 0; k < 3; ++k) {
    const auto pw = PrimitiveWrenches(contacts[k], phi, frame);
    w[2 * k] = pw[0];
    w[2 * k + 1] = pw[1];
  }
  return LargestBallRadius(w);
}

double FerrariCannyQualityLinf(const Triple& contacts, double mu, const WrenchFrame& frame) {
  const double phi = FrictionHalfAngle(mu);
  CheckFrame(frame);
  // Each contact's wrench set conv{0, w_r, w_l}; their Minkowski sum is the
  // hull of the 27 sums of one point of each.
  std::array<std::array<Eigen::Vector3d, 3>, 3> own;
  for (size_t k = 0; k < 3; ++k) {
    const auto pw = PrimitiveWrenches(contacts[k], phi, frame);
    own[k] = {Eigen::Vector3d::Zero(), pw[0], pw[1]};
  }
  std::array<Eigen::Vector3d, 27> sums;
  for (size_t a = 0; a < 3; ++a)
    for (size_t b = 0; b < 3; ++b)
      for (size_t c = 0; c < 3; ++c) sums[9 * a + 3 * b + c] = own[0][a] + own[1][b] + own[2][c];
  return LargestBallRadius(sums.data(), static_cast<int>(sums.size()));
}

std::optional<SampleGrasp> FindBestQualityGrasp(const Object& object, double mu) {
  const double phi = FrictionHalfAngle(mu);
  const WrenchFrame frame = ObjectWrenchFrame(object);
  const int n = object.size();
  std::vector<std::array<Eigen::Vector3d, 2>> pw(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) pw[static_cast<size_t>(i)] = PrimitiveWrenches(SampleContact(object, i), phi, frame);
  std::optional<SampleGrasp> best;
  std::array<Eigen::Vector3d, 6> w;
  for (int i = 0; i < n; ++i) {
    w[0] = pw[static_cast<size_t>(i)][0];
    w[1] = pw[static_cast<size_t>(i)][1];
    for (int j = i + 1; j < n; ++j) {
      w[2] = pw[static_cast<size_t>(j)][0];
      w[3] = pw[static_cast<size_t>(j)][1];
      for (int k = j + 1; k < n; ++k) {
        w[4] = pw[static_cast<size_t>(k)][0];
        w[5] = pw[static_cast<size_t>(k)][1];
        const double q = LargestBallRadius(w);
        if (q > 0.0 && (!best || q > best->quality)) best = SampleGrasp{{i, j, k}, q};
      }
    }
  }
  return best;
}

std::optional<SampleGrasp> DrawRandomForceClosureGrasp(const Object& object, double mu, std::uint64_t seed,
                                                       int max_draws) {
  FrictionHalfAngle(mu);
  if (max_draws < 1) throw InputError("max_draws must be >= 1, got " + std::to_string(max_draws));
  const int n = object.size();
  const WrenchFrame frame = ObjectWrenchFrame(object);
  std::mt19937_64 rng(seed);
  for (int d = 0; d < max_draws; ++d) {
    std::array<int, 3> s{UniformIndex(rng, n), UniformIndex(rng, n), UniformIndex(rng, n)};
    if (s[0] == s[1] || s[1] == s[2] || s[0] == s[2]) continue;
    std::sort(s.begin(), s.end());
    if (!IsForceClosure(object, mu, s[0], s[1], s[2])) continue;
    const Triple t{SampleContact(object, s[0]), SampleContact(object, s[1]), SampleContact(object, s[2])};
    return SampleGrasp{s, FerrariCannyQuality(t, mu, frame)};
  }
  return std::nullopt;
}

}  // namespace trigrasp
