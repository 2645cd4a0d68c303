#include "trigrasp/sim/preload.hpp"

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/planar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace trigrasp::sim {
namespace {

struct Candidate {
  double score = -1e300;  // Margin when feasible, a negative violation otherwise.
  bool feasible = false;
  std::array<Eigen::Vector2d, 3> direction{};
  std::array<double, 3> magnitude{};  // Largest is 1.
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
};

Candidate Evaluate(const Triple& c, double phi, const Eigen::Vector2d& point) {
  Candidate out;
  out.point = point;
  std::array<double, 3> slack{};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d n = Direction(c[static_cast<size_t>(i)].theta);
    Eigen::Vector2d d = point - c[static_cast<size_t>(i)].p;
    const double len = d.norm();
    if (!(len > 1e-12)) return out;
    d /= len;
    if (d.dot(n) < 0) d = -d;
    out.direction[static_cast<size_t>(i)] = d;
    slack[static_cast<size_t>(i)] = std::sin(phi - std::acos(std::clamp(d.dot(n), -1.0, 1.0)));
  }
  const auto& d = out.direction;
  std::array<double, 3> a = {Cross(d[1], d[2]), Cross(d[2], d[0]), Cross(d[0], d[1])};
  const double amax = std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])});
  if (!(amax > 1e-15)) return out;
  const double sign = (a[0] + a[1] + a[2]) >= 0 ? 1.0 : -1.0;
  for (double& x : a) x = sign * x / amax;
  bool feasible = true;
  double score = 1e300;
  double violation = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double ai = a[static_cast<size_t>(i)];
    const double si = slack[static_cast<size_t>(i)];
    if (ai <= 0 || si <= 0) feasible = false;
    score = std::min(score, ai * si);
    violation = std::min({violation, ai, si});
  }
  out.magnitude = a;
  out.feasible = feasible;
  out.score = feasible ? score : violation - 1e-3;
  return out;
}

}  // namespace

Preload ComputePreload(const Triple& contacts, double mu, double grip_force) {
  const double phi = FrictionHalfAngle(mu);
  if (!(grip_force > 0) || !std::isfinite(grip_force)) {
    std::ostringstream m;
    m << "preload: grip force must be finite and > 0, got " << grip_force;
    throw InputError(m.str());
  }
  const Eigen::Vector2d centre = (contacts[0].p + contacts[1].p + contacts[2].p) / 3.0;
  double size = 0.0;
  for (const auto& k : contacts) size = std::max(size, (k.p - centre).norm());
  size = std::max(size, 1e-9);
  // The plane compactified onto the unit disc: |u| -> 1 is the line at infinity.
  auto to_plane = [&](const Eigen::Vector2d& u) {
    const double r = std::min(u.norm(), 1.0 - 1e-9);
    return Eigen::Vector2d(centre + size * u * (1.0 / (1.0 - r)));
  };
  auto evaluate_u = [&](const Eigen::Vector2d& u) { return Evaluate(contacts, phi, to_plane(u)); };

  Eigen::Vector2d best_u = Eigen::Vector2d::Zero();
  Candidate best = evaluate_u(best_u);
  constexpr int kRings = 16;
  constexpr int kSpokes = 48;
  for (int r = 1; r <= kRings; ++r) {
    const double radius = (r - 0.5) / kRings;
    for (int k = 0; k < kSpokes; ++k) {
      const double a = 2.0 * std::numbers::pi * (k + 0.5 * (r % 2)) / kSpokes;
      const Eigen::Vector2d u(radius * std::cos(a), radius * std::sin(a));
      const Candidate c = evaluate_u(u);
      if (c.score > best.score) {
        best = c;
        best_u = u;
      }
    }
  }
  // Pattern search in the compactified coordinates.
  double step = 0.5 / kRings;
  const std::array<Eigen::Vector2d, 8> moves = {Eigen::Vector2d(1, 0),  Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                                Eigen::Vector2d(0, -1), Eigen::Vector2d(1, 1),  Eigen::Vector2d(1, -1),
                                                Eigen::Vector2d(-1, 1), Eigen::Vector2d(-1, -1)};
  while (step > 1e-7) {
    bool improved = false;
    for (const auto& mv : moves) {
      Eigen::Vector2d u = best_u + step * mv;
      if (u.norm() >= 1.0) u *= (1.0 - 1e-9) / u.norm();
      const Candidate c = evaluate_u(u);
      if (c.score > best.score) {
        best = c;
        best_u = u;
        improved = true;
      }
    }
    if (!improved) step *= 0.5;
  }

  Preload pre;
  if (best.feasible) {
    pre.equilibrium = true;
    pre.direction = best.direction;
    for (int i = 0; i < 3; ++i)
      pre.magnitude[static_cast<size_t>(i)] = grip_force * best.magnitude[static_cast<size_t>(i)];
    pre.meeting_point = best.point;
    pre.min_margin = best.score;
  } else {
    for (int i = 0; i < 3; ++i) {
      const auto& k = contacts[static_cast<size_t>(i)];
      pre.direction[static_cast<size_t>(i)] = Direction(k.theta);
      pre.magnitude[static_cast<size_t>(i)] = grip_force;
    }
    pre.meeting_point = centre;
    pre.min_margin = 0.0;
  }
  return pre;
}

}  // namespace trigrasp::sim
