#pragma once
/// @file shapes.hpp
/// Object builders shared by the scenarios, tests, benchmarks, the judge and
/// the CLI: the one home of every parametric shape (ellipse, disc, radial
/// curves). The Fourier-curve objects of scenarios/objects (blob, star,
/// kidney, oval) are built from generators.hpp.

#include "trigrasp/planner/object.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace trigrasp {

/// The ellipse x = a cos t, y = b sin t sampled at t = 2 pi k / n, k = 0..n-1
/// (sample 1 is (a, 0)), counter-clockwise, with exact inward normals. The
/// paper's Example 1 is MakeEllipse(40, 1, 3).
Object MakeEllipse(int n, double a, double b);

/// A disc of radius r with n samples and exact normals.
Object MakeDisc(int n, double r);

/// The radial curve (x, y) = (r(t) cos t, y_scale r(t) sin t) sampled at
/// t = 2 pi k / n, k = 0..n-1, normals estimated from the points by
/// MakeObject. Throws what MakeObject throws (fewer than 6 points, a
/// self-intersecting boundary).
Object MakePolar(int n, const std::string& name, const std::function<double(double)>& radius, double y_scale = 1.0);

/// The irregular object of the scaling study: a three-lobed radial curve
/// with a fifth harmonic, r(t) = 1 + 0.25 cos(3 t + 0.4) + 0.08 cos(5 t + 1.3),
/// stretched by 1.2 in y; strongly concave, named "irregular".
Object MakeIrregular(int n);

}  // namespace trigrasp
