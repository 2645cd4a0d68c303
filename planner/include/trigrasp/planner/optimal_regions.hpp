#pragma once
/// @file optimal_regions.hpp
/// The largest independent regions the sampled force-closure space allows
/// (the "optimal" planner; docs/method.md, "The optimal planner").
///
/// Over pairwise disjoint cyclic sample runs I, J, K such that every triple
/// of I x J x K passes a GraspPredicate, it maximises the shortest of |I|,
/// |J|, |K|, then |I| + |J| + |K|. No partition is involved, so no cell
/// boundary can cut a region.
///
/// Method: branch and bound over boxes of the contact space. A node is a set
/// of candidate region triples given by ranges of their start (and, in the
/// second phase, end) samples. Every member contains the node's core box (the
/// samples all members share) and lies in its union box, so a core with a
/// failing triple prunes the node, and a union that passes everywhere proves
/// every member (GraspPredicate::Certify, exact). Phase 1 finds the largest
/// L for which some cube of side L passes (binary search, each step a search
/// over start ranges); phase 2 maximises the total over boxes whose sides
/// are all >= L, best first by an upper bound. Later grasps exclude every
/// box that shares a triple (up to a permutation of the fingers) with an
/// earlier one.

#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/margin.hpp"

#include <functional>
#include <vector>

namespace trigrasp {

/// Options of FindOptimalRegions.
struct OptimalRegionOptions {
  int max_grasps = 3;  ///< Grasps to return, best first.
  /// Block triples the search may decide (the unit of its work, about a
  /// microsecond each) before it returns what it has; <= 0: no limit.
  /// Beyond exact_max_points each start box's search has this budget. The
  /// exact search (at most exact_max_points, and at most 1024 samples)
  /// decides every sample triple up front (the sample cube) and takes no
  /// budget: its answer is always the optimum.
  long long node_budget = 2'000'000;
  /// Atoms of the coarse grid (runs of ceil(n / grid_atoms) samples) whose
  /// classified triples prune the search, seed it and bound it.
  int grid_atoms = 48;
  /// Objects of at most this many samples get the exact search; larger ones
  /// get the grid's incumbent grown at the sample level, with the grid's
  /// upper bound (an anytime answer with a proven gap).
  int exact_max_points = 512;
  /// Boxes to start the incumbent from beyond exact_max_points, besides the
  /// grid's (for example a plan of a coarser sampling of the same outline
  /// mapped to these samples): each is shrunk until it passes, then grown.
  /// Runs in cyclic order, pairwise disjoint.
  std::vector<std::array<CyclicInterval, 3>> seeds;
  /// Called with each grasp as soon as it is found, best first, before the
  /// search for the next one starts (so that its arc certificate can run
  /// beside that search). May be empty.
  std::function<void(const IndependentRegions&)> on_grasp;
  /// Workers beyond exact_max_points: the start boxes (the grid's and each
  /// seed) are shrunk and grown by searches of their own, one per box, so
  /// the grasps are the same for every value (0: every core).
  int threads = 1;
};

/// What FindOptimalRegions found. Invariant: grasps are verified, best first
/// (min_region, then total), pairwise not GraspsOverlap; when the budget was
/// not exhausted grasps[0] is optimal and upper_bound == its min_region.
struct OptimalRegions {
  std::vector<IndependentRegions> grasps;  ///< Certified grasps, best first.
  /// No grasp has a shortest region longer than this (proven); the gap of
  /// grasps[0] is upper_bound - grasps[0].min_region.
  int upper_bound = 0;
  bool budget_exhausted = false;  ///< The search stopped at node_budget.
  long long nodes = 0;            ///< Boxes the search asked about.
  long long decisions = 0;        ///< Block triples decided (the budget's unit; 0 on the sample cube).
};

/// Runs the search. Throws InputError for max_grasps < 0 or threads < 0.
OptimalRegions FindOptimalRegions(const GraspPredicate& predicate, const OptimalRegionOptions& options = {});

/// Whether two region triples share a triple of samples up to a
/// permutation of the fingers (some assignment intersects pairwise).
bool RegionsOverlap(const std::array<CyclicInterval, 3>& a, const std::array<CyclicInterval, 3>& b, int n);

}  // namespace trigrasp
