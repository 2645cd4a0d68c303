#pragma once
/// @file region_oracle.hpp
/// Brute-force optima of independent contact regions, the oracle of the
/// "optimal" planner (region_planner.hpp) in the tests.
///
/// The problem: over pairwise disjoint, non-empty cyclic runs I, J, K of the
/// samples 0..n-1 of a closed boundary such that pred(i, j, k) holds for every
/// triple of I x J x K, maximise min(|I|, |J|, |K|), then |I| + |J| + |K|.
/// pred must be symmetric in its three arguments; it is only asked about
/// three distinct samples.

#include "trigrasp/planner/interval.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace trigrasp {

/// The optimum of the problem above. Invariant: min_region == 0 exactly when
/// no triple passes, and then total == 0, boxes == 0 and regions are empty;
/// otherwise regions[0..2] are disjoint runs ordered by their first sample,
/// of lengths >= min_region summing to total, every triple of which passes.
struct RegionOptimum {
  int min_region = 0;  ///< Samples in the shortest region of an optimal triple.
  int total = 0;       ///< |I| + |J| + |K| of an optimal triple.
  /// One optimal triple of runs, ordered by their first sample (the first
  /// such box in lexicographic order of starts, then ends).
  std::array<CyclicInterval, 3> regions{};
  /// Distinct optimal triples of runs (unordered: a permutation of I, J, K is
  /// the same triple).
  long long boxes = 0;
};

/// Prefix sums of a symmetric set of triples of 0..n-1 (the marked ones), so
/// that counting the marked triples of a box costs O(1): the brute-force
/// oracle's failing triples, and the optimal planner's atom grid.
/// Memory 4 (n + 1)^3 bytes.
class TripleCounts {
 public:
  /// @p marked is asked once per i < j < k, and with @p diagonals also for
  /// i <= j <= k with a repeated index (otherwise those count as unmarked);
  /// it must be symmetric in its arguments.
  TripleCounts(int n, const std::function<bool(int, int, int)>& marked, bool diagonals = false);
  int size() const { return n_; }
  /// Marked triples of [a0, b0] x [a1, b1] x [a2, b2], inclusive, no wrap.
  std::int32_t Count(int a0, int b0, int a1, int b1, int a2, int b2) const;
  /// Marked triples of a box of cyclic runs (each of at most n elements; an
  /// empty run gives 0).
  std::int64_t Count(const CyclicInterval& a, const CyclicInterval& b, const CyclicInterval& c) const;
  /// Whether no triple of [s0, e0] x [s1, e1] x [s2, e2] is marked, where the
  /// third run may wrap past n (e2 up to s2 + n - 1, unrolled).
  bool NoneMarked(int s0, int e0, int s1, int e1, int s2, int e2) const;

 private:
  std::int32_t& cell(int i, int j, int k) { return sums_[(static_cast<size_t>(i) * stride_ + j) * stride_ + k]; }
  std::int32_t at(int i, int j, int k) const { return sums_[(static_cast<size_t>(i) * stride_ + j) * stride_ + k]; }

  int n_;
  int stride_;
  std::vector<std::int32_t> sums_;
};

/// The optimum by exhaustive search: evaluates pred once on every triple
/// i < j < k, builds prefix sums of the failing triples so that "every triple
/// of a box passes" costs O(1), then searches every box with starts
/// s0 < s1 < s2 (pruned by monotonicity: a box passes only if each of its
/// sub-boxes does). Memory about 4 (n + 1)^3 bytes (63 MB at n = 250);
/// about a second at n = 200 beside the n^3 / 6 calls of pred. Its own
/// oracle is a naive enumeration of every box in the tests. Throws
/// InputError for n < 3 or n > 400.
RegionOptimum BruteForceOptimalRegions(int n, const std::function<bool(int, int, int)>& pred);

}  // namespace trigrasp
