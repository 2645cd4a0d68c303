#include "trigrasp/planner/partition.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace trigrasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEps = 1e-12;

int Sign(double v) { return (v > 0) - (v < 0); }

double PrimitiveAngle(const Object& o, int i, Primitive c, double phi) {
  return o.theta[static_cast<size_t>(i)] + (c == Primitive::kRight ? -phi : phi);
}

// Signed turn of the normal from sample u to u+1, the short way (the paper
// assumes theta varies monotonically between consecutive samples).
double EdgeTurn(const Object& o, int u) {
  const int n = o.size();
  return WrapAngle(o.theta[static_cast<size_t>((u + 1) % n)] - o.theta[static_cast<size_t>(u)]);
}

// Normal angle at continuous boundary position s in [0, n).
double NormalAt(const Object& o, double s) {
  const int n = o.size();
  int u = static_cast<int>(std::floor(s));
  const double f = s - u;
  u = Wrap(u, n);
  return o.theta[static_cast<size_t>(u)] + f * EdgeTurn(o, u);
}

// WrapAngle, bit for bit, without fmod for |a| < 4 pi: there fmod(a, 2 pi)
// is a -+ 2 pi, which is exact (Sterbenz).
inline double WrapAngleFast(double a) {
  constexpr double kTwoPi = 2 * kPi;
  const double m = std::abs(a);
  if (!(m < kTwoPi)) a = m < 2 * kTwoPi ? (a > 0 ? a - kTwoPi : a + kTwoPi) : std::fmod(a, kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

// Algorithm 1, the test of one edge u for one sample i: whether the normal
// passes through the direction opposite to the primitive force (a PNO
// point) on the edge, and if so the point with the sign of Gamma (eq. 10),
// 0 where the ends of the edge disagree (the edge may hold a PNA point).
bool PnoOnEdge(const Object& o, int i, int u, double force_angle, double delta, PnoPoint& out) {
  const int n = o.size();
  const double target = force_angle + kPi;
  const double a = WrapAngleFast(o.theta[static_cast<size_t>(u)] - target);
  const bool crosses = (delta > 0 && a <= 0 && a + delta > 0) || (delta < 0 && a >= 0 && a + delta < 0);
  if (!crosses) return false;
  const Eigen::Vector2d d = Direction(force_angle);
  const Eigen::Vector2d& qi = o.points[static_cast<size_t>(i)];
  const int v = (u + 1) % n;
  const int s1 = Sign(Cross(qi - o.points[static_cast<size_t>(u)], d));
  const int s2 = Sign(Cross(qi - o.points[static_cast<size_t>(v)], d));
  out = PnoPoint{u, -a / delta, s1 == s2 ? s1 : 0};
  return true;
}

// Boundary order starting after sample i, so that signatures of
// neighbouring samples compare like with like.
void SortFromSample(std::vector<PnoPoint>& pts, int i, int n) {
  std::sort(pts.begin(), pts.end(),
            [&](const PnoPoint& x, const PnoPoint& y) { return Wrap(x.u - i, n) < Wrap(y.u - i, n); });
}

// Algorithm 1 by the paper's scan of every edge: O(N) per sample.
std::vector<PnoPoint> FindPnoPointsScan(const Object& o, int i, Primitive c, double phi) {
  const double force_angle = PrimitiveAngle(o, i, c, phi);
  std::vector<PnoPoint> out;
  PnoPoint p;
  for (int u = 0; u < o.size(); ++u) {
    if (PnoOnEdge(o, i, u, force_angle, EdgeTurn(o, u), p)) out.push_back(p);
  }
  SortFromSample(out, i, o.size());
  return out;
}

// The edges whose normal-angle interval holds a given direction, found
// through the unwrapped normal angle U (U_0 = theta_0, U_{u+1} = U_u + the
// short turn of edge u): the boundary splits into monotone stretches of U,
// each sorted, so one binary search finds its crossing; a tree of the
// stretches' [min U, max U] ranges visits only stretches that hold the
// direction (U is continuous, so a subtree whose range holds it holds a
// crossing). A query costs O((1 + crossings) log N), concave objects
// included.
class NormalAngleIndex {
 public:
  explicit NormalAngleIndex(const Object& o) : n_(o.size()) {
    unwrapped_.resize(static_cast<size_t>(n_) + 1);
    turn_.resize(static_cast<size_t>(n_));
    unwrapped_[0] = o.theta[0];
    for (int u = 0; u < n_; ++u) {
      turn_[static_cast<size_t>(u)] = EdgeTurn(o, u);
      // Each U is theta plus a whole number of turns, so that rounding does
      // not accumulate along the boundary.
      const double next = unwrapped_[static_cast<size_t>(u)] + turn_[static_cast<size_t>(u)];
      const double th = o.theta[static_cast<size_t>((u + 1) % n_)];
      unwrapped_[static_cast<size_t>(u) + 1] = th + 2 * kPi * std::round((next - th) / (2 * kPi));
    }
    // Monotone stretches [first, end) of edges with turns of one sign.
    int u = 0;
    while (u < n_) {
      const double d0 = unwrapped_[static_cast<size_t>(u) + 1] - unwrapped_[static_cast<size_t>(u)];
      int e = u + 1;
      while (e < n_) {
        const double d = unwrapped_[static_cast<size_t>(e) + 1] - unwrapped_[static_cast<size_t>(e)];
        if ((d > 0) != (d0 > 0) || (d < 0) != (d0 < 0)) break;
        ++e;
      }
      stretches_.push_back({u, e, d0 > 0 ? 1 : (d0 < 0 ? -1 : 0)});
      u = e;
    }
    size_ = 1;
    while (size_ < static_cast<int>(stretches_.size())) size_ *= 2;
    lo_.assign(static_cast<size_t>(2 * size_), std::numeric_limits<double>::infinity());
    hi_.assign(static_cast<size_t>(2 * size_), -std::numeric_limits<double>::infinity());
    for (size_t r = 0; r < stretches_.size(); ++r) {
      const double a = unwrapped_[static_cast<size_t>(stretches_[r].first)];
      const double b = unwrapped_[static_cast<size_t>(stretches_[r].end)];
      lo_[static_cast<size_t>(size_) + r] = std::min(a, b);
      hi_[static_cast<size_t>(size_) + r] = std::max(a, b);
    }
    for (int x = size_ - 1; x >= 1; --x) {
      lo_[static_cast<size_t>(x)] = std::min(lo_[static_cast<size_t>(2 * x)], lo_[static_cast<size_t>(2 * x + 1)]);
      hi_[static_cast<size_t>(x)] = std::max(hi_[static_cast<size_t>(2 * x)], hi_[static_cast<size_t>(2 * x + 1)]);
    }
  }

  // EdgeTurn(o, u), computed once.
  double turn(int u) const { return turn_[static_cast<size_t>(u)]; }

  // Calls visit(u) for every edge u whose [U_u, U_{u+1}] holds angle + 2 pi m
  // for some integer m, within a margin (callers confirm exactly), and for
  // some neighbours of such edges.
  template <class Visit>
  void ForEachCandidate(double angle, Visit&& visit) const {
    constexpr double kMargin = 1e-9;
    const double lo = lo_[1], hi = hi_[1];
    double a = angle + 2 * kPi * std::ceil((lo - kMargin - angle) / (2 * kPi));
    for (; a <= hi + kMargin; a += 2 * kPi) Query(a, kMargin, visit);
  }

 private:
  struct Stretch {
    int first, end, dir;
  };

  template <class Visit>
  void Query(double a, double margin, Visit& visit) const {
    int stack[64];
    int top = 0;
    stack[top++] = 1;
    while (top > 0) {
      const int x = stack[--top];
      if (lo_[static_cast<size_t>(x)] - margin > a || hi_[static_cast<size_t>(x)] + margin < a) continue;
      if (x >= size_) {
        SearchStretch(stretches_[static_cast<size_t>(x - size_)], a, visit);
        continue;
      }
      stack[top++] = 2 * x + 1;
      stack[top++] = 2 * x;
    }
  }

  // The edge of a monotone stretch whose U interval holds a, and its two
  // neighbours (rounding of U may put the exact crossing next door).
  template <class Visit>
  void SearchStretch(const Stretch& s, double a, Visit& visit) const {
    if (s.dir == 0) {  // flat edges hold no crossing, but their neighbours may
      visit(Wrap(s.first - 1, n_));
      visit(Wrap(s.end, n_));
      return;
    }
    int lo = s.first, hi = s.end - 1;  // find the last edge u with U_u on a's near side
    while (lo < hi) {
      const int mid = lo + (hi - lo + 1) / 2;
      const double um = unwrapped_[static_cast<size_t>(mid)];
      if (s.dir > 0 ? um <= a : um >= a)
        lo = mid;
      else
        hi = mid - 1;
    }
    visit(Wrap(lo - 1, n_));
    visit(lo);
    visit((lo + 1) % n_);
  }

  int n_ = 0;
  int size_ = 1;
  std::vector<double> unwrapped_;  // n + 1 values
  std::vector<double> turn_;
  std::vector<Stretch> stretches_;
  std::vector<double> lo_, hi_;  // implicit binary tree over the stretches
};

// Algorithm 1 through the index: the same points as FindPnoPointsScan.
void FindPnoPoints(const Object& o, const NormalAngleIndex& index, int i, Primitive c, double phi,
                   std::vector<PnoPoint>& out) {
  const double force_angle = PrimitiveAngle(o, i, c, phi);
  out.clear();
  PnoPoint p;
  index.ForEachCandidate(force_angle + kPi, [&](int u) {
    for (const PnoPoint& q : out) {
      if (q.u == u) return;
    }
    if (PnoOnEdge(o, i, u, force_angle, index.turn(u), p)) out.push_back(p);
  });
  SortFromSample(out, i, o.size());
}

bool SameSignature(const std::vector<PnoPoint>& a, const std::vector<PnoPoint>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].sign != b[k].sign) return false;
  }
  return true;
}

struct Event {
  double s;  // continuous boundary position u + t
  int sign;
};

}  // namespace

PairClass ClassifyPair(const Object& object, const Partition& partition, int i, int j, Primitive ci, Primitive cj) {
  if (i == j) return PairClass::kUncertain;
  const int n = object.size();
  const Eigen::Vector2d di = Direction(PrimitiveAngle(object, i, ci, partition.phi));
  const Eigen::Vector2d dj = Direction(PrimitiveAngle(object, j, cj, partition.phi));
  const double den = Cross(-di, -dj);
  if (std::abs(den) <= kEps) return PairClass::kUncertain;  // F_i, F_j parallel: no s_ij

  std::vector<Event> events;
  for (const auto& p : partition.pno[static_cast<size_t>(ci)][static_cast<size_t>(i)])
    events.push_back({p.u + p.t, p.sign});
  for (const auto& p : partition.pno[static_cast<size_t>(cj)][static_cast<size_t>(j)])
    events.push_back({p.u + p.t, p.sign});
  if (events.empty()) return PairClass::kEven;
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.s < b.s; });

  // Between consecutive PNO points the normal is either inside the open
  // sector between -c_i and -c_j (Lemma 1 (a) with the PNO approximation) or
  // outside it; only arcs inside count, each with its own odd test.
  bool uncertain = false;
  const size_t m = events.size();
  for (size_t k = 0; k < m; ++k) {
    const Event& a = events[k];
    const Event& b = events[(k + 1) % m];
    double end = b.s;
    if (k + 1 == m || end <= a.s) end += n;
    const Eigen::Vector2d nm = Direction(NormalAt(object, std::fmod(0.5 * (a.s + end), n)));
    const double x = Cross(nm, -dj) / den;
    const double y = Cross(-di, nm) / den;
    if (!(x > 0 && y > 0)) continue;
    if (a.sign == 0 || b.sign == 0) {
      uncertain = true;
    } else if (a.sign != b.sign) {
      return PairClass::kOdd;
    }
  }
  return uncertain ? PairClass::kUncertain : PairClass::kEven;
}

int PairIndexC(const Object& object, const Partition& partition, int i, int j) {
  int c = 0;
  for (Primitive ci : {Primitive::kRight, Primitive::kLeft}) {
    for (Primitive cj : {Primitive::kRight, Primitive::kLeft}) {
      if (ClassifyPair(object, partition, i, j, ci, cj) == PairClass::kOdd) ++c;
    }
  }
  return c;
}

namespace {

// Runs and cells of T_pn from the PNO points (Section III-A).
void BuildRunsAndCells(const Object& object, Partition& part, std::size_t max_cells) {
  const int n = part.n;
  // Axis breakpoints: between x and x+1 wherever the signs of Gamma for
  // either primitive change (a PNA point lies there) or a sample is uncertain.
  std::vector<int> starts;
  for (int x = 0; x < n; ++x) {
    const int prev = Wrap(x - 1, n);
    bool same = true;
    for (int c = 0; c < 2 && same; ++c) {
      same = SameSignature(part.pno[static_cast<size_t>(c)][static_cast<size_t>(prev)],
                           part.pno[static_cast<size_t>(c)][static_cast<size_t>(x)]);
    }
    if (!same) starts.push_back(x);
  }
  if (starts.empty()) {
    part.runs.push_back(CyclicInterval{0, n});
  } else {
    for (size_t r = 0; r < starts.size(); ++r) {
      const int first = starts[r];
      const int next = starts[(r + 1) % starts.size()];
      int count = Wrap(next - first, n);
      if (count == 0) count = n;
      part.runs.push_back(CyclicInterval{first, count});
    }
  }
  const size_t runs = part.runs.size();
  const std::size_t cells = runs * (runs + 1) / 2;
  if (cells > max_cells) {
    std::ostringstream m;
    m << object.name << ": T_pn would have " << cells << " cells (" << runs << " runs of " << n
      << " samples), more than the limit of " << max_cells
      << "; the normals change direction too often (a noisy boundary): smooth or resample it";
    throw InputError(m.str());
  }
  part.cells.reserve(cells);
  for (size_t a = 0; a < runs; ++a) {
    for (size_t b = 0; b <= a; ++b) {
      Cell cell{part.runs[a], part.runs[b], 0};
      int pi = cell.i.middle(n), pj = cell.j.middle(n);
      if (a == b) {  // a diagonal cell: its middle pair would be i = j
        pi = cell.i.first;
        pj = cell.i.last(n);
      }
      cell.c = pi == pj ? 0 : PairIndexC(object, part, pi, pj);
      part.cells.push_back(cell);
    }
  }
}

Partition EmptyPartition(const Object& object, double mu) {
  Partition part;
  part.n = object.size();
  part.mu = mu;
  part.phi = FrictionHalfAngle(mu);
  for (auto& v : part.pno) v.resize(static_cast<size_t>(part.n));
  return part;
}

}  // namespace

Partition ComputePartition(const Object& object, double mu) { return ComputePartition(object, mu, PartitionOptions{}); }

Partition ComputePartition(const Object& object, double mu, const PartitionOptions& options) {
  Partition part = EmptyPartition(object, mu);
  const NormalAngleIndex index(object);
  std::vector<PnoPoint> scratch;
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < part.n; ++i) {
      FindPnoPoints(object, index, i, static_cast<Primitive>(c), part.phi, scratch);
      part.pno[static_cast<size_t>(c)][static_cast<size_t>(i)] = scratch;
    }
  }
  BuildRunsAndCells(object, part, options.max_cells);
  return part;
}

Partition ComputePartitionReference(const Object& object, double mu) {
  Partition part = EmptyPartition(object, mu);
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < part.n; ++i) {
      part.pno[static_cast<size_t>(c)][static_cast<size_t>(i)] =
          FindPnoPointsScan(object, i, static_cast<Primitive>(c), part.phi);
    }
  }
  BuildRunsAndCells(object, part, std::numeric_limits<std::size_t>::max());
  return part;
}

std::vector<std::uint8_t> ComputeDenseC(const Object& object, const Partition& partition) {
  const int n = partition.n;
  std::vector<std::uint8_t> c(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      const auto v = static_cast<std::uint8_t>(PairIndexC(object, partition, i, j));
      c[static_cast<size_t>(i) * n + j] = v;
      c[static_cast<size_t>(j) * n + i] = v;
    }
  }
  return c;
}

std::vector<PairClass> ComputeDenseClasses(const Object& object, const Partition& partition, Primitive ci,
                                           Primitive cj) {
  const int n = partition.n;
  std::vector<PairClass> out(static_cast<size_t>(n) * n, PairClass::kUncertain);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) out[static_cast<size_t>(i) * n + j] = ClassifyPair(object, partition, i, j, ci, cj);
  }
  return out;
}

std::vector<bool> Lemma1Region(const Object& object, double mu, int i, int j, Primitive ci, Primitive cj) {
  const double phi = FrictionHalfAngle(mu);
  const int n = object.size();
  std::vector<bool> region(static_cast<size_t>(n), false);
  const Eigen::Vector2d di = Direction(PrimitiveAngle(object, i, ci, phi));
  const Eigen::Vector2d dj = Direction(PrimitiveAngle(object, j, cj, phi));
  const double den = Cross(di, dj);
  if (std::abs(den) <= kEps || i == j) return region;
  const Eigen::Vector2d& pi = object.points[static_cast<size_t>(i)];
  const Eigen::Vector2d& pj = object.points[static_cast<size_t>(j)];
  const Eigen::Vector2d s = pi + (Cross(pj - pi, dj) / den) * di;
  for (int k = 0; k < n; ++k) {
    if (k == i || k == j) continue;
    // (b) s inside the double-sided friction cone at k.
    const Eigen::Vector2d v = s - object.points[static_cast<size_t>(k)];
    const Eigen::Vector2d nk = object.normal(k);
    if (!(std::abs(Cross(nk, v)) < mu * std::abs(nk.dot(v)) * (1.0 - kEps))) continue;
    // (a) The pushing force at k along the line through s, with c_i and c_j,
    // positively spans R^2, so the three concurrent forces balance. The
    // paper's wording (the cone at k with c_i and c_j) is weaker and admits
    // grasps that are not force closure; see docs/method.md.
    const Eigen::Vector2d dk = nk.dot(v) > 0 ? v : Eigen::Vector2d(-v);
    const double s1 = Cross(di, dj), s2 = Cross(dj, dk), s3 = Cross(dk, di);
    const double tol = kEps * dk.norm();
    if ((s1 > kEps && s2 > tol && s3 > tol) || (s1 < -kEps && s2 < -tol && s3 < -tol))
      region[static_cast<size_t>(k)] = true;
  }
  return region;
}

}  // namespace trigrasp
