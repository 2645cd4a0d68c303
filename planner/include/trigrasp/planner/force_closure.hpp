#pragma once
/// @file force_closure.hpp
/// Force closure of three frictional point contacts (Coulomb friction,
/// paper Section II-C), by two independent tests.

#include "trigrasp/planner/object.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace trigrasp {

/// A frictional point contact: position and inward normal angle theta.
struct Contact {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< Contact point.
  double theta = 0.0;                           ///< Inward normal angle (rad).
};

using Triple = std::array<Contact, 3>;

/// Friction half-angle phi = atan(mu). Throws InputError unless mu is finite
/// and > 0.
double FrictionHalfAngle(double mu);

/// Exact test: the six primitive wrenches (r_i, p_i x r_i), (l_i, p_i x l_i),
/// with r = angle theta - phi and l = theta + phi (eqs. 2-3), positively span
/// the wrench space R^3, i.e. the origin lies strictly inside their convex
/// hull. Coplanar (rank < 3) and boundary configurations are not force
/// closure. Invariant under rigid motion and uniform scaling of the contacts.
/// Throws InputError for bad mu.
bool IsForceClosure(const Triple& contacts, double mu);

/// Proposition 1 of the paper, implemented on its own: (a) the primitive
/// vectors positively span R^2, and (b) some intersection of the supporting
/// lines of two primitive forces at two contacts lies inside the double-sided
/// friction cone of the third. Must agree with IsForceClosure.
bool IsForceClosureProp1(const Triple& contacts, double mu);

/// The smallest mu at which the triple is force closure (force closure is
/// monotone in mu), to a relative accuracy of 1e-12; +infinity when no
/// friction up to @p mu_max suffices.
double CriticalFriction(const Triple& contacts, double mu_max = 1e3);

/// The contact at sample i of an object.
inline Contact SampleContact(const Object& object, int i) {
  return Contact{object.points[static_cast<size_t>(i)], object.theta[static_cast<size_t>(i)]};
}

/// Exact test on three samples of an object (0-based indices).
bool IsForceClosure(const Object& object, double mu, int i, int j, int k);

/// The exact test on samples of one object, with the primitive wrenches of
/// every sample computed once (torques about the centroid of the samples,
/// divided by their largest distance from it). The fast path for
/// enumerations; agrees with IsForceClosure(Triple, mu).
class FcEvaluator {
 public:
  /// Throws InputError for bad mu.
  FcEvaluator(const Object& object, double mu);
  /// Whether samples i, j, k (0-based, any order) are force closure. Two
  /// equal indices are a two-contact grasp and still tested as such.
  bool operator()(int i, int j, int k) const;
  int size() const { return static_cast<int>(wrenches_.size()); }

 private:
  std::vector<std::array<Eigen::Vector3d, 2>> wrenches_;
};

/// The core of the exact test: whether six wrenches positively span R^3.
bool PositivelySpanR3(const std::array<Eigen::Vector3d, 6>& w);

}  // namespace trigrasp
