#pragma once
/// @file margin.hpp
/// The sample-level predicate every planner certifies: force closure and,
/// for a margin Q > 0, a Ferrari-Canny quality of at least Q.
///
/// The quality of a grasp is the radius of the largest origin-centred ball
/// inside the convex hull of its six unit primitive wrenches
/// (grasp_quality.hpp, in ObjectWrenchFrame): a grasp of quality Q resists
/// every disturbance wrench of norm up to Q times the sum of the magnitudes
/// of the primitive contact forces. The ball is enclosed in the icosahedron
/// P_Q whose inscribed sphere has radius Q; the triple passes when every
/// vertex v of P_Q lies strictly inside the hull, i.e. when the wrenches
/// w - v positively span R^3 (the exact test of force_closure.hpp on
/// shifted wrenches). The hull is convex, so it then contains P_Q and hence
/// the ball: quality >= Q (sound). The converse holds with a factor: every
/// triple of quality >= Q / kIcosahedronInradius passes.

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object.hpp"

#include <vector>

namespace trigrasp {

/// Inradius of the icosahedron of circumradius 1: sqrt((5 + 2 sqrt 5) / 15).
inline constexpr double kIcosahedronInradius = 0.79465447229176612;

/// Force closure of three samples, and with min_quality > 0 the margin
/// above. Symmetric in its three arguments. Cheap to copy? No: holds one
/// FcEvaluator per icosahedron vertex (13 in all with a margin, 1 without).
class GraspPredicate {
 public:
  /// Throws InputError for bad mu or a min_quality that is not finite and
  /// >= 0.
  GraspPredicate(const Object& object, double mu, double min_quality = 0.0);
  /// Whether samples i, j, k (0-based) pass.
  bool operator()(int i, int j, int k) const;
  /// Whether every triple of I x J x K passes: CertifyBox against each
  /// evaluator in turn (exact; stops at the first that fails).
  BoxCertificate Certify(const CyclicInterval& I, const CyclicInterval& J, const CyclicInterval& K) const;
  int size() const { return n_; }
  /// The plain force-closure evaluator.
  const FcEvaluator& plain() const { return evaluators_.front(); }
  /// The vertices v of P_Q (empty without a margin): evaluator 1 + m tests
  /// the plain evaluator's wrenches shifted by -shifts()[m], in
  /// ObjectWrenchFrame coordinates. The plain evaluator's frame differs, so
  /// shifted() returns the evaluator whose wrenches the shift applies to.
  const std::vector<Eigen::Vector3d>& shifts() const { return shifts_; }
  /// The unshifted wrenches of the margin tests (ObjectWrenchFrame); only
  /// when shifts() is not empty.
  const FcEvaluator& framed() const { return framed_.front(); }
  double mu() const { return mu_; }
  double min_quality() const { return min_quality_; }

 private:
  int n_ = 0;
  double mu_ = 0.0;
  double min_quality_ = 0.0;
  std::vector<FcEvaluator> evaluators_;  // [0]: plain force closure; then one per vertex
  std::vector<FcEvaluator> framed_;      // the margin's unshifted wrenches (empty without a margin)
  std::vector<Eigen::Vector3d> shifts_;  // the vertices of P_Q
};

}  // namespace trigrasp
