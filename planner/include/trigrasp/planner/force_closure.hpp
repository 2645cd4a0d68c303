#pragma once
/// @file force_closure.hpp
/// Force closure of three frictional point contacts (Coulomb friction,
/// paper Section II-C), by two independent tests.

#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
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

/// mu (1 - @p fraction): the friction of a contact @p fraction more slippery
/// than mu, as the engines simulate a friction error and a planner plans
/// with a friction margin. Throws InputError naming @p what and the value
/// unless fraction is in [0, 1), and for bad mu.
double LoweredFriction(double mu, double fraction, const std::string& what);

/// Exact test: the six primitive wrenches (r_i, p_i x r_i), (l_i, p_i x l_i),
/// with r = angle theta - phi and l = theta + phi (eqs. 2-3), positively span
/// the wrench space R^3, i.e. the origin lies strictly inside their convex
/// hull. Coplanar (rank < 3) and boundary configurations are not force
/// closure. Invariant under rigid motion and uniform scaling of the contacts.
/// Throws InputError for bad mu.
bool IsForceClosure(const Triple& contacts, double mu);

/// The exact test as first written, kept as the oracle of the fast one: the
/// 15 planes through pairs of the six wrenches, each normalised, with a
/// relative tolerance. IsForceClosure must agree with it.
bool IsForceClosureReference(const Triple& contacts, double mu);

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
///
/// operator() is a filtered version of Reference() on the same wrenches:
/// (1) the three normal angles must leave no gap of pi + 2 phi or more (the
/// forces must positively span R^2), else it rejects; (2) the 15 planes are
/// judged from the 20 determinants det(w_x, w_y, w_z) of the six wrenches
/// (12 of them one dot product with a per-sample normal), unnormalised, the
/// planes of one contact first, exiting at the first plane with every wrench
/// on one side. Whenever a decision would rest on a determinant within
/// 1e-11 of zero (which includes every nearly parallel pair of wrenches) it
/// returns Reference(), so the two agree exactly.
class FcEvaluator {
 public:
  /// Throws InputError for bad mu.
  FcEvaluator(const Object& object, double mu);
  /// The same test on given wrenches: wrenches[i] = {w_r, w_l} of sample i,
  /// theta[i] its normal angle. The pre-test (1) rejects when the normal
  /// angles leave a gap above @p gap_limit: pi + 2 phi is right for the
  /// primitive wrenches of friction half-angle phi; +infinity disables it
  /// (for wrenches that are not primitive, such as shifted ones). Throws
  /// InputError when the sizes differ or a value is not finite.
  FcEvaluator(const std::vector<std::array<Eigen::Vector3d, 2>>& wrenches, const std::vector<double>& theta,
              double gap_limit);
  /// Whether samples i, j, k (0-based, any order) are force closure. Two
  /// equal indices are a two-contact grasp and still tested as such.
  bool operator()(int i, int j, int k) const;
  /// The unfiltered 15-plane test (PositivelySpanR3) on the same wrenches:
  /// the oracle of operator().
  bool Reference(int i, int j, int k) const;
  int size() const { return static_cast<int>(samples_.size()); }

  /// Per-sample data of the fast test (public so that batched callers can
  /// keep it in cache; read-only).
  struct Sample {
    std::array<double, 3> wr{};    ///< Wrench of the right primitive.
    std::array<double, 3> wl{};    ///< Wrench of the left primitive.
    std::array<double, 3> apex{};  ///< wr x wl: normal of the plane of both.
    double theta = 0.0;            ///< Normal angle, in (-pi, pi].
  };
  const Sample& sample(int i) const { return samples_[static_cast<size_t>(i)]; }

 private:
  std::vector<Sample> samples_;
  double gap_limit_ = 0.0;  // pi + 2 phi
};

/// A closed interval of reals [lo, hi].
struct RealInterval {
  double lo = 0.0;  ///< Lower end.
  double hi = 0.0;  ///< Upper end.
};

/// Coordinate intervals that enclose, over a set of samples of one
/// evaluator, the primitive wrenches w_r and w_l, their apex normal
/// w_r x w_l and their difference w_l - w_r: the bounds CertifyBox works
/// with, public for callers that keep the enclosures of many runs.
struct WrenchEnclosure {
  std::array<RealInterval, 3> wr{};    ///< Right primitive wrench.
  std::array<RealInterval, 3> wl{};    ///< Left primitive wrench.
  std::array<RealInterval, 3> apex{};  ///< w_r x w_l.
  std::array<RealInterval, 3> diff{};  ///< w_l - w_r.
};

/// The enclosure of one contact's primitive wrenches: degenerate intervals
/// for w_r and w_l, outward-rounded ones for their apex and difference.
WrenchEnclosure EnclosePoint(const Eigen::Vector3d& wr, const Eigen::Vector3d& wl);
/// The enclosure of one sample of an evaluator (EnclosePoint of its wrenches).
WrenchEnclosure EncloseSample(const FcEvaluator& fc, int i);
/// The smallest enclosure of the union of two.
WrenchEnclosure Hull(const WrenchEnclosure& a, const WrenchEnclosure& b);

/// The Hull of any range of a sequence of enclosures (the samples of an
/// evaluator, the pieces of an arc) in O(log n) Hulls, from a segment tree
/// of at most 4 n enclosures. Hull is exact (a minimum and a maximum per
/// bound), so every way of grouping a range gives the same bits.
class EnclosureTree {
 public:
  /// @throws InputError when @p pieces is empty.
  explicit EnclosureTree(std::vector<WrenchEnclosure> pieces);
  /// The pieces of @p fc's samples, in order.
  static EnclosureTree OfSamples(const FcEvaluator& fc);
  int size() const { return n_; }
  /// The Hull of pieces lo .. hi - 1, 0 <= lo < hi <= size().
  WrenchEnclosure Range(int lo, int hi) const;
  /// The Hull of pieces first .. first + count - 1 taken cyclically (mod
  /// size()), 0 <= first < size(), 1 <= count <= size().
  WrenchEnclosure Run(int first, int count) const;

 private:
  int n_ = 0;
  int leaves_ = 1;
  std::vector<WrenchEnclosure> tree_;
};

/// An enclosure of the shifted wrenches w - v of the same samples: w_r and
/// w_l move by -v exactly, and (w_r - v) x (w_l - v) = w_r x w_l + (w_l -
/// w_r) x v is bounded from the apex and difference intervals.
WrenchEnclosure ShiftEnclosure(const WrenchEnclosure& e, const Eigen::Vector3d& v);

/// What interval bounds say about every triple of a box.
enum class BoxVerdict {
  kAllPass,   ///< Every triple passes the evaluator's Reference() (hence operator()).
  kNonePass,  ///< No triple does.
  kUnsure,    ///< The bounds cannot tell.
};

/// The 15 planes of CertifyBox over the boxes of three enclosures.
BoxVerdict BoundTriple(const WrenchEnclosure& a, const WrenchEnclosure& b, const WrenchEnclosure& c);

/// What CertifyBox found.
struct BoxCertificate {
  bool all_force_closure = false;   ///< Every triple of I x J x K is force closure.
  long long certified_triples = 0;  ///< Triples proven (all of them when all_force_closure).
  long long exact_tests = 0;        ///< Single triples given to the exact test.
  long long boxes = 0;              ///< Sub-boxes bounded by interval arithmetic.
};

/// Whether fc(i, j, k) holds for every i in I, j in J, k in K (0-based runs
/// of the evaluator's samples), without testing every triple: the wrenches
/// of each run are enclosed in coordinate intervals, and the 20
/// determinants behind the 15 planes (see FcEvaluator) are bounded by
/// interval arithmetic. A box is proven when every plane has one
/// determinant surely above 1e-11 and one surely below -1e-11 (so every
/// triple in it passes Reference(), hence operator()), refuted when some
/// plane has all four on one side, and otherwise split in half along its
/// longest run; boxes of at most 8 triples go to operator(). Sound: it
/// returns all_force_closure exactly when every triple passes operator()
/// (the exhaustive check is its oracle in the tests). Costs about the
/// number of boxes times the run lengths; robust grasps take few boxes,
/// grasps at the edge of the force-closure space split down to the triples
/// near it. Empty runs give all_force_closure = false.
BoxCertificate CertifyBox(const FcEvaluator& fc, const CyclicInterval& I, const CyclicInterval& J,
                          const CyclicInterval& K);

/// The core of the exact test: whether six wrenches positively span R^3.
bool PositivelySpanR3(const std::array<Eigen::Vector3d, 6>& w);

}  // namespace trigrasp
