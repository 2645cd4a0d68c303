#pragma once
/// @file object.hpp
/// A sampled 2D object boundary B_d = {q_i} with inward normal angles theta_i
/// (paper, Section II-A), and its validation.

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/support/input_error.hpp"

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp {

/// Largest number of samples an object may have (MakeObject, the CSV reader
/// and import-silhouette refuse more): the planner's T_pn and the physics
/// geometry stay O(N log N) in it, and the reader's memory stays bounded.
inline constexpr int kMaxObjectPoints = 1000000;

/// A closed sampled boundary. Invariants (established by MakeObject): at least
/// 6 and at most kMaxObjectPoints points, all finite, no two consecutive points equal, the polygon through
/// the points does not cross itself, theta[i] is the inward normal angle at
/// points[i] in radians, in (-pi, pi]. Points keep the caller's order and may
/// run either way round; indices are 0-based in the API and 1-based in every
/// output.
struct Object {
  std::vector<Eigen::Vector2d> points;  ///< q_i, boundary order as given.
  std::vector<double> theta;            ///< Inward normal angle at q_i (rad).
  std::string name;                     ///< For messages and reports.
  bool counter_clockwise = true;        ///< Orientation of the point order.

  /// Number of samples N.
  int size() const { return static_cast<int>(points.size()); }
  /// Unit inward normal n_i = (cos theta_i, sin theta_i).
  Eigen::Vector2d normal(int i) const;
};

/// Builds and validates an object. Without @p theta the inward normals are
/// estimated: the normal at q_i is perpendicular to the chord q_{i+1} - q_{i-1}
/// (central difference), turned towards the interior as given by the signed
/// area. Throws InputError naming the problem: fewer than 6 or more than
/// kMaxObjectPoints points, a
/// non-finite coordinate or angle, a repeated consecutive point (index given
/// 1-based), a self-intersecting boundary (the two edges given), zero area,
/// or a theta count that does not match the points.
Object MakeObject(std::vector<Eigen::Vector2d> points, std::optional<std::vector<double>> theta = std::nullopt,
                  std::string name = "object");

/// Signed area of the closed polygon (positive when counter-clockwise).
double SignedArea(const std::vector<Eigen::Vector2d>& points);

/// Finds two non-adjacent edges of the closed polygon that cross, touch or
/// overlap (edge k runs from point k to point k + 1, 0-based; e1 < e2), in
/// O(N log N) time by a Shamos-Hoey sweep. False when the polygon is simple
/// (consecutive equal points are not looked for: MakeObject rejects them).
bool FindSelfIntersection(const std::vector<Eigen::Vector2d>& points, int& e1, int& e2);

/// The convex hull, counter-clockwise, without collinear points (Andrew's
/// monotone chain, O(N log N)). Fewer than 3 distinct points come back as
/// they are, sorted.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

/// The largest distance between two of the points: the convex hull and
/// rotating calipers, O(N log N). 0 for fewer than two distinct points.
double Diameter(const std::vector<Eigen::Vector2d>& points);

/// Total perimeter of the closed polygon.
double Perimeter(const std::vector<Eigen::Vector2d>& points);

}  // namespace trigrasp
