#pragma once
// Objects shared by the planner tests.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace trigrasp::testing {

/// An L-shaped hexagon, 2 x 2 with the 1 x 1 square at (1, 1) cut out: its
/// reflex corner is sample 4 (1-based), (1, 1).
inline Object MakeLShape() { return MakeObject({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}); }

/// A star-shaped, strongly concave polygon with normals estimated from the points.
inline Object MakeWobblyStar(int n, std::uint64_t seed) {
  constexpr double kPi = std::numbers::pi;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0, 2 * kPi);
  const double p1 = phase(rng), p2 = phase(rng);
  return MakePolar(n, "star", [&](double t) { return 1.0 + 0.35 * std::cos(5 * t + p1) + 0.1 * std::cos(3 * t + p2); });
}

/// The object moved rigidly and scaled: every point p -> s R(a) p + d, normals turned by a.
inline Object Transformed(const Object& o, double a, double s, const Eigen::Vector2d& d) {
  const Eigen::Rotation2Dd rot(a);
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> theta;
  for (int i = 0; i < o.size(); ++i) {
    pts.emplace_back(s * (rot * o.points[static_cast<size_t>(i)]) + d);
    theta.push_back(o.theta[static_cast<size_t>(i)] + a);
  }
  return MakeObject(pts, theta, o.name);
}

/// The same boundary with indices shifted: new sample k is old sample k + shift.
inline Object Shifted(const Object& o, int shift) {
  const int n = o.size();
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> theta;
  for (int k = 0; k < n; ++k) {
    const int old = Wrap(k + shift, n);
    pts.push_back(o.points[static_cast<size_t>(old)]);
    theta.push_back(o.theta[static_cast<size_t>(old)]);
  }
  return MakeObject(pts, theta, o.name);
}

/// The same boundary traversed the other way: new sample k is old sample n-1-k.
inline Object Reversed(const Object& o) {
  const int n = o.size();
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> theta;
  for (int k = 0; k < n; ++k) {
    pts.push_back(o.points[static_cast<size_t>(n - 1 - k)]);
    theta.push_back(o.theta[static_cast<size_t>(n - 1 - k)]);
  }
  return MakeObject(pts, theta, o.name);
}

}  // namespace trigrasp::testing
