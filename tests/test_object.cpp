// Tests of object.hpp's geometry: the self-intersection sweep against brute
// force on many small random polygons with integer vertices (so collinear,
// touching and overlapping edges are frequent and every predicate is
// exact), the convex hull and diameter against brute force, and the
// worst case of the old x-interval sweep (a sawtooth whose edges all
// overlap in x).

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/planar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <regex>
#include <vector>

namespace trigrasp {
namespace {

using P = Eigen::Vector2d;

// Exact for small integers: the products fit a double's mantissa.
long long Orient(const P& a, const P& b, const P& c) {
  const long long v = static_cast<long long>((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  return (v > 0) - (v < 0);
}

bool Within(const P& a, const P& b, const P& q) {
  return std::min(a.x(), b.x()) <= q.x() && q.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= q.y() &&
         q.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share at least one point.
bool Meet(const P& a, const P& b, const P& c, const P& d) {
  const long long o1 = Orient(a, b, c), o2 = Orient(a, b, d), o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && Within(a, b, c)) || (o2 == 0 && Within(a, b, d)) || (o3 == 0 && Within(c, d, a)) ||
         (o4 == 0 && Within(c, d, b));
}

bool BruteForceSelfIntersects(const std::vector<P>& p) {
  const int n = static_cast<int>(p.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 2; b < n; ++b) {
      if (a == 0 && b == n - 1) continue;  // adjacent through the closing edge
      if (Meet(p[a], p[(a + 1) % n], p[b], p[(b + 1) % n])) return true;
    }
  }
  return false;
}

std::vector<std::pair<double, double>> Coordinates(const std::vector<P>& p) {
  std::vector<std::pair<double, double>> c;
  c.reserve(p.size());
  for (const auto& q : p) c.emplace_back(q.x(), q.y());
  return c;
}

TEST(SelfIntersection, AgreesWithBruteForceOnRandomIntegerPolygons) {
  std::mt19937_64 rng(20240611);
  int simple = 0, crossing = 0;
  for (int trial = 0; trial < 60000; ++trial) {
    const int n = 4 + static_cast<int>(rng() % 9);
    const int grid = 2 + static_cast<int>(rng() % 5);
    std::vector<P> p;
    while (static_cast<int>(p.size()) < n) {
      const P q(static_cast<double>(rng() % grid), static_cast<double>(rng() % grid));
      if (!p.empty() && q == p.back()) continue;
      p.push_back(q);
    }
    if (p.front() == p.back()) continue;  // MakeObject rejects consecutive equal points before the sweep
    int e1 = -1, e2 = -1;
    const bool found = FindSelfIntersection(p, e1, e2);
    const bool expected = BruteForceSelfIntersects(p);
    ASSERT_EQ(found, expected) << "trial " << trial << ": " << ::testing::PrintToString(Coordinates(p));
    if (found) {
      ++crossing;
      // The pair named is a real meeting of non-adjacent edges.
      ASSERT_LT(e1, e2);
      ASSERT_TRUE(e2 - e1 != 1 && e2 - e1 != n - 1);
      ASSERT_TRUE(Meet(p[e1], p[(e1 + 1) % n], p[e2], p[(e2 + 1) % n])) << "trial " << trial;
    } else {
      ++simple;
    }
  }
  // Both outcomes were exercised often.
  EXPECT_GT(simple, 1000);
  EXPECT_GT(crossing, 1000);
}

// A comb whose teeth all span the same x range, closed by a frame on the
// right: every edge overlaps every other in x.
std::vector<P> Sawtooth(int teeth) {
  std::vector<P> p;
  for (int i = 0; i < teeth; ++i) {
    p.emplace_back(0.0, 2.0 * i);
    p.emplace_back(1.0, 2.0 * i + 1.0);
  }
  p.emplace_back(3.0, 2.0 * teeth - 1.0);
  p.emplace_back(3.0, -1.0);
  return p;
}

TEST(SelfIntersection, ALargeSawtoothIsSimpleAndOneMovedToothIsFound) {
  std::vector<P> p = Sawtooth(10000);
  int e1 = -1, e2 = -1;
  EXPECT_FALSE(FindSelfIntersection(p, e1, e2));
  EXPECT_NO_THROW(MakeObject(p));
  // Push one tip past the next tooth: its edges now cross their neighbours'.
  p[5001] = P(1.0, p[5001].y() + 3.0);
  ASSERT_TRUE(FindSelfIntersection(p, e1, e2));
  try {
    MakeObject(p, std::nullopt, "saw");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("saw: the boundary crosses itself: edge [0-9]+-[0-9]+ meets")));
  }
}

TEST(ObjectSize, MoreThanTheBoundIsRefused) {
  std::vector<P> p(static_cast<size_t>(kMaxObjectPoints) + 1, P::Zero());
  try {
    MakeObject(std::move(p), std::nullopt, "big");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("big: 1000001 points, at most 1000000")));
  }
}

TEST(Hull, DiameterAndHullAgreeWithBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 40);
    std::vector<P> p;
    p.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      // Every third trial on a coarse grid, for duplicates and collinear
      // points. x before y: the draws are sequenced, so every compiler sees
      // the same points.
      const double x = u(rng);
      const double y = u(rng);
      p.emplace_back(trial % 3 == 0 ? std::round(x) : x, trial % 3 == 0 ? std::round(y) : y);
    }
    double brute = 0.0;
    for (const auto& a : p) {
      for (const auto& b : p) brute = std::max(brute, (a - b).norm());
    }
    ASSERT_NEAR(Diameter(p), brute, 1e-12 * (1.0 + brute)) << "trial " << trial;
    const std::vector<P> h = ConvexHull(p);
    if (h.size() >= 3) {
      EXPECT_GT(SignedArea(h), 0.0);
      // Every point is inside or on the hull: left of (or on) every edge.
      for (const auto& q : p) {
        for (size_t i = 0; i < h.size(); ++i) {
          const P e = h[(i + 1) % h.size()] - h[i], r = q - h[i];
          ASSERT_GE(Cross(e, r), -1e-9) << "trial " << trial;
        }
      }
    }
  }
}

}  // namespace
}  // namespace trigrasp
