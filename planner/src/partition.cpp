#include "trigrasp/planner/partition.hpp"

#include "trigrasp/planner/force_closure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace trigrasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEps = 1e-12;

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Eigen::Vector2d Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }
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

// Algorithm 1 for one sample and primitive: the edges where the normal passes
// through the direction opposite to the primitive force (PNO points), with
// the sign of Gamma (eq. 10) at each, 0 where the ends of the edge disagree
// (the edge may hold a PNA point).
std::vector<PnoPoint> FindPnoPoints(const Object& o, int i, Primitive c, double phi) {
  const int n = o.size();
  const double force_angle = PrimitiveAngle(o, i, c, phi);
  const Eigen::Vector2d d = Direction(force_angle);
  const double target = force_angle + kPi;
  const Eigen::Vector2d& qi = o.points[static_cast<size_t>(i)];
  std::vector<PnoPoint> out;
  for (int u = 0; u < n; ++u) {
    const double a = WrapAngle(o.theta[static_cast<size_t>(u)] - target);
    const double delta = EdgeTurn(o, u);
    const bool crosses = (delta > 0 && a <= 0 && a + delta > 0) || (delta < 0 && a >= 0 && a + delta < 0);
    if (!crosses) continue;
    const int v = (u + 1) % n;
    const int s1 = Sign(Cross2(qi - o.points[static_cast<size_t>(u)], d));
    const int s2 = Sign(Cross2(qi - o.points[static_cast<size_t>(v)], d));
    out.push_back(PnoPoint{u, -a / delta, s1 == s2 ? s1 : 0});
  }
  // Boundary order starting after sample i, so that signatures of
  // neighbouring samples compare like with like.
  std::stable_sort(out.begin(), out.end(), [&](const PnoPoint& x, const PnoPoint& y) {
    return Wrap(x.u - i, n) < Wrap(y.u - i, n);
  });
  return out;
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

PairClass ClassifyPair(const Object& object, const Partition& partition, int i, int j, Primitive ci,
                       Primitive cj) {
  if (i == j) return PairClass::kUncertain;
  const int n = object.size();
  const Eigen::Vector2d di = Direction(PrimitiveAngle(object, i, ci, partition.phi));
  const Eigen::Vector2d dj = Direction(PrimitiveAngle(object, j, cj, partition.phi));
  const double den = Cross2(-di, -dj);
  if (std::abs(den) <= kEps) return PairClass::kUncertain;  // F_i, F_j parallel: no s_ij

  std::vector<Event> events;
  for (const auto& p : partition.pno[static_cast<size_t>(ci)][static_cast<size_t>(i)]) events.push_back({p.u + p.t, p.sign});
  for (const auto& p : partition.pno[static_cast<size_t>(cj)][static_cast<size_t>(j)]) events.push_back({p.u + p.t, p.sign});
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
    const double x = Cross2(nm, -dj) / den;
    const double y = Cross2(-di, nm) / den;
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

Partition ComputePartition(const Object& object, double mu) {
  Partition part;
  part.n = object.size();
  part.mu = mu;
  part.phi = FrictionHalfAngle(mu);
  const int n = part.n;
  for (int c = 0; c < 2; ++c) {
    part.pno[static_cast<size_t>(c)].resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      part.pno[static_cast<size_t>(c)][static_cast<size_t>(i)] =
          FindPnoPoints(object, i, static_cast<Primitive>(c), part.phi);
    }
  }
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
  const double den = Cross2(di, dj);
  if (std::abs(den) <= kEps || i == j) return region;
  const Eigen::Vector2d& pi = object.points[static_cast<size_t>(i)];
  const Eigen::Vector2d& pj = object.points[static_cast<size_t>(j)];
  const Eigen::Vector2d s = pi + (Cross2(pj - pi, dj) / den) * di;
  for (int k = 0; k < n; ++k) {
    if (k == i || k == j) continue;
    // (b) s inside the double-sided friction cone at k.
    const Eigen::Vector2d v = s - object.points[static_cast<size_t>(k)];
    const Eigen::Vector2d nk = object.normal(k);
    if (!(std::abs(Cross2(nk, v)) < mu * std::abs(nk.dot(v)) * (1.0 - kEps))) continue;
    // (a) The pushing force at k along the line through s, with c_i and c_j,
    // positively spans R^2, so the three concurrent forces balance. The
    // paper's wording (the cone at k with c_i and c_j) is weaker and admits
    // grasps that are not force closure; see docs/method.md.
    const Eigen::Vector2d dk = nk.dot(v) > 0 ? v : Eigen::Vector2d(-v);
    const double s1 = Cross2(di, dj), s2 = Cross2(dj, dk), s3 = Cross2(dk, di);
    const double tol = kEps * dk.norm();
    if ((s1 > kEps && s2 > tol && s3 > tol) || (s1 < -kEps && s2 < -tol && s3 < -tol)) region[static_cast<size_t>(k)] = true;
  }
  return region;
}

}  // namespace trigrasp
