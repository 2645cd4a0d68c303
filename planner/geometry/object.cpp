#include "trigrasp/planner/object.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <numbers>
#include <set>
#include <sstream>

namespace trigrasp {
namespace {

// Orientation of (a, b, c): +1 left turn, -1 right turn, 0 collinear.
int Orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double v = Cross(b - a, c - a);
  return (v > 0) - (v < 0);
}

bool OnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const int o1 = Orient(a, b, c), o2 = Orient(a, b, d), o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return (o1 * o2 < 0) && (o3 * o4 < 0);
}

bool LexLess(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
}

// Finds a pair of non-adjacent edges that meet (cross, touch or overlap):
// the Shamos-Hoey sweep, O(N log N) in the worst case. The sweep line moves
// in lexicographic (x, y) order, so vertical edges need no special case; the
// status is a balanced tree (std::set) of the edges the line cuts, ordered
// by height at the current event point. Each edge is tested against the
// edges that become its neighbours in the status; the first meeting pair
// found is returned (any meeting pair, not necessarily the leftmost).
class SelfIntersectionSweep {
 public:
  explicit SelfIntersectionSweep(const std::vector<Eigen::Vector2d>& p) : p_(p), n_(static_cast<int>(p.size())) {
    left_.resize(static_cast<size_t>(n_));
    right_.resize(static_cast<size_t>(n_));
    for (int e = 0; e < n_; ++e) {
      const Eigen::Vector2d& a = p_[static_cast<size_t>(e)];
      const Eigen::Vector2d& b = p_[static_cast<size_t>((e + 1) % n_)];
      left_[static_cast<size_t>(e)] = LexLess(b, a) ? b : a;
      right_[static_cast<size_t>(e)] = LexLess(b, a) ? a : b;
    }
  }

  bool Find(int& e1, int& e2) {
    // Two vertices at one place (not consecutive: those are rejected before)
    // make the edges leaving them touch there.
    std::vector<int> order(static_cast<size_t>(n_));
    for (int i = 0; i < n_; ++i) order[static_cast<size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return LexLess(p_[static_cast<size_t>(a)], p_[static_cast<size_t>(b)]) ||
             (p_[static_cast<size_t>(a)] == p_[static_cast<size_t>(b)] && a < b);
    });
    for (size_t k = 0; k + 1 < order.size(); ++k) {
      const int a = order[k], b = order[k + 1];
      if (p_[static_cast<size_t>(a)] == p_[static_cast<size_t>(b)] && !Adjacent(a, b)) return Report(a, b, e1, e2);
    }
    // Every vertex is now one event point, with its two edges: insert the
    // edges starting there, then remove those ending there.
    Status status(Below{this});
    std::vector<Status::iterator> where(static_cast<size_t>(n_));
    for (const int v : order) {
      event_ = p_[static_cast<size_t>(v)];
      const std::array<int, 2> edges = {Wrap(v - 1, n_), v};
      for (const int e : edges) {
        if (left_[static_cast<size_t>(e)] != event_) continue;
        const auto it = status.insert(e).first;
        where[static_cast<size_t>(e)] = it;
        if (MeetAround(status, it, e1, e2)) return true;
      }
      for (const int e : edges) {
        if (right_[static_cast<size_t>(e)] != event_) continue;
        const auto it = where[static_cast<size_t>(e)];
        if (MeetAround(status, it, e1, e2)) return true;
        if (it != status.begin() && std::next(it) != status.end()) {
          const int below = *std::prev(it), above = *std::next(it);
          if (Meet(below, above)) return Report(below, above, e1, e2);
        }
        status.erase(it);
      }
    }
    return false;
  }

 private:
  // Orders edges by height at the event point. Only an edge being inserted
  // (starting at the event point) is ever compared with one in the status:
  // by where the event point lies against the other's line, then by where
  // the new edge's far end lies, then by index (collinear edges).
  struct Below {
    SelfIntersectionSweep* sweep;
    bool operator()(int a, int b) const { return sweep->IsBelow(a, b); }
  };
  using Status = std::set<int, Below>;

  bool IsBelow(int a, int b) {
    if (a == b) return false;
    if (left_[static_cast<size_t>(a)] != event_) return !IsBelow(b, a);
    const Eigen::Vector2d& bl = left_[static_cast<size_t>(b)];
    const Eigen::Vector2d& br = right_[static_cast<size_t>(b)];
    const int side = Orient(bl, br, event_);
    if (side != 0) return side < 0;
    const int far = Orient(bl, br, right_[static_cast<size_t>(a)]);
    if (far != 0) return far < 0;
    return a < b;
  }

  // Tests edge *it, which starts or ends at the event point, against its
  // neighbours on each side and, past them, the other edges through the
  // event point (the block of edges tied with it there): an adjacent edge
  // between two that touch there would otherwise hide them from each other.
  // At most two edges are adjacent to it, so three steps reach the first
  // tied edge that is not.
  bool MeetAround(const Status& status, Status::const_iterator it, int& e1, int& e2) const {
    const int e = *it;
    auto up = std::next(it);
    for (int k = 0; k < 3 && up != status.end(); ++k, ++up) {
      if (Meet(e, *up)) return Report(e, *up, e1, e2);
      if (!Through(*up)) break;
    }
    auto down = it;
    for (int k = 0; k < 3 && down != status.begin(); ++k) {
      --down;
      if (Meet(e, *down)) return Report(e, *down, e1, e2);
      if (!Through(*down)) break;
    }
    return false;
  }

  // Edge e (in the status, so spanning the event point) passes through it.
  bool Through(int e) const {
    return Orient(left_[static_cast<size_t>(e)], right_[static_cast<size_t>(e)], event_) == 0;
  }

  bool Adjacent(int a, int b) const {
    const int d = std::abs(a - b);
    return d == 1 || d == n_ - 1;
  }

  bool Meet(int a, int b) const {
    return !Adjacent(a, b) && SegmentsIntersect(left_[static_cast<size_t>(a)], right_[static_cast<size_t>(a)],
                                                left_[static_cast<size_t>(b)], right_[static_cast<size_t>(b)]);
  }

  static bool Report(int a, int b, int& e1, int& e2) {
    e1 = std::min(a, b);
    e2 = std::max(a, b);
    return true;
  }

  const std::vector<Eigen::Vector2d>& p_;
  int n_ = 0;
  std::vector<Eigen::Vector2d> left_;                // Lexicographically smaller end of each edge.
  std::vector<Eigen::Vector2d> right_;               // And the larger.
  Eigen::Vector2d event_ = Eigen::Vector2d::Zero();  // The current event point.
};

}  // namespace

bool FindSelfIntersection(const std::vector<Eigen::Vector2d>& points, int& e1, int& e2) {
  if (points.size() < 4) return false;
  return SelfIntersectionSweep(points).Find(e1, e2);
}

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), LexLess);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  // Andrew's monotone chain: lower hull left to right, upper right to left.
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  size_t k = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const size_t base = k;
    for (const auto& q : points) {
      while (k >= base + 2 && Cross(hull[k - 1] - hull[k - 2], q - hull[k - 2]) <= 0) --k;
      hull[k++] = q;
    }
    --k;  // The last point starts the other chain.
    std::reverse(points.begin(), points.end());
  }
  hull.resize(k);
  return hull;
}

double Diameter(const std::vector<Eigen::Vector2d>& points) {
  const std::vector<Eigen::Vector2d> h = ConvexHull(points);
  const size_t m = h.size();
  if (m < 2) return 0.0;
  if (m == 2) return (h[0] - h[1]).norm();
  // Rotating calipers: for each hull edge the farthest vertex advances
  // monotonically, so every antipodal pair is visited in O(m).
  double best = 0.0;
  size_t j = 1;
  for (size_t i = 0; i < m; ++i) {
    const size_t ni = (i + 1) % m;
    const Eigen::Vector2d edge = h[ni] - h[i];
    while (Cross(edge, h[(j + 1) % m] - h[j]) > 0) j = (j + 1) % m;
    best = std::max({best, (h[i] - h[j]).norm(), (h[ni] - h[j]).norm()});
  }
  return best;
}

Eigen::Vector2d Object::normal(int i) const { return Direction(theta[static_cast<size_t>(i)]); }

double WrapAngle(double a) {
  constexpr double kPi = std::numbers::pi;
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

double SignedArea(const std::vector<Eigen::Vector2d>& points) {
  double twice = 0.0;
  const size_t n = points.size();
  for (size_t i = 0; i < n; ++i) twice += Cross(points[i], points[(i + 1) % n]);
  return 0.5 * twice;
}

double Perimeter(const std::vector<Eigen::Vector2d>& points) {
  double sum = 0.0;
  const size_t n = points.size();
  for (size_t i = 0; i < n; ++i) sum += (points[(i + 1) % n] - points[i]).norm();
  return sum;
}

Object MakeObject(std::vector<Eigen::Vector2d> points, std::optional<std::vector<double>> theta, std::string name) {
  if (points.size() > static_cast<size_t>(kMaxObjectPoints)) {
    std::ostringstream m;
    m << name << ": " << points.size() << " points, at most " << kMaxObjectPoints << " are allowed";
    throw InputError(m.str());
  }
  const int n = static_cast<int>(points.size());
  if (n < 6) {
    std::ostringstream m;
    m << name << ": " << n << " points, at least 6 are needed";
    throw InputError(m.str());
  }
  for (int i = 0; i < n; ++i) {
    const auto& q = points[static_cast<size_t>(i)];
    if (!std::isfinite(q.x()) || !std::isfinite(q.y())) {
      std::ostringstream m;
      m << name << ": point " << i + 1 << " is not finite (" << q.x() << ", " << q.y() << ")";
      throw InputError(m.str());
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto& a = points[static_cast<size_t>(i)];
    const auto& b = points[static_cast<size_t>((i + 1) % n)];
    if (a == b) {
      std::ostringstream m;
      m << name << ": points " << i + 1 << " and " << (i + 1) % n + 1 << " are the same point (" << a.x() << ", "
        << a.y() << ")";
      throw InputError(m.str());
    }
  }
  int e1 = 0, e2 = 0;
  if (FindSelfIntersection(points, e1, e2)) {
    std::ostringstream m;
    m << name << ": the boundary crosses itself: edge " << e1 + 1 << "-" << (e1 + 1) % n + 1 << " meets edge " << e2 + 1
      << "-" << (e2 + 1) % n + 1;
    throw InputError(m.str());
  }
  const double area = SignedArea(points);
  if (!(std::abs(area) > 0.0)) throw InputError(name + ": the boundary encloses no area");

  Object object;
  object.name = std::move(name);
  object.counter_clockwise = area > 0;
  if (theta) {
    if (static_cast<int>(theta->size()) != n) {
      std::ostringstream m;
      m << object.name << ": " << theta->size() << " normal angles for " << n << " points";
      throw InputError(m.str());
    }
    for (int i = 0; i < n; ++i) {
      const double t = (*theta)[static_cast<size_t>(i)];
      if (!std::isfinite(t)) {
        std::ostringstream m;
        m << object.name << ": theta of point " << i + 1 << " is not finite (" << t << ")";
        throw InputError(m.str());
      }
      (*theta)[static_cast<size_t>(i)] = WrapAngle(t);
    }
    object.theta = std::move(*theta);
  } else {
    object.theta.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d chord =
          points[static_cast<size_t>((i + 1) % n)] - points[static_cast<size_t>((i + n - 1) % n)];
      // Left normal of a counter-clockwise boundary points inward.
      Eigen::Vector2d inward(-chord.y(), chord.x());
      if (!object.counter_clockwise) inward = -inward;
      // atan2 gives -pi for an inward normal along -x with y == -0; wrap it
      // to pi so estimated angles keep the (-pi, pi] of given ones (found by
      // fuzzing: the CSV round trip changed such a theta from -pi to pi).
      object.theta[static_cast<size_t>(i)] = WrapAngle(std::atan2(inward.y(), inward.x()));
    }
  }
  object.points = std::move(points);
  return object;
}

}  // namespace trigrasp
