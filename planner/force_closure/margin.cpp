#include "trigrasp/planner/margin.hpp"

#include "trigrasp/planner/grasp_quality.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace trigrasp {
namespace {

// The 12 vertices of the icosahedron of circumradius 1: the cyclic
// permutations of (0, +-1, +-golden), normalised.
std::vector<Eigen::Vector3d> IcosahedronVertices() {
  const double g = std::numbers::phi;
  std::vector<Eigen::Vector3d> v;
  for (double a : {-1.0, 1.0}) {
    for (double b : {-g, g}) {
      v.emplace_back(0.0, a, b);
      v.emplace_back(a, b, 0.0);
      v.emplace_back(b, 0.0, a);
    }
  }
  for (auto& x : v) x.normalize();
  return v;
}

}  // namespace

GraspPredicate::GraspPredicate(const Object& object, double mu, double min_quality)
    : n_(object.size()), mu_(mu), min_quality_(min_quality) {
  const double phi = FrictionHalfAngle(mu);
  if (!std::isfinite(min_quality) || !(min_quality >= 0.0)) {
    std::ostringstream m;
    m << "minimum grasp quality must be finite and >= 0, got " << min_quality;
    throw InputError(m.str());
  }
  evaluators_.emplace_back(object, mu);
  if (min_quality == 0.0) return;
  const WrenchFrame frame = ObjectWrenchFrame(object);
  std::vector<std::array<Eigen::Vector3d, 2>> wrenches(static_cast<size_t>(n_));
  for (int i = 0; i < n_; ++i)
    wrenches[static_cast<size_t>(i)] = PrimitiveWrenches(SampleContact(object, i), phi, frame);
  const double radius = min_quality / kIcosahedronInradius;
  // Shifted wrenches are not primitive: the angular pre-test does not apply
  // to them (the plain evaluator [0] keeps it).
  const double no_gap_test = std::numeric_limits<double>::infinity();
  framed_.emplace_back(wrenches, object.theta, no_gap_test);
  for (const Eigen::Vector3d& u : IcosahedronVertices()) {
    shifts_.emplace_back(radius * u);
    std::vector<std::array<Eigen::Vector3d, 2>> shifted = wrenches;
    for (auto& w : shifted) {
      w[0] -= radius * u;
      w[1] -= radius * u;
    }
    evaluators_.emplace_back(shifted, object.theta, no_gap_test);
  }
}

bool GraspPredicate::operator()(int i, int j, int k) const {
  for (const FcEvaluator& e : evaluators_) {
    if (!e(i, j, k)) return false;
  }
  return true;
}

BoxCertificate GraspPredicate::Certify(const CyclicInterval& I, const CyclicInterval& J,
                                       const CyclicInterval& K) const {
  BoxCertificate total;
  for (const FcEvaluator& e : evaluators_) {
    const BoxCertificate c = CertifyBox(e, I, J, K);
    total.exact_tests += c.exact_tests;
    total.boxes += c.boxes;
    if (!c.all_force_closure) {
      total.certified_triples = 0;
      return total;
    }
    total.certified_triples = c.certified_triples;
  }
  total.all_force_closure = true;
  return total;
}

}  // namespace trigrasp
