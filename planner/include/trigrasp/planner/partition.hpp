#pragma once
/// @file partition.hpp
/// The partial force-closure representation of the paper, Section III-A:
/// PNO/PNA points (Algorithm 1), the four partial primitive-normal partitions
/// P_pn_m and the total partition T_pn with its index C.

#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace trigrasp {

/// Which primitive force: r at theta - phi (eq. 2), l at theta + phi (eq. 3).
enum class Primitive : int { kRight = 0, kLeft = 1 };

/// A primitive-normal opposite (PNO) point of sample i for one primitive c:
/// the boundary point q' on the edge (q_u, q_{u+1}) whose inward normal is
/// -c_i, located at fraction t along the edge by interpolating the normal
/// angle (the paper's assumption that theta varies monotonically between
/// samples). sign is the sign of Gamma_i^c (eq. 10), the torque of the
/// normal at q' about any point of the supporting line F_{i,c}; it is
/// evaluated at both ends of the edge and is 0 (uncertain: a PNA point is
/// near, Algorithm 1) when they disagree.
struct PnoPoint {
  int u = 0;       ///< 0-based start sample of the bracketing edge.
  double t = 0.0;  ///< Position along the edge, in [0, 1).
  int sign = 0;    ///< +1, -1, or 0 for uncertain.
};

/// Classification of a pair (i, j) in one P_pn_m partition.
enum class PairClass : std::uint8_t { kEven = 0, kOdd = 1, kUncertain = 2 };

/// A cell of T_pn: a rectangle of the (i, j) space made of one run of the i
/// axis and one of the j axis. c is the index C (0..4) of the cell's middle
/// pair, as the paper prescribes ("checking a combination of any two contacts
/// from each cell"); on convex objects every pair of a cell has the same C.
struct Cell {
  CyclicInterval i;  ///< Run of the first contact.
  CyclicInterval j;  ///< Run of the second contact.
  int c = 0;         ///< Index C of the cell, 0..4.
};

/// The T_pn partition. Invariants: pno[c][i] lists the PNO points of sample
/// i for primitive c in boundary order; runs cover the n samples exactly once
/// in order; cells hold the pairs of runs (a, b) with a >= b (the partition
/// is symmetric about i = j, so one half is kept).
struct Partition {
  int n = 0;                                              ///< Samples.
  double mu = 0.0;                                        ///< Friction.
  double phi = 0.0;                                       ///< atan(mu).
  std::array<std::vector<std::vector<PnoPoint>>, 2> pno;  ///< [primitive][sample].
  std::vector<CyclicInterval> runs;                       ///< Axis runs.
  std::vector<Cell> cells;                                ///< Half of T_pn.
};

/// Options of ComputePartition.
struct PartitionOptions {
  /// Largest number of cells (half of T_pn) built. A boundary whose normals
  /// turn back and forth at many samples (noise on a concave object) breaks
  /// the axis into many runs, and the cells grow as runs^2 / 2; past this
  /// limit ComputePartition throws instead of exhausting memory.
  std::size_t max_cells = 20'000'000;
};

/// Builds T_pn for an object (Algorithm 1 and Section III-A). Throws
/// InputError for bad mu, and when the partition would have more than
/// options.max_cells cells (the message gives the number of runs). The PNO
/// points are found through a tree over the monotone stretches of the
/// unwrapped normal angle, O(log N) per point, so the cost is O(N log N)
/// for the per-sample data (with O(1) PNO points per sample, as on smooth
/// objects) plus one pair classification per cell, and the memory O(N +
/// cells); no N x N matrix.
Partition ComputePartition(const Object& object, double mu);
Partition ComputePartition(const Object& object, double mu, const PartitionOptions& options);

/// The same partition with the PNO points found by the paper's scan of
/// every edge for every sample (O(N^2)): the oracle of ComputePartition.
Partition ComputePartitionReference(const Object& object, double mu);

/// Classifies the pair (i, j) in the partition P_pn for primitives (ci, cj):
/// the boundary points whose normals lie strictly between -c_i and -c_j (the
/// PNO approximation of Lemma 1 (a)) form arcs bounded by PNO points of i
/// and j; the pair is odd when on some arc the torque of the normal about
/// s_ij changes sign between its ends (eq. 12, so Lemma 2 gives a third
/// contact), uncertain when some arc end has an uncertain sign or the lines
/// F_{i,ci}, F_{j,cj} are parallel, and even otherwise.
PairClass ClassifyPair(const Object& object, const Partition& partition, int i, int j, Primitive ci, Primitive cj);

/// The index C (0..4) of a pair: how many of the four P_pn_m classify it odd.
int PairIndexC(const Object& object, const Partition& partition, int i, int j);

/// C for every pair, n x n row-major (for figures and measurements; O(N^2)).
std::vector<std::uint8_t> ComputeDenseC(const Object& object, const Partition& partition);

/// One P_pn_m partition as an n x n matrix of PairClass values (figures).
std::vector<PairClass> ComputeDenseClasses(const Object& object, const Partition& partition, Primitive ci,
                                           Primitive cj);

/// Lemma 1 for one pair and one choice of primitives: the samples k whose
/// double-sided friction cone contains s_ij (region (b)) and whose pushing
/// force along the line through s_ij balances c_i and c_j, i.e. lies strictly
/// between -c_i and -c_j (region (a), in the form that makes the lemma
/// sufficient; the paper's "the cone at k positively spans with c_i and c_j"
/// is weaker, see docs/method.md). Every such k gives a force-closure triple
/// with i and j. Returns an n-long mask; all false when the two lines are
/// parallel or i = j.
std::vector<bool> Lemma1Region(const Object& object, double mu, int i, int j, Primitive ci, Primitive cj);

}  // namespace trigrasp
