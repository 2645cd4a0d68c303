#include "trigrasp/sim/preload.hpp"

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace trigrasp::sim {
namespace {

Triple DiscTriple(double offset) {
  Triple t;
  for (int i = 0; i < 3; ++i) {
    const double a = offset + 2.0 * std::numbers::pi * i / 3.0;
    t[static_cast<size_t>(i)] = Contact{Direction(a), WrapAngle(a + std::numbers::pi)};
  }
  return t;
}

TEST(Preload, SymmetricDiscGraspSqueezesAlongTheNormals) {
  const double mu = 0.5;
  const Preload p = ComputePreload(DiscTriple(0.3), mu, 10.0);
  ASSERT_TRUE(p.equilibrium);
  EXPECT_NEAR(p.meeting_point.norm(), 0.0, 1e-5);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.magnitude[static_cast<size_t>(i)], 10.0, 1e-4);
  EXPECT_NEAR(p.min_margin, std::sin(std::atan(mu)), 1e-6);
}

TEST(Preload, ForcesAreAConcurrentEquilibriumInsideTheCones) {
  const Object e = MakeEllipse(40, 1.0, 3.0);
  const double mu = 0.5;
  const double phi = std::atan(mu);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> pick(0, 39);
  int found = 0;
  for (int k = 0; k < 300; ++k) {
    const int i = pick(rng), j = pick(rng), l = pick(rng);
    if (i == j || j == l || i == l) continue;
    const Triple t = {SampleContact(e, i), SampleContact(e, j), SampleContact(e, l)};
    const Preload p = ComputePreload(t, mu, 2.0);
    if (!IsForceClosure(t, mu)) continue;
    // Force closure admits an interior equilibrium: the search must find one.
    ASSERT_TRUE(p.equilibrium) << i + 1 << "," << j + 1 << "," << l + 1;
    ++found;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double torque = 0.0;
    double largest = 0.0;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector2d f = p.magnitude[static_cast<size_t>(c)] * p.direction[static_cast<size_t>(c)];
      sum += f;
      torque += Cross(t[static_cast<size_t>(c)].p, f);
      largest = std::max(largest, p.magnitude[static_cast<size_t>(c)]);
      const Eigen::Vector2d n = Direction(t[static_cast<size_t>(c)].theta);
      EXPECT_LT(std::acos(std::clamp(p.direction[static_cast<size_t>(c)].dot(n), -1.0, 1.0)), phi);
      // The line of the force passes through the meeting point.
      EXPECT_NEAR(Cross(p.meeting_point - t[static_cast<size_t>(c)].p, p.direction[static_cast<size_t>(c)]) /
                      std::max(1.0, (p.meeting_point - t[static_cast<size_t>(c)].p).norm()),
                  0.0, 1e-9);
    }
    // Nearly parallel forces (meeting point far away) lose a few digits.
    EXPECT_NEAR(sum.norm(), 0.0, 1e-6);
    EXPECT_NEAR(torque, 0.0, 1e-6);
    EXPECT_NEAR(largest, 2.0, 1e-12);
    EXPECT_GT(p.min_margin, 0.0);
  }
  EXPECT_GT(found, 20);
}

TEST(Preload, WithoutEquilibriumTheFingersPushAlongTheNormals) {
  // Three contacts on one side of a disc: no equilibrium inside the cones.
  Triple t;
  for (int i = 0; i < 3; ++i) {
    const double a = 0.2 * i;
    t[static_cast<size_t>(i)] = Contact{Direction(a), WrapAngle(a + std::numbers::pi)};
  }
  const Preload p = ComputePreload(t, 0.3, 5.0);
  EXPECT_FALSE(p.equilibrium);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p.magnitude[static_cast<size_t>(i)], 5.0, 1e-15);
    EXPECT_NEAR(std::atan2(p.direction[static_cast<size_t>(i)].y(), p.direction[static_cast<size_t>(i)].x()),
                t[static_cast<size_t>(i)].theta, 1e-12);
  }
}

TEST(Preload, BadGripForceIsRejected) {
  EXPECT_THROW(ComputePreload(DiscTriple(0.0), 0.5, 0.0), InputError);
  EXPECT_THROW(ComputePreload(DiscTriple(0.0), -1.0, 1.0), InputError);
}

}  // namespace
}  // namespace trigrasp::sim
