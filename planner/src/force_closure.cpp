#include "trigrasp/planner/force_closure.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace trigrasp {
namespace {

constexpr double kPi = std::numbers::pi;
// Relative tolerance below which a signed quantity counts as zero; grasps on
// the boundary of the force-closure space are reported as not force closure.
constexpr double kEps = 1e-12;

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

}  // namespace

bool PositivelySpanR3(const std::array<Eigen::Vector3d, 6>& w) {
  // The wrenches positively span R^3 iff no plane through the origin has them
  // all on one closed side. If one exists, one exists that contains two
  // independent wrenches (a facet of their cone, or the plane of a
  // rank-deficient set), so the 15 planes spanned by pairs suffice.
  bool any_plane = false;
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) {
      const Eigen::Vector3d v = w[static_cast<size_t>(a)].cross(w[static_cast<size_t>(b)]);
      const double vn = v.norm();
      if (vn <= kEps) continue;  // parallel pair spans no plane
      any_plane = true;
      bool pos = false, neg = false;
      for (int k = 0; k < 6; ++k) {
        const double d = v.dot(w[static_cast<size_t>(k)]) / vn;
        if (d > kEps) pos = true;
        else if (d < -kEps) neg = true;
      }
      if (!(pos && neg)) return false;
    }
  }
  return any_plane;
}


double FrictionHalfAngle(double mu) {
  if (!std::isfinite(mu) || !(mu > 0.0)) {
    std::ostringstream m;
    m << "friction coefficient mu must be finite and > 0, got " << mu;
    throw InputError(m.str());
  }
  return std::atan(mu);
}

bool IsForceClosure(const Triple& contacts, double mu) {
  const double phi = FrictionHalfAngle(mu);
  // Torques about the contacts' centroid, divided by their spread, keep the
  // three wrench coordinates of comparable size; positive spanning is
  // invariant under this invertible linear change of coordinates.
  const Eigen::Vector2d centre = (contacts[0].p + contacts[1].p + contacts[2].p) / 3.0;
  double spread = 0.0;
  for (const auto& c : contacts) spread = std::max(spread, (c.p - centre).norm());
  if (!(spread > 0.0)) return false;  // all three at one point
  std::array<Eigen::Vector3d, 6> w;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d r = (contacts[static_cast<size_t>(k)].p - centre) / spread;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector2d f = Direction(contacts[static_cast<size_t>(k)].theta + (s == 0 ? -phi : phi));
      w[static_cast<size_t>(2 * k + s)] = Eigen::Vector3d(f.x(), f.y(), Cross2(r, f));
    }
  }
  return PositivelySpanR3(w);
}

bool IsForceClosureProp1(const Triple& contacts, double mu) {
  const double phi = FrictionHalfAngle(mu);
  // (a) The six primitive directions positively span R^2 iff the largest
  // circular gap between their angles is below pi.
  std::array<double, 6> ang{};
  for (int k = 0; k < 3; ++k) {
    ang[static_cast<size_t>(2 * k)] = WrapAngle(contacts[static_cast<size_t>(k)].theta - phi);
    ang[static_cast<size_t>(2 * k + 1)] = WrapAngle(contacts[static_cast<size_t>(k)].theta + phi);
  }
  std::sort(ang.begin(), ang.end());
  double max_gap = ang[0] + 2 * kPi - ang[5];
  for (int k = 0; k + 1 < 6; ++k) max_gap = std::max(max_gap, ang[static_cast<size_t>(k + 1)] - ang[static_cast<size_t>(k)]);
  if (!(max_gap < kPi - kEps)) return false;

  // (b) Some intersection s of F_{i,c} and F_{j,c'} lies strictly inside the
  // double-sided friction cone at the third contact k.
  const double scale = std::max({(contacts[0].p - contacts[1].p).norm(), (contacts[1].p - contacts[2].p).norm(),
                                 (contacts[2].p - contacts[0].p).norm()});
  for (int k = 0; k < 3; ++k) {
    const Contact& ck = contacts[static_cast<size_t>(k)];
    const Contact& ci = contacts[static_cast<size_t>((k + 1) % 3)];
    const Contact& cj = contacts[static_cast<size_t>((k + 2) % 3)];
    const Eigen::Vector2d nk = Direction(ck.theta);
    for (int si = 0; si < 2; ++si) {
      const Eigen::Vector2d di = Direction(ci.theta + (si == 0 ? -phi : phi));
      for (int sj = 0; sj < 2; ++sj) {
        const Eigen::Vector2d dj = Direction(cj.theta + (sj == 0 ? -phi : phi));
        const double den = Cross2(di, dj);
        if (std::abs(den) <= kEps) continue;  // parallel lines never meet
        const double alpha = Cross2(cj.p - ci.p, dj) / den;
        const Eigen::Vector2d v = ci.p + alpha * di - ck.p;
        if (v.norm() <= kEps * std::max(scale, 1.0)) continue;  // s at the apex
        // Angle between v and the line of n_k below phi: |v x n| < mu |v . n|.
        if (!(std::abs(Cross2(nk, v)) < mu * std::abs(nk.dot(v)) * (1.0 - kEps))) continue;
        // The pushing force at k along the line through s is +-v, whichever
        // lies in its cone; with c_i and c_j it must positively span R^2 for
        // the three concurrent forces to balance.
        const Eigen::Vector2d dk = (nk.dot(v) > 0 ? v : Eigen::Vector2d(-v)).normalized();
        const double s1 = Cross2(di, dj), s2 = Cross2(dj, dk), s3 = Cross2(dk, di);
        if ((s1 > kEps && s2 > kEps && s3 > kEps) || (s1 < -kEps && s2 < -kEps && s3 < -kEps)) return true;
      }
    }
  }
  return false;
}

double CriticalFriction(const Triple& contacts, double mu_max) {
  if (!IsForceClosure(contacts, mu_max)) return std::numeric_limits<double>::infinity();
  // Force closure is monotone in mu (the cones only grow), so bisect in log mu.
  double lo = 1e-12, hi = mu_max;
  if (IsForceClosure(contacts, lo)) return lo;
  while (hi / lo > 1.0 + 1e-12) {
    const double mid = std::sqrt(lo * hi);
    if (IsForceClosure(contacts, mid)) hi = mid;
    else lo = mid;
  }
  return hi;
}

FcEvaluator::FcEvaluator(const Object& object, double mu) {
  const double phi = FrictionHalfAngle(mu);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& q : object.points) centre += q;
  centre /= static_cast<double>(object.size());
  double spread = 0.0;
  for (const auto& q : object.points) spread = std::max(spread, (q - centre).norm());
  wrenches_.resize(object.points.size());
  for (int i = 0; i < object.size(); ++i) {
    const Eigen::Vector2d r = (object.points[static_cast<size_t>(i)] - centre) / spread;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector2d f = Direction(object.theta[static_cast<size_t>(i)] + (s == 0 ? -phi : phi));
      wrenches_[static_cast<size_t>(i)][static_cast<size_t>(s)] = Eigen::Vector3d(f.x(), f.y(), Cross2(r, f));
    }
  }
}

bool FcEvaluator::operator()(int i, int j, int k) const {
  const auto& a = wrenches_[static_cast<size_t>(i)];
  const auto& b = wrenches_[static_cast<size_t>(j)];
  const auto& c = wrenches_[static_cast<size_t>(k)];
  return PositivelySpanR3({a[0], a[1], b[0], b[1], c[0], c[1]});
}

bool IsForceClosure(const Object& object, double mu, int i, int j, int k) {
  return IsForceClosure(Triple{SampleContact(object, i), SampleContact(object, j), SampleContact(object, k)}, mu);
}

}  // namespace trigrasp
