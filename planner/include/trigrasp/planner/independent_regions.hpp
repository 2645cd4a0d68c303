#pragma once
/// @file independent_regions.hpp
/// Independent contact regions from T_pn cells (paper, Algorithm 2), each
/// certified exhaustively.

#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/partition.hpp"

#include <array>
#include <vector>

namespace trigrasp {

/// Three independent regions: any sample i in I, j in J, k in K gives a
/// force-closure grasp. Invariant: I, J, K pairwise disjoint; when verified
/// is true every |I| x |J| x |K| triple passed IsForceClosure.
struct IndependentRegions {
  CyclicInterval I;               ///< Region of the first finger.
  CyclicInterval J;               ///< Region of the second finger.
  CyclicInterval K;               ///< Region of the third finger.
  int min_region = 0;             ///< Samples in the shortest of I, J, K.
  int cell_index = -1;            ///< Index into Partition::cells it grew from.
  int cell_c = 0;                 ///< C of that cell.
  bool verified = false;          ///< Exhaustive certification passed.
  long long checked_triples = 0;  ///< Triples the certification tested.
  long long exact_tests = 0;      ///< Of those, given one by one to the exact test
                                  ///< (all of them for CertifyGrasp; CertifyGraspByBoxes
                                  ///< proves the rest in boxes).
  /// Where the fingers may land: arcs of the sample polygon on which every
  /// contact (edge points with the edge normal, vertices with every normal of
  /// their cone) passes the plan's predicate, sub-arcs of the sample arcs
  /// SampleArc(I), SampleArc(J), SampleArc(K) (arc_certificate.hpp). Set by
  /// the planners of region_planner.hpp; meaningful only when arcs_certified.
  std::array<PositionArc, 3> arcs{};
  bool arcs_certified = false;  ///< The arc certificate holds (else no arc does).
};

/// The struct's former name, kept for code written against it.
using Grasp [[deprecated("Grasp is now IndependentRegions")]] = IndependentRegions;

/// Options of FindIndependentRegions.
struct RegionOptions {
  int max_grasps = 3;  ///< Grasps to return, best first.
  int max_cells = 8;   ///< Cells of maximum C that Algorithm 2 is applied to.
};

/// The largest cyclic run of samples k, outside I and J, such that (i, j, k)
/// is force closure for every i in I and j in J. The earliest such run wins
/// ties. Count 0 when none.
CyclicInterval FindThirdRegion(const Object& object, double mu, const CyclicInterval& I, const CyclicInterval& J);

/// Algorithm 2 on one cell, greedy: I and J start at the cell's middle pair;
/// each step takes the one-sample extension of I or J (inside the cell) that
/// maximises the shortest region, ties broken by the larger total length then
/// by the order I-, I+, J-, J+; it stops when every extension would shrink
/// the shortest region. The result is not yet certified.
IndependentRegions GrowRegions(const Object& object, double mu, const Partition& partition, int cell_index);

/// Exhaustive check of all |I| x |J| x |K| triples; sets verified and
/// checked_triples and returns verified.
bool CertifyGrasp(const Object& object, double mu, IndependentRegions& grasp);

/// The same verdict as CertifyGrasp (its oracle in the tests), through
/// CertifyBox: sets verified, checked_triples (the triples proven: all
/// |I| x |J| x |K| when verified) and exact_tests (far fewer than
/// checked_triples on robust grasps), and returns verified.
bool CertifyGraspByBoxes(const Object& object, double mu, IndependentRegions& grasp);

/// Applies Algorithm 2 to up to max_cells cells of maximum C, longest
/// shortest edge first, certifies every result (CertifyGraspByBoxes) and returns the verified ones
/// ranked by min_region, then total length. May return fewer than max_grasps (none when no cell has C > 0).
std::vector<IndependentRegions> FindIndependentRegions(const Object& object, double mu, const Partition& partition,
                                                       const RegionOptions& options = {});

}  // namespace trigrasp
