#pragma once
/// @file generators.hpp
/// Smooth irregular closed curves, sampled uniformly by arc length with exact
/// inward normals, and polygon resampling. Shared by the scenario objects
/// (`trigrasp generate-objects`), the tests, the benchmarks and the
/// silhouette importer. Everything here is deterministic: the same
/// parameters (and seed) give the same bits.

#include "trigrasp/planner/object.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace trigrasp {

/// One term a cos(k t + p) of a radial Fourier curve.
struct Harmonic {
  int k = 1;       ///< Frequency, >= 1.
  double a = 0.0;  ///< Relative amplitude.
  double p = 0.0;  ///< Phase (rad).
};

/// The closed curve c(t) = (sx r(t) cos t, sy r(t) sin t), t in [0, 2 pi),
/// with r(t) = radius (1 + sum_k a_k cos(k t + p_k)). Invariant checked by
/// every function that takes one: radius, sx, sy finite and > 0, every k >= 1,
/// and sum |a_k| < 1. The last makes r(t) > 0 for all t, so the curve is
/// star-shaped about the origin (every ray from it meets the curve once):
/// it cannot cross itself, and |c'(t)| > 0, so it has no cusps. It runs
/// counter-clockwise.
struct FourierCurve {
  double radius = 1.0;              ///< r0.
  double sx = 1.0;                  ///< Scale along x.
  double sy = 1.0;                  ///< Scale along y.
  std::vector<Harmonic> harmonics;  ///< The terms of r(t) / r0 - 1.
};

/// Throws InputError naming the bad field unless @p curve satisfies the
/// FourierCurve invariant.
void CheckFourierCurve(const FourierCurve& curve);

/// Point c(t) of the curve.
Eigen::Vector2d CurvePoint(const FourierCurve& curve, double t);

/// Derivative c'(t) of the curve (analytic).
Eigen::Vector2d CurveTangent(const FourierCurve& curve, double t);

/// Arc length of the curve (three-point Gauss-Legendre on 2^14 intervals).
double CurveLength(const FourierCurve& curve);

/// Samples @p n points equally spaced in arc length, the first at t = 0,
/// counter-clockwise, each with the exact inward normal (the left normal of
/// c'(t)) of the curve parameter it was placed at. Throws InputError for a
/// bad curve, n < 6, or a sampled polygon MakeObject rejects.
Object SampleFourierCurve(const FourierCurve& curve, int n, std::string name);

/// A random curve from @p seed (std::mt19937_64): harmonics k = 2..max_k with
/// amplitudes drawn uniformly from [0, 1/k] and phases from [0, 2 pi), then
/// scaled so that sum |a_k| = @p roughness, and an aspect ratio sy / sx drawn
/// from [1, max_aspect]. Throws InputError unless max_k >= 2, roughness in
/// (0, 1) and max_aspect >= 1.
FourierCurve RandomFourierCurve(std::uint64_t seed, int max_k, double roughness, double max_aspect);

/// A star: r(t) = radius (1 + depth cos(arms t)). Concave when
/// depth > 1 / (arms^2 - 1).
FourierCurve StarCurve(int arms, double depth, double radius = 1.0);

/// A kidney (bean): an oval whose top side is pushed in by a dent of
/// relative depth @p dent (about 0.1 to 0.3 gives a concave bean).
FourierCurve KidneyCurve(double dent, double radius = 1.0);

/// @p n points equally spaced in arc length along the closed polygon
/// @p points, the first at points[0], in the same order. Throws InputError
/// for fewer than 3 points, non-finite coordinates, zero perimeter or n < 3.
std::vector<Eigen::Vector2d> ResamplePolygon(const std::vector<Eigen::Vector2d>& points, int n);

/// Vertices where the closed polygon turns against its orientation (reflex
/// vertices, cross product below -tol times the product of the edge
/// lengths). Zero for a convex polygon.
int CountReflexVertices(const std::vector<Eigen::Vector2d>& points, double tol = 1e-12);

/// A committed scenario object: the object and the comment that says how it
/// was made.
struct ScenarioObject {
  std::string file;      ///< File name under scenarios/objects/.
  std::string comment;   ///< Comment lines for the CSV header.
  bool concave = false;  ///< Whether the object is concave (checked by tests).
  Object object;         ///< The object.
};

/// Every committed scenario object, in a fixed order: ellipse40 (the
/// paper's Example 1) and the generated irregular objects.
std::vector<ScenarioObject> MakeScenarioObjects();

}  // namespace trigrasp
