#include "trigrasp/planner/force_closure.hpp"

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/planner/rounding.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

namespace trigrasp {
namespace {

constexpr double kPi = std::numbers::pi;
// Relative tolerance below which a signed quantity counts as zero; grasps on
// the boundary of the force-closure space are reported as not force closure.
constexpr double kEps = 1e-12;

}  // namespace

// Interval arithmetic on RealInterval, at namespace scope so that the plane
// visitor template finds it by argument-dependent lookup. Outward rounded
// (rounding.hpp): each bound contains the exact result of its operation on
// the exact bounds, so an enclosure stays an enclosure.
inline RealInterval operator+(RealInterval a, RealInterval b) { return {RoundDown(a.lo + b.lo), RoundUp(a.hi + b.hi)}; }
inline RealInterval operator-(RealInterval a, RealInterval b) { return {RoundDown(a.lo - b.hi), RoundUp(a.hi - b.lo)}; }
inline RealInterval operator-(RealInterval a) { return {-a.hi, -a.lo}; }
inline RealInterval operator*(double s, RealInterval a) {
  return s >= 0 ? RealInterval{RoundDown(s * a.lo), RoundUp(s * a.hi)}
                : RealInterval{RoundDown(s * a.hi), RoundUp(s * a.lo)};
}
inline RealInterval operator*(RealInterval a, RealInterval b) {
  const double p0 = a.lo * b.lo, p1 = a.lo * b.hi, p2 = a.hi * b.lo, p3 = a.hi * b.hi;
  return {RoundDown(std::min(std::min(p0, p1), std::min(p2, p3))),
          RoundUp(std::max(std::max(p0, p1), std::max(p2, p3)))};
}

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
        if (d > kEps) {
          pos = true;
        } else if (d < -kEps) {
          neg = true;
        }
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

namespace {

using Sample = FcEvaluator::Sample;

// Signed distances within this of zero are not trusted by the fast test: the
// reference classifies d / |v| against 1e-12 with |v| <= 2 (wrench
// coordinates are at most sqrt(2) in size), so beyond 1e-11 both agree.
constexpr double kFastTol = 1e-11;
// Angular margin of the force-span pre-test.
constexpr double kGapMargin = 1e-9;

enum class Fast { kNo, kYes, kUnsure };

inline double Dot3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline std::array<double, 3> Cross3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The verdict of one plane from the signed volumes det(w_x, w_y, w_z) of its
// two wrenches x, y with the four others z (a global sign flip does not
// matter): wrenches on both sides (kYes: this plane does not separate), all
// clearly on one side (kNo), or some too close to the plane to tell.
inline Fast PlaneVerdict(double d0, double d1, double d2, double d3) {
  const double lo = std::min(std::min(d0, d1), std::min(d2, d3));
  const double hi = std::max(std::max(d0, d1), std::max(d2, d3));
  if (hi > kFastTol && lo < -kFastTol) return Fast::kYes;
  if (hi < -kFastTol || lo > kFastTol) return Fast::kNo;
  return Fast::kUnsure;
}

// Accumulates plane verdicts: false once some plane separates.
struct Verdicts {
  bool unsure = false;
  bool Add(Fast f) {
    unsure |= f == Fast::kUnsure;
    return f != Fast::kNo;
  }
};

// The 12 planes through one wrench of each of two contacts, each given to
// judge as the four determinants D(x, y, z) of its wrenches x, y with the
// others z, in terms of A[z] = D(0, 1, z), B[z] = D(2, 3, z), C[z] =
// D(4, 5, z) and T[s][t][u] = D(s, 2 + t, 4 + u) (wrenches 0..5: r, l of
// contacts a, b, c). The factors are the signs of the permutations that
// bring each determinant to its stored order, up to one sign per plane.
// Stops, returning false, when judge does.
template <class V, class Judge>
bool VisitPairPlanes(const std::array<V, 6>& A, const std::array<V, 6>& B, const std::array<V, 6>& C,
                     const V (&T)[2][2][2], Judge&& judge) {
  for (int s = 0; s < 2; ++s) {
    const double ss = s == 0 ? -1.0 : 1.0;
    for (int t = 0; t < 2; ++t) {
      const double st = t == 0 ? 1.0 : -1.0;
      // Plane (s, 2 + t): D(s, t, s'), D(s, t, t'), D(s, t, 4), D(s, t, 5).
      if (!judge(ss * A[static_cast<size_t>(2 + t)], st * B[static_cast<size_t>(s)], T[s][t][0], T[s][t][1]))
        return false;
    }
    for (int u = 0; u < 2; ++u) {
      const double su = u == 0 ? 1.0 : -1.0;
      // Plane (s, 4 + u): D(s, u, s'), D(s, u, 2), D(s, u, 3), D(s, u, u').
      if (!judge(ss * A[static_cast<size_t>(4 + u)], -T[s][0][u], -T[s][1][u], su * C[static_cast<size_t>(s)]))
        return false;
    }
  }
  for (int t = 0; t < 2; ++t) {
    const double st = t == 0 ? -1.0 : 1.0;
    for (int u = 0; u < 2; ++u) {
      const double su = u == 0 ? 1.0 : -1.0;
      // Plane (2 + t, 4 + u): D(t, u, 0), D(t, u, 1), D(t, u, t'), D(t, u, u').
      if (!judge(T[0][t][u], T[1][t][u], st * B[static_cast<size_t>(4 + u)], su * C[static_cast<size_t>(2 + t)]))
        return false;
    }
  }
  return true;
}

// The filtered exact test (see FcEvaluator). The 15 planes through pairs of
// the six wrenches w_0..w_5 (r, l of a, b, c) need only the C(6, 3) = 20
// determinants D(x, y, z) = (w_x x w_y) . w_z: the 12 with two wrenches of
// one contact are its precomputed apex normal dotted with another wrench,
// the other 8 are D(s, t, u) with one wrench of each contact. Order: the
// angular force-span test, the three planes of one contact, the 12 others.
Fast FastForceClosure(const Sample& a, const Sample& b, const Sample& c, double gap_limit) {
  double t0 = a.theta, t1 = b.theta, t2 = c.theta;
  if (t0 > t1) std::swap(t0, t1);
  if (t1 > t2) std::swap(t1, t2);
  if (t0 > t1) std::swap(t0, t1);
  const double gap = std::max({t1 - t0, t2 - t1, 2 * kPi - (t2 - t0)});
  if (gap > gap_limit + kGapMargin) return Fast::kNo;

  const std::array<double, 3>* w[6] = {&a.wr, &a.wl, &b.wr, &b.wl, &c.wr, &c.wl};
  Verdicts v;
  // A[z] = D(0, 1, z), B[z] = D(2, 3, z), C[z] = D(4, 5, z).
  std::array<double, 6> A{}, B{}, C{};
  for (int z = 2; z < 6; ++z) A[static_cast<size_t>(z)] = Dot3(a.apex, *w[z]);
  if (!v.Add(PlaneVerdict(A[2], A[3], A[4], A[5]))) return Fast::kNo;
  for (int z : {0, 1, 4, 5}) B[static_cast<size_t>(z)] = Dot3(b.apex, *w[z]);
  if (!v.Add(PlaneVerdict(B[0], B[1], B[4], B[5]))) return Fast::kNo;
  for (int z = 0; z < 4; ++z) C[static_cast<size_t>(z)] = Dot3(c.apex, *w[z]);
  if (!v.Add(PlaneVerdict(C[0], C[1], C[2], C[3]))) return Fast::kNo;

  // T[s][t][u] = D(s, 2 + t, 4 + u).
  double T[2][2][2];
  for (int s = 0; s < 2; ++s) {
    for (int t = 0; t < 2; ++t) {
      const std::array<double, 3> x = Cross3(*w[s], *w[2 + t]);
      T[s][t][0] = Dot3(x, c.wr);
      T[s][t][1] = Dot3(x, c.wl);
    }
  }
  if (!VisitPairPlanes(A, B, C, T,
                       [&](double d0, double d1, double d2, double d3) { return v.Add(PlaneVerdict(d0, d1, d2, d3)); }))
    return Fast::kNo;
  return v.unsure ? Fast::kUnsure : Fast::kYes;
}

// Wrenches of the contacts about their centroid, divided by their spread.
// False when all three are at one point.
bool TripleWrenches(const Triple& contacts, double phi, std::array<Eigen::Vector3d, 6>& w) {
  // Torques about the contacts' centroid, divided by their spread, keep the
  // three wrench coordinates of comparable size; positive spanning is
  // invariant under this invertible linear change of coordinates.
  const Eigen::Vector2d centre = (contacts[0].p + contacts[1].p + contacts[2].p) / 3.0;
  double spread = 0.0;
  for (const auto& c : contacts) spread = std::max(spread, (c.p - centre).norm());
  if (!(spread > 0.0)) return false;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d r = (contacts[static_cast<size_t>(k)].p - centre) / spread;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector2d f = Direction(contacts[static_cast<size_t>(k)].theta + (s == 0 ? -phi : phi));
      w[static_cast<size_t>(2 * k + s)] = Eigen::Vector3d(f.x(), f.y(), Cross(r, f));
    }
  }
  return true;
}

Sample MakeSample(const Eigen::Vector3d& wr, const Eigen::Vector3d& wl, double theta) {
  Sample s;
  s.wr = {wr.x(), wr.y(), wr.z()};
  s.wl = {wl.x(), wl.y(), wl.z()};
  s.apex = Cross3(s.wr, s.wl);
  s.theta = WrapAngle(theta);
  return s;
}

}  // namespace

bool IsForceClosure(const Triple& contacts, double mu) {
  const double phi = FrictionHalfAngle(mu);
  std::array<Eigen::Vector3d, 6> w;
  if (!TripleWrenches(contacts, phi, w)) return false;  // all three at one point
  const Sample a = MakeSample(w[0], w[1], contacts[0].theta);
  const Sample b = MakeSample(w[2], w[3], contacts[1].theta);
  const Sample c = MakeSample(w[4], w[5], contacts[2].theta);
  const Fast f = FastForceClosure(a, b, c, kPi + 2 * phi);
  if (f == Fast::kUnsure) return PositivelySpanR3(w);
  return f == Fast::kYes;
}

bool IsForceClosureReference(const Triple& contacts, double mu) {
  const double phi = FrictionHalfAngle(mu);
  std::array<Eigen::Vector3d, 6> w;
  if (!TripleWrenches(contacts, phi, w)) return false;  // all three at one point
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
  for (int k = 0; k + 1 < 6; ++k)
    max_gap = std::max(max_gap, ang[static_cast<size_t>(k + 1)] - ang[static_cast<size_t>(k)]);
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
        const double den = Cross(di, dj);
        if (std::abs(den) <= kEps) continue;  // parallel lines never meet
        const double alpha = Cross(cj.p - ci.p, dj) / den;
        const Eigen::Vector2d v = ci.p + alpha * di - ck.p;
        if (v.norm() <= kEps * std::max(scale, 1.0)) continue;  // s at the apex
        // Angle between v and the line of n_k below phi: |v x n| < mu |v . n|.
        if (!(std::abs(Cross(nk, v)) < mu * std::abs(nk.dot(v)) * (1.0 - kEps))) continue;
        // The pushing force at k along the line through s is +-v, whichever
        // lies in its cone; with c_i and c_j it must positively span R^2 for
        // the three concurrent forces to balance.
        const Eigen::Vector2d dk = (nk.dot(v) > 0 ? v : Eigen::Vector2d(-v)).normalized();
        const double s1 = Cross(di, dj), s2 = Cross(dj, dk), s3 = Cross(dk, di);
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
    if (IsForceClosure(contacts, mid)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

FcEvaluator::FcEvaluator(const Object& object, double mu) {
  const double phi = FrictionHalfAngle(mu);
  gap_limit_ = kPi + 2 * phi;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& q : object.points) centre += q;
  centre /= static_cast<double>(object.size());
  double spread = 0.0;
  for (const auto& q : object.points) spread = std::max(spread, (q - centre).norm());
  samples_.resize(object.points.size());
  for (int i = 0; i < object.size(); ++i) {
    const Eigen::Vector2d r = (object.points[static_cast<size_t>(i)] - centre) / spread;
    std::array<Eigen::Vector3d, 2> w;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector2d f = Direction(object.theta[static_cast<size_t>(i)] + (s == 0 ? -phi : phi));
      w[static_cast<size_t>(s)] = Eigen::Vector3d(f.x(), f.y(), Cross(r, f));
    }
    samples_[static_cast<size_t>(i)] = MakeSample(w[0], w[1], object.theta[static_cast<size_t>(i)]);
  }
}

FcEvaluator::FcEvaluator(const std::vector<std::array<Eigen::Vector3d, 2>>& wrenches, const std::vector<double>& theta,
                         double gap_limit)
    : gap_limit_(gap_limit) {
  if (wrenches.size() != theta.size()) {
    throw InputError("FcEvaluator: " + std::to_string(wrenches.size()) + " wrench pairs but " +
                     std::to_string(theta.size()) + " normal angles");
  }
  samples_.resize(wrenches.size());
  for (size_t i = 0; i < wrenches.size(); ++i) {
    if (!wrenches[i][0].allFinite() || !wrenches[i][1].allFinite() || !std::isfinite(theta[i])) {
      throw InputError("FcEvaluator: sample " + std::to_string(i + 1) + " has a non-finite wrench or angle");
    }
    samples_[i] = MakeSample(wrenches[i][0], wrenches[i][1], theta[i]);
  }
}

bool FcEvaluator::operator()(int i, int j, int k) const {
  const Sample& a = samples_[static_cast<size_t>(i)];
  const Sample& b = samples_[static_cast<size_t>(j)];
  const Sample& c = samples_[static_cast<size_t>(k)];
  const Fast f = FastForceClosure(a, b, c, gap_limit_);
  if (f == Fast::kUnsure) return Reference(i, j, k);
  return f == Fast::kYes;
}

bool FcEvaluator::Reference(int i, int j, int k) const {
  auto v = [](const std::array<double, 3>& x) { return Eigen::Vector3d(x[0], x[1], x[2]); };
  const Sample& a = samples_[static_cast<size_t>(i)];
  const Sample& b = samples_[static_cast<size_t>(j)];
  const Sample& c = samples_[static_cast<size_t>(k)];
  return PositivelySpanR3({v(a.wr), v(a.wl), v(b.wr), v(b.wl), v(c.wr), v(c.wl)});
}

namespace {

using Iv = RealInterval;
using Iv3 = std::array<Iv, 3>;
inline Iv3 Cross(const Iv3& a, const Iv3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
using RunBox = WrenchEnclosure;

RunBox BoxOfRun(const FcEvaluator& fc, const CyclicInterval& run) {
  const int n = fc.size();
  RunBox b = EncloseSample(fc, run.first);
  for (int x = 1; x < run.count; ++x) b = Hull(b, EncloseSample(fc, run.at(x, n)));
  return b;
}

}  // namespace

WrenchEnclosure EnclosePoint(const Eigen::Vector3d& wr, const Eigen::Vector3d& wl) {
  WrenchEnclosure e;
  for (size_t c = 0; c < 3; ++c) {
    const auto x = static_cast<Eigen::Index>(c);
    e.wr[c] = {wr[x], wr[x]};
    e.wl[c] = {wl[x], wl[x]};
  }
  // Outward-rounded, so that the apex and difference intervals contain the
  // exact cross product and difference of the two wrenches.
  e.apex = Cross(e.wr, e.wl);
  for (size_t c = 0; c < 3; ++c) e.diff[c] = e.wl[c] - e.wr[c];
  return e;
}

WrenchEnclosure EncloseSample(const FcEvaluator& fc, int i) {
  const FcEvaluator::Sample& s = fc.sample(i);
  return EnclosePoint({s.wr[0], s.wr[1], s.wr[2]}, {s.wl[0], s.wl[1], s.wl[2]});
}

WrenchEnclosure Hull(const WrenchEnclosure& a, const WrenchEnclosure& b) {
  auto join = [](const Iv3& x, const Iv3& y) {
    Iv3 z;
    for (size_t c = 0; c < 3; ++c) z[c] = {std::min(x[c].lo, y[c].lo), std::max(x[c].hi, y[c].hi)};
    return z;
  };
  return {join(a.wr, b.wr), join(a.wl, b.wl), join(a.apex, b.apex), join(a.diff, b.diff)};
}

EnclosureTree::EnclosureTree(std::vector<WrenchEnclosure> pieces) : n_(static_cast<int>(pieces.size())) {
  if (pieces.empty()) throw InputError("an enclosure tree needs at least one piece");
  while (leaves_ < n_) leaves_ *= 2;
  tree_.resize(2 * static_cast<size_t>(leaves_));
  // Leaves past the last piece repeat it; no range reaches them.
  for (int i = 0; i < leaves_; ++i) {
    tree_[static_cast<size_t>(leaves_ + i)] = pieces[static_cast<size_t>(std::min(i, n_ - 1))];
  }
  for (int v = leaves_ - 1; v >= 1; --v) {
    tree_[static_cast<size_t>(v)] = Hull(tree_[2 * static_cast<size_t>(v)], tree_[2 * static_cast<size_t>(v) + 1]);
  }
}

EnclosureTree EnclosureTree::OfSamples(const FcEvaluator& fc) {
  std::vector<WrenchEnclosure> pieces(static_cast<size_t>(fc.size()));
  for (int i = 0; i < fc.size(); ++i) pieces[static_cast<size_t>(i)] = EncloseSample(fc, i);
  return EnclosureTree(std::move(pieces));
}

WrenchEnclosure EnclosureTree::Range(int lo, int hi) const {
  std::optional<WrenchEnclosure> acc;
  auto add = [&](int v) { acc = acc ? Hull(*acc, tree_[static_cast<size_t>(v)]) : tree_[static_cast<size_t>(v)]; };
  for (lo += leaves_, hi += leaves_; lo < hi; lo /= 2, hi /= 2) {
    if (lo & 1) add(lo++);
    if (hi & 1) add(--hi);
  }
  return *acc;
}

WrenchEnclosure EnclosureTree::Run(int first, int count) const {
  const int end = first + count;
  if (end <= n_) return Range(first, end);
  return Hull(Range(first, n_), Range(0, end - n_));
}

WrenchEnclosure ShiftEnclosure(const WrenchEnclosure& e, const Eigen::Vector3d& v) {
  WrenchEnclosure s = e;
  const Iv3 vi = {Iv{v.x(), v.x()}, Iv{v.y(), v.y()}, Iv{v.z(), v.z()}};
  for (size_t c = 0; c < 3; ++c) {
    s.wr[c] = e.wr[c] - vi[c];
    s.wl[c] = e.wl[c] - vi[c];
  }
  const Iv3 dxv = Cross(e.diff, vi);
  for (size_t c = 0; c < 3; ++c) s.apex[c] = e.apex[c] + dxv[c];
  return s;
}

namespace {

// Functions compiled for AVX2 and the baseline, one chosen at load time (an
// ifunc). Not under ThreadSanitizer, whose runtime is not up yet when the
// loader runs the resolver (the program crashes), nor off x86-64.
#if defined(__x86_64__) && !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if !__has_feature(thread_sanitizer)
#define TRIGRASP_LANE_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#else
#define TRIGRASP_LANE_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef TRIGRASP_LANE_CLONES
#define TRIGRASP_LANE_CLONES
#endif

// Interval products x[i] * y[i] of N pairs at once, stored as separate
// arrays of lower and upper ends so that the compiler runs the lanes in
// vector registers. Each product is the one of operator* above, operation
// for operation (the same four products, min, max and outward rounding), so
// the bounds are the same bits.
template <int N>
struct IvLanes {
  double lo[N];
  double hi[N];
  void Set(int i, const Iv& v) {
    lo[i] = v.lo;
    hi[i] = v.hi;
  }
  Iv Get(int i) const { return {lo[i], hi[i]}; }
};

template <int N>
inline void MulLanes(const IvLanes<N>& x, const IvLanes<N>& y, IvLanes<N>& out) {
  for (int i = 0; i < N; ++i) {
    const double p0 = x.lo[i] * y.lo[i], p1 = x.lo[i] * y.hi[i], p2 = x.hi[i] * y.lo[i], p3 = x.hi[i] * y.hi[i];
    out.lo[i] = RoundDown(std::min(std::min(p0, p1), std::min(p2, p3)));
    out.hi[i] = RoundUp(std::max(std::max(p0, p1), std::max(p2, p3)));
  }
}

// Dot products of three-term lanes: lane d of the result is (p[d] + p[D + d])
// + p[2 D + d], each sum rounded outward like operator+.
template <int D>
inline void SumLanes(const IvLanes<3 * D>& p, IvLanes<D>& out) {
  for (int d = 0; d < D; ++d) {
    const double lo = RoundDown(p.lo[d] + p.lo[D + d]), hi = RoundUp(p.hi[d] + p.hi[D + d]);
    out.lo[d] = RoundDown(lo + p.lo[2 * D + d]);
    out.hi[d] = RoundUp(hi + p.hi[2 * D + d]);
  }
}

// The 15 planes over a box: kYes when every plane surely has wrenches on
// both sides, kNo when some plane surely has all on one side, else kUnsure.
// The 20 determinants are bounded as in the formulas of VisitPairPlanes
// (A, B, C: a contact's apex dotted with the other four wrenches; T: the 4
// cross products of one wrench of a and one of b, dotted with c's two), the
// interval products of each stage computed together in lanes. Compiled
// twice, for AVX2 (four lanes a register) and for the baseline (two), and
// chosen at load time; the two run the same IEEE operations (no fused
// multiply-add: -ffp-contract=off), so they give the same bits (see
// TRIGRASP_LANE_CLONES).
TRIGRASP_LANE_CLONES Fast BoundBox(const RunBox& a, const RunBox& b, const RunBox& c) {
  const Iv3* w[6] = {&a.wr, &a.wl, &b.wr, &b.wl, &c.wr, &c.wl};
  bool unsure = false, refuted = false;
  auto judge = [&](Iv d0, Iv d1, Iv d2, Iv d3) {
    const Iv d[4] = {d0, d1, d2, d3};
    bool pos = false, neg = false, all_pos = true, all_neg = true;
    for (const Iv& x : d) {
      pos |= x.lo > kFastTol;
      neg |= x.hi < -kFastTol;
      all_pos &= x.lo > kFastTol;
      all_neg &= x.hi < -kFastTol;
    }
    if (all_pos || all_neg) {
      refuted = true;
      return false;
    }
    unsure |= !(pos && neg);
    return true;
  };
  // The 12 apex determinants: lane 4 q + z' for contact q's apex and the
  // z'-th of the four wrenches of the other contacts; term k in lane block k.
  constexpr int kApexOthers[3][4] = {{2, 3, 4, 5}, {0, 1, 4, 5}, {0, 1, 2, 3}};
  const Iv3* apex[3] = {&a.apex, &b.apex, &c.apex};
  IvLanes<36> x, y, p;
  for (int q = 0; q < 3; ++q) {
    for (int z = 0; z < 4; ++z) {
      const int d = 4 * q + z;
      for (int k = 0; k < 3; ++k) {
        x.Set(12 * k + d, (*apex[q])[static_cast<size_t>(k)]);
        y.Set(12 * k + d, (*w[kApexOthers[q][z]])[static_cast<size_t>(k)]);
      }
    }
  }
  MulLanes(x, y, p);
  IvLanes<12> dots;
  SumLanes<12>(p, dots);
  std::array<Iv, 6> A{}, B{}, C{};
  for (int z = 0; z < 4; ++z) {
    A[static_cast<size_t>(kApexOthers[0][z])] = dots.Get(z);
    B[static_cast<size_t>(kApexOthers[1][z])] = dots.Get(4 + z);
    C[static_cast<size_t>(kApexOthers[2][z])] = dots.Get(8 + z);
  }
  if (!judge(A[2], A[3], A[4], A[5]) || !judge(B[0], B[1], B[4], B[5]) || !judge(C[0], C[1], C[2], C[3]))
    return Fast::kNo;
  // Cross(w_s, w_{2+t}) component m = u[m1] v[m2] - u[m2] v[m1]: lane
  // 3 (2 s + t) + m holds the first product, lane 12 + that the second.
  constexpr int kNext[3][2] = {{1, 2}, {2, 0}, {0, 1}};
  IvLanes<24> cx, cy, cp;
  for (int s = 0; s < 2; ++s) {
    for (int t = 0; t < 2; ++t) {
      const Iv3& u = *w[s];
      const Iv3& v = *w[2 + t];
      for (int m = 0; m < 3; ++m) {
        const int lane = 3 * (2 * s + t) + m;
        const auto m1 = static_cast<size_t>(kNext[m][0]), m2 = static_cast<size_t>(kNext[m][1]);
        cx.Set(lane, u[m1]);
        cy.Set(lane, v[m2]);
        cx.Set(12 + lane, u[m2]);
        cy.Set(12 + lane, v[m1]);
      }
    }
  }
  MulLanes(cx, cy, cp);
  // T[s][t][u] = Dot(cross, c.w_u): lane 2 (2 s + t) + u, term k in lane block k.
  IvLanes<24> tx, ty, tp;
  for (int st = 0; st < 4; ++st) {
    for (int m = 0; m < 3; ++m) {
      const int lane = 3 * st + m;
      const Iv cross = {RoundDown(cp.lo[lane] - cp.hi[12 + lane]), RoundUp(cp.hi[lane] - cp.lo[12 + lane])};
      for (int u = 0; u < 2; ++u) {
        tx.Set(8 * m + 2 * st + u, cross);
        ty.Set(8 * m + 2 * st + u, (*w[4 + u])[static_cast<size_t>(m)]);
      }
    }
  }
  MulLanes(tx, ty, tp);
  IvLanes<8> tdots;
  SumLanes<8>(tp, tdots);
  Iv T[2][2][2];
  for (int s = 0; s < 2; ++s) {
    for (int t = 0; t < 2; ++t)
      for (int u = 0; u < 2; ++u) T[s][t][u] = tdots.Get(2 * (2 * s + t) + u);
  }
  VisitPairPlanes(A, B, C, T, judge);
  if (refuted) return Fast::kNo;
  return unsure ? Fast::kUnsure : Fast::kYes;
}

CyclicInterval Half(const CyclicInterval& run, int part, int n) {
  const int first_count = run.count / 2;
  if (part == 0) return {run.first, first_count};
  return {(run.first + first_count) % n, run.count - first_count};
}

// Depth first over sub-boxes; false at the first box with a failing triple.
bool CertifyBoxRec(const FcEvaluator& fc, const CyclicInterval& I, const CyclicInterval& J, const CyclicInterval& K,
                   BoxCertificate& out) {
  const int n = fc.size();
  const long long volume = static_cast<long long>(I.count) * J.count * K.count;
  if (volume <= 8) {
    for (int a = 0; a < I.count; ++a) {
      for (int b = 0; b < J.count; ++b) {
        for (int c = 0; c < K.count; ++c) {
          ++out.exact_tests;
          if (!fc(I.at(a, n), J.at(b, n), K.at(c, n))) return false;
          ++out.certified_triples;
        }
      }
    }
    return true;
  }
  ++out.boxes;
  const Fast f = BoundBox(BoxOfRun(fc, I), BoxOfRun(fc, J), BoxOfRun(fc, K));
  if (f == Fast::kNo) return false;
  if (f == Fast::kYes) {
    out.certified_triples += volume;
    return true;
  }
  if (I.count >= J.count && I.count >= K.count) {
    return CertifyBoxRec(fc, Half(I, 0, n), J, K, out) && CertifyBoxRec(fc, Half(I, 1, n), J, K, out);
  }
  if (J.count >= K.count) {
    return CertifyBoxRec(fc, I, Half(J, 0, n), K, out) && CertifyBoxRec(fc, I, Half(J, 1, n), K, out);
  }
  return CertifyBoxRec(fc, I, J, Half(K, 0, n), out) && CertifyBoxRec(fc, I, J, Half(K, 1, n), out);
}

}  // namespace

BoxVerdict BoundTriple(const WrenchEnclosure& a, const WrenchEnclosure& b, const WrenchEnclosure& c) {
  switch (BoundBox(a, b, c)) {
    case Fast::kYes: return BoxVerdict::kAllPass;
    case Fast::kNo: return BoxVerdict::kNonePass;
    case Fast::kUnsure: break;
  }
  return BoxVerdict::kUnsure;
}

BoxCertificate CertifyBox(const FcEvaluator& fc, const CyclicInterval& I, const CyclicInterval& J,
                          const CyclicInterval& K) {
  BoxCertificate out;
  if (I.count <= 0 || J.count <= 0 || K.count <= 0) return out;
  out.all_force_closure = CertifyBoxRec(fc, I, J, K, out);
  return out;
}

bool IsForceClosure(const Object& object, double mu, int i, int j, int k) {
  return IsForceClosure(Triple{SampleContact(object, i), SampleContact(object, j), SampleContact(object, k)}, mu);
}

}  // namespace trigrasp
