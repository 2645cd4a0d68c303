#pragma once
/// @file fc_space.hpp
/// Brute-force enumeration of the discrete force-closure space: every triple
/// of distinct samples, tested exactly. The ground truth for the partial
/// representation (T_pn) and for Algorithm 2.

#include "trigrasp/planner/object.hpp"

#include <cstdint>
#include <vector>

namespace trigrasp {

/// Summary of the discrete FC space. Invariant: pair_thirds is n x n,
/// symmetric, zero on the diagonal; pair_thirds[i*n+j] counts the samples k
/// (distinct from i and j) with {i, j, k} force closure.
struct FcSpace {
  int n = 0;                              ///< Number of samples.
  double mu = 0.0;                        ///< Friction coefficient.
  std::int64_t triples = 0;               ///< Unordered triples of distinct samples.
  std::int64_t fc_triples = 0;            ///< Of those, force closure.
  std::int64_t pairs = 0;                 ///< Unordered pairs of distinct samples.
  std::int64_t pairs_admitting = 0;       ///< Pairs with some third contact giving FC.
  std::vector<std::int32_t> pair_thirds;  ///< n x n counts, row-major.
  double seconds = 0.0;                   ///< Wall time of the enumeration.

  bool admits(int i, int j) const { return pair_thirds[static_cast<size_t>(i) * n + j] > 0; }
};

/// Tests all n(n-1)(n-2)/6 triples with IsForceClosure, on @p threads
/// threads (the result does not depend on the count). Throws InputError for
/// bad mu or threads < 1.
FcSpace ComputeFcSpace(const Object& object, double mu, int threads = 1);

}  // namespace trigrasp
