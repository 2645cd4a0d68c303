#pragma once
/// @file shapes.hpp
/// Object generators shared by the scenarios, tests, benchmarks and CLI.

#include "trigrasp/planner/object.hpp"

#include <cstdint>

namespace trigrasp {

/// The ellipse x = a cos t, y = b sin t sampled at t = 2 pi k / n, k = 0..n-1
/// (sample 1 is (a, 0)), counter-clockwise, with exact inward normals. The
/// paper's Example 1 is MakeEllipse(40, 1, 3).
Object MakeEllipse(int n, double a, double b);

/// A disc of radius r with n samples and exact normals.
Object MakeDisc(int n, double r);

}  // namespace trigrasp
