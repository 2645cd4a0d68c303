#pragma once
/// @file partition_quality.hpp
/// How good the partial representation T_pn is, measured against the brute
/// force FC space: soundness, completeness, and how well one
/// C per cell stands for every pair of the cell.

#include "trigrasp/planner/fc_space.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/partition.hpp"

#include <cstdint>
#include <vector>

namespace trigrasp {

/// A pair (i < j, 0-based) with its index C and what brute force says.
struct PairVerdict {
  int i = 0;                ///< First sample, 0-based, i < j.
  int j = 0;                ///< Second sample, 0-based.
  int c = 0;                ///< Index C of the pair (ComputeDenseC).
  int cell_c = 0;           ///< C of the T_pn cell holding the pair.
  std::int32_t thirds = 0;  ///< Samples k giving force closure with i and j.
};

/// The measurement for one object and mu. Invariants: pairs = n (n - 1) / 2;
/// marked_sound <= marked and <= admitting; soundness = marked_sound / marked
/// (1 when marked is 0), completeness = marked_sound / admitting (1 when
/// admitting is 0); wrong lists every pair with c >= 1 and thirds == 0, in
/// (i, j) order.
struct PartitionQuality {
  int n = 0;                            ///< Samples.
  double mu = 0.0;                      ///< Friction coefficient.
  std::int64_t pairs = 0;               ///< Unordered pairs of distinct samples.
  std::int64_t marked = 0;              ///< Pairs with C >= 1.
  std::int64_t admitting = 0;           ///< Pairs some third sample makes FC (brute force).
  std::int64_t marked_sound = 0;        ///< Pairs with C >= 1 that admit a third contact.
  double soundness = 1.0;               ///< marked_sound / marked.
  double completeness = 1.0;            ///< marked_sound / admitting.
  std::int64_t cell_mismatch = 0;       ///< Pairs whose C differs from their cell's C.
  std::int64_t cell_marked = 0;         ///< Pairs whose cell has C >= 1.
  std::int64_t cell_marked_sound = 0;   ///< Of those, pairs admitting a third contact.
  int cells = 0;                        ///< Cells in the kept half of T_pn.
  int runs = 0;                         ///< Runs of each axis.
  std::vector<PairVerdict> wrong;       ///< Pairs with C >= 1 that admit no third contact.
  std::vector<PairVerdict> wrong_cell;  ///< Pairs in a C >= 1 cell that admit no third contact.
  double brute_seconds = 0.0;           ///< Wall time of ComputeFcSpace.
  double partition_seconds = 0.0;       ///< Wall time of ComputePartition.
  double dense_seconds = 0.0;           ///< Wall time of ComputeDenseC.
};

/// The C of the cell holding each pair, n x n row-major and symmetric (the
/// diagonal is 0). Throws InputError when the cells do not cover every pair
/// exactly once (a broken partition).
std::vector<std::uint8_t> ExpandCellC(const Partition& partition);

/// Compares T_pn with brute force for @p object and @p mu. @p threads goes
/// to ComputeFcSpace (the result does not depend on it). Throws InputError
/// for bad mu or threads.
PartitionQuality MeasurePartitionQuality(const Object& object, double mu, int threads = 1);

/// The comparison from precomputed parts (for tests with their own oracle).
/// Throws InputError when the sizes disagree.
PartitionQuality ComparePartition(const Partition& partition, const std::vector<std::uint8_t>& dense_c,
                                  const FcSpace& space);

}  // namespace trigrasp
