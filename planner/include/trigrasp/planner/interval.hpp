#pragma once
/// @file interval.hpp
/// Cyclic runs of consecutive sample indices, and arcs of fractional
/// boundary positions.

#include <string>

namespace trigrasp {

/// A run of consecutive samples on a closed boundary of n points: first,
/// first+1, ..., first+count-1, all modulo n. Invariant: 0 <= first < n and
/// 0 <= count <= n. Printed 1-based and inclusive as [a, b], with a > b when
/// the run wraps past sample n (the paper's K = [39, 3]).
struct CyclicInterval {
  int first = 0;  ///< 0-based index of the first sample.
  int count = 0;  ///< Number of samples.

  /// 0-based index of the last sample (first when count is 0).
  int last(int n) const { return count == 0 ? first : (first + count - 1) % n; }
  /// Whether 0-based sample k lies in the run.
  bool contains(int k, int n) const {
    const int d = ((k - first) % n + n) % n;
    return d < count;
  }
  /// 0-based index of the offset-th sample of the run.
  int at(int offset, int n) const { return (first + offset) % n; }
  /// The middle sample (the lower middle for even counts).
  int middle(int n) const { return (first + (count - 1) / 2) % n; }
  bool operator==(const CyclicInterval&) const = default;
};

/// "[a, b]" 1-based inclusive, or "[a]" for a single sample.
std::string FormatInterval(const CyclicInterval& run, int n);

/// The paper's cell notation: "[a..b]" 1-based inclusive, "[a]" for a single
/// sample, "[]" for an empty run.
std::string FormatCellRun(const CyclicInterval& run, int n);

/// An arc of the sample polygon in 1-based fractional boundary positions, as
/// `simulate --contacts` reads them: position s = u + 1 + t (0 <= t < 1) is
/// the point (1 - t) q_u + t q_{u+1} of edge u, and integer positions are the
/// samples. The arc runs forward from begin over length positions, wrapping
/// past N + 1 to 1. Invariant: 1 <= begin < N + 1, 0 <= length <= N.
struct PositionArc {
  double begin = 1.0;   ///< First position.
  double length = 0.0;  ///< Positions covered (0: the single point begin).

  /// The last position, wrapped into [1, N + 1).
  double end(int n) const;
  /// The position a fraction f in [0, 1] of the way along, wrapped.
  double at(double f, int n) const;
  /// Whether position s lies on the arc (closed at both ends).
  bool contains(double s, int n) const;
};

/// A position wrapped into [1, N + 1).
double WrapPosition(double s, int n);

/// The arc a run of samples spans: from its first sample to its last
/// (length count - 1; the whole boundary for a run of all N samples).
PositionArc SampleArc(const CyclicInterval& run, int n);

}  // namespace trigrasp
