#pragma once
/// @file planar.hpp
/// The small pieces of planar math every module uses: the 2D cross product,
/// the unit vector of an angle, angle and index wrapping, and the 53-bit
/// uniform draws that make random streams the same on every standard library.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace trigrasp {

/// z component of the cross product of two plane vectors: a.x b.y - a.y b.x
/// (positive when b is counter-clockwise of a).
inline double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The unit vector (cos angle, sin angle).
inline Eigen::Vector2d Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// Wraps an angle to (-pi, pi]; an angle already there comes back unchanged,
/// bit for bit.
double WrapAngle(double a);

/// Index i modulo n into [0, n).
inline int Wrap(int i, int n) { return ((i % n) + n) % n; }

/// Uniform double in [0, 1) from the top 53 bits of one 64-bit draw: the same
/// on every standard library, unlike std::uniform_real_distribution.
inline double UnitDraw(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// UnitDraw of the next value of a 64-bit generator (std::mt19937_64).
template <class Rng>
double Uniform01(Rng& rng) {
  return UnitDraw(rng());
}

/// Uniform index in [0, n) from one 53-bit draw (n >= 1): the same on every
/// standard library, unlike std::uniform_int_distribution.
template <class Rng>
int UniformIndex(Rng& rng, int n) {
  return std::min(n - 1, static_cast<int>(Uniform01(rng) * n));
}

}  // namespace trigrasp
