#pragma once
/// @file grasp_quality.hpp
/// The Ferrari-Canny quality of a three-contact frictional grasp: the radius
/// of the largest origin-centred ball inside the convex hull of the six
/// primitive wrenches (C. Ferrari, J. Canny, "Planning optimal grasps",
/// ICRA 1992, the "L1" measure with unit primitive forces), the best single
/// grasp of an object by that measure, and a seeded random force-closure
/// grasp. Baselines for the independent regions of the paper.

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/object.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>

namespace trigrasp {

/// How wrenches are made dimensionless: w = (R f, (p - origin) x f / length)
/// for a unit primitive force f at contact p, R the rotation that takes
/// axis to (1, 0). Invariant: length > 0, axis a unit vector.
struct WrenchFrame {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< Torque reference point.
  double length = 1.0;  ///< Divides torques (the radius of gyration, see ObjectWrenchFrame).
  /// The direction of the first force coordinate. The quality and force
  /// closure do not depend on it (R is an isometry of wrench space); the
  /// axis-aligned bounds of the certificates and the vertices of the
  /// margin's polytope do, so an object's frame turns with the object.
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
};

/// A world vector in the frame's axes: turned so that axis becomes (1, 0).
inline Eigen::Vector2d InFrameAxes(const WrenchFrame& frame, const Eigen::Vector2d& v) {
  const Eigen::Vector2d& x = frame.axis;
  return {x.dot(v), x.x() * v.y() - x.y() * v.x()};
}

/// The frame used for an object's grasps: torques about the centroid of the
/// sample polygon's area, divided by its radius of gyration
/// rho = sqrt(J / A) (J the polar second moment of area about the centroid,
/// A the area), the same rho as the disturbance directions of the sim;
/// forces along the polygon's principal axis of inertia (the major axis;
/// (1, 0) when the second moments are isotropic, as for a disc).
/// The quality is then invariant under rigid motion and uniform scaling,
/// and the wrenches of a rotated object are the same up to rounding, except
/// on nearly isotropic objects, whose axis is ill-conditioned.
WrenchFrame ObjectWrenchFrame(const Object& object);

/// The unit primitive wrenches {w_r, w_l} of a contact (eqs. 2-3: forces at
/// theta - phi and theta + phi) in @p frame.
std::array<Eigen::Vector3d, 2> PrimitiveWrenches(const Contact& contact, double phi, const WrenchFrame& frame);

/// Ferrari-Canny quality: the distance from the origin to the boundary of
/// the convex hull of the six primitive wrenches (eqs. 2-3 of the paper:
/// forces at theta -+ phi, unit length) in @p frame; 0 when the origin is not
/// strictly inside (not force closure, or the hull is flat). Exact: the hull
/// facets are found by brute force over the 20 triples of wrenches (a triple
/// spans a facet when the other three lie on one side of its plane).
/// Positive exactly when IsForceClosure is true (up to a 1e-12 relative
/// tolerance on boundary cases). Throws InputError for bad mu or a frame
/// length that is not finite and > 0.
double FerrariCannyQuality(const Triple& contacts, double mu, const WrenchFrame& frame);

/// The Ferrari-Canny L-infinity quality: the same ball for the wrenches of
/// contact forces each bounded on its own (every contact's primitive force
/// coefficients sum to at most 1, where FerrariCannyQuality bounds their sum
/// over all three contacts): the distance from the origin to the boundary of
/// the Minkowski sum of the three contacts' hulls conv{0, w_r, w_l}, i.e. the
/// hull of the 27 sums of one point of each; 0 when not force closure. It is
/// at least FerrariCannyQuality (that hull holds the six wrenches) and at
/// most three times it (the sum lies in three times that hull). Throws
/// InputError for bad mu or frame.
double FerrariCannyQualityLinf(const Triple& contacts, double mu, const WrenchFrame& frame);

/// The same for the six wrenches given directly (the primitive wrenches of
/// a grasp in some frame).
double LargestBallRadius(const std::array<Eigen::Vector3d, 6>& wrenches);

/// The same for the convex hull of @p n points @p w (exact, brute force over
/// every triple of points: O(n^4)); 0 when the origin is not strictly inside
/// or the hull is flat.
double LargestBallRadius(const Eigen::Vector3d* w, int n);

/// The signed quality: LargestBallRadius when the origin is strictly
/// inside the hull of the wrenches, else minus the distance from the origin
/// to the hull (0 on its boundary). It is min over unit u of the hull's
/// support value h(u), hence 1-Lipschitz: moving every wrench by at most e
/// changes it by at most e. Force closure exactly when positive.
double SignedQuality(const std::array<Eigen::Vector3d, 6>& wrenches);

/// A grasp at three samples of an object (0-based, distinct) and its quality.
struct SampleGrasp {
  std::array<int, 3> samples{};  ///< 0-based sample indices, increasing.
  double quality = 0.0;          ///< FerrariCannyQuality in ObjectWrenchFrame.
};

/// The best single grasp over all N choose 3 sample triples (exhaustive,
/// O(N^3) evaluations of 20 facets each; about a second for N = 223); the
/// first in lexicographic order wins ties. nullopt when no triple is force
/// closure. Throws InputError for bad mu.
std::optional<SampleGrasp> FindBestQualityGrasp(const Object& object, double mu);

/// A random force-closure grasp: triples of distinct samples drawn uniformly
/// with std::mt19937_64 seeded by @p seed until one is force closure
/// (IsForceClosure on the samples), at most @p max_draws draws; nullopt if
/// none was found. Throws InputError for bad mu or max_draws < 1.
std::optional<SampleGrasp> DrawRandomForceClosureGrasp(const Object& object, double mu, std::uint64_t seed,
                                                       int max_draws = 100000);

}  // namespace trigrasp
