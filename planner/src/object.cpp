#include "trigrasp/planner/object.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace trigrasp {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Orientation of (a, b, c): +1 left turn, -1 right turn, 0 collinear.
int Orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double v = Cross(b - a, c - a);
  return (v > 0) - (v < 0);
}

bool OnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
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

// Finds a pair of non-adjacent crossing edges; sweeps edges sorted by min x so
// typical boundaries cost O(N log N + overlaps) rather than O(N^2).
bool FindSelfIntersection(const std::vector<Eigen::Vector2d>& p, int& e1, int& e2) {
  const int n = static_cast<int>(p.size());
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  auto min_x = [&](int e) { return std::min(p[static_cast<size_t>(e)].x(), p[static_cast<size_t>((e + 1) % n)].x()); };
  auto max_x = [&](int e) { return std::max(p[static_cast<size_t>(e)].x(), p[static_cast<size_t>((e + 1) % n)].x()); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return min_x(a) < min_x(b); });
  for (size_t ia = 0; ia < order.size(); ++ia) {
    const int a = order[ia];
    const double a_max = max_x(a);
    for (size_t ib = ia + 1; ib < order.size() && min_x(order[ib]) <= a_max; ++ib) {
      const int b = order[ib];
      const int d = std::abs(a - b);
      if (d == 1 || d == n - 1) continue;  // adjacent edges share a vertex
      if (SegmentsIntersect(p[static_cast<size_t>(a)], p[static_cast<size_t>((a + 1) % n)],
                            p[static_cast<size_t>(b)], p[static_cast<size_t>((b + 1) % n)])) {
        e1 = std::min(a, b);
        e2 = std::max(a, b);
        return true;
      }
    }
  }
  return false;
}

}  // namespace

Eigen::Vector2d Object::normal(int i) const {
  const double t = theta[static_cast<size_t>(i)];
  return {std::cos(t), std::sin(t)};
}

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

Object MakeObject(std::vector<Eigen::Vector2d> points, std::optional<std::vector<double>> theta,
                  std::string name) {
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
      m << name << ": points " << i + 1 << " and " << (i + 1) % n + 1 << " are the same point ("
        << a.x() << ", " << a.y() << ")";
      throw InputError(m.str());
    }
  }
  int e1 = 0, e2 = 0;
  if (FindSelfIntersection(points, e1, e2)) {
    std::ostringstream m;
    m << name << ": the boundary crosses itself: edge " << e1 + 1 << "-" << (e1 + 1) % n + 1
      << " meets edge " << e2 + 1 << "-" << (e2 + 1) % n + 1;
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
