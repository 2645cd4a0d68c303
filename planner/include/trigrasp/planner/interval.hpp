#pragma once
/// @file interval.hpp
/// Cyclic runs of consecutive sample indices.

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

}  // namespace trigrasp
