#pragma once
/// @file rounding.hpp
/// Outward rounding for the interval bounds of the certificates.
///
/// Every bound is computed in round-to-nearest and then moved one step
/// outward: for a result r of one IEEE operation, the exact value lies within
/// half an ulp of r, i.e. within |r| 2^-53 (plus 2^-1075 below the normal
/// range), and RoundDown(r) <= r - |r| 2^-53 (RoundUp symmetric), so the
/// interval [RoundDown(lo), RoundUp(hi)] contains the exact result. This is
/// kept instead of Boost.Interval because it needs no change of the FPU
/// rounding mode (which the optimiser may move across operations without
/// -frounding-math) and costs two flops per bound.

#include <cmath>

namespace trigrasp {

/// A value <= the exact result of the one IEEE operation that gave @p x.
inline double RoundDown(double x) { return x - (std::abs(x) * 0x1p-52 + 0x1p-1074); }
/// A value >= the exact result of the one IEEE operation that gave @p x.
inline double RoundUp(double x) { return x + (std::abs(x) * 0x1p-52 + 0x1p-1074); }

/// Widening for a value that took several operations or a libm call: at
/// most @p ulps units in the last place of |x| (plus the subnormal range).
inline double WidenDown(double x, double ulps) { return x - (std::abs(x) * ulps * 0x1p-52 + 0x1p-1022); }
/// See WidenDown.
inline double WidenUp(double x, double ulps) { return x + (std::abs(x) * ulps * 0x1p-52 + 0x1p-1022); }

}  // namespace trigrasp
