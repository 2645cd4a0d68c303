#pragma once
/// @file region_planner.hpp
/// One interface over the planners of independent regions (in the spirit of
/// OMPL's Planner): "paper", the reproduction of the paper (T_pn, Algorithm 1,
/// then Algorithm 2 on the cells of maximum C), and "optimal", the default:
/// the largest regions that the sampled force-closure space allows, found by
/// branch and bound over boxes of the contact space (docs/method.md).
///
/// Both return grasps whose every sample triple is certified: force closure
/// by the exact test and, when PlannerOptions::min_quality > 0, with the
/// margin of GraspPredicate (margin.hpp); and both then certify, for every
/// grasp, the arcs of the sample polygon the fingers may land on
/// (IndependentRegions::arcs, arc_certificate.hpp).

#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/partition.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp {

/// Options shared by every planner. Invariant: max_grasps >= 0,
/// min_quality >= 0 and finite, friction_margin in [0, 1).
struct PlannerOptions {
  /// Grasps to return, best first. 0: compute the partition T_pn only
  /// (every planner), no grasp.
  int max_grasps = 3;
  /// Q: every triple of a returned grasp has a Ferrari-Canny quality of at
  /// least Q (ObjectWrenchFrame). 0 is plain force closure, the paper's
  /// definition.
  double min_quality = 0.0;
  /// D: plan at mu (1 - D) (LoweredFriction), so that the grasps stay force
  /// closure when the real friction is up to a fraction D lower than the
  /// mu given. 0 plans at mu.
  double friction_margin = 0.0;
  /// paper: cells of maximum C that Algorithm 2 is applied to.
  int max_cells = 8;
  /// optimal: block triples the search may decide before it returns the
  /// best grasp found with its proven gap (anytime; beyond the exact
  /// search's size, each start box's search). <= 0: no limit.
  long long node_budget = 2'000'000;
  /// Also compute T_pn when the planner does not need it (optimal), for
  /// tables and figures.
  bool with_partition = false;
  /// Workers: the arc certificate of each grasp runs beside the search for
  /// the next (region_planner.cpp). 0: every core. The plan is the same for
  /// every value.
  int threads = 1;
};

/// Wall times of a plan's stages (seconds).
struct PlanTimings {
  double partition = 0.0;  ///< T_pn (ComputePartition), when computed.
  double regions = 0.0;    ///< Finding the regions.
  double arcs = 0.0;       ///< The arc certificates of the grasps (arc_certificate.hpp), summed; with
                           ///< threads != 1 they overlap the search, so regions + arcs may exceed total.
  double total = 0.0;      ///< The whole Run.
};

/// A planner's answer. Invariant: grasps are pairwise different (see
/// GraspsOverlap), best first by min_region then total length, and every one
/// has verified == true.
struct Plan {
  std::string method;                      ///< "paper" or "optimal".
  double mu = 0.0;                         ///< Friction coefficient given.
  double friction_margin = 0.0;            ///< D: everything was planned at mu (1 - D).
  double min_quality = 0.0;                ///< Q the grasps satisfy.
  std::optional<Partition> partition;      ///< T_pn, when computed.
  std::vector<IndependentRegions> grasps;  ///< Certified grasps, best first.
  /// optimal: a proven upper bound on the shortest region of any grasp
  /// (samples); upper_bound - grasps[0].min_region is the optimality gap,
  /// 0 when the optimum is proven. paper: 0 (no bound is claimed).
  int upper_bound = 0;
  long long nodes = 0;  ///< optimal: boxes the search evaluated.
  PlanTimings timings;  ///< Stage times.
};

/// A planner of independent regions.
class RegionPlanner {
 public:
  virtual ~RegionPlanner() = default;
  /// "paper" or "optimal".
  virtual std::string_view Name() const = 0;
  /// Plans. Throws InputError for bad mu or options.
  virtual Plan Run(const Object& object, double mu, const PlannerOptions& options) const = 0;
};

/// The planner named @p method ("paper" or "optimal"). Throws InputError
/// naming the known methods for any other name.
std::unique_ptr<RegionPlanner> MakeRegionPlanner(std::string_view method);

/// The known method names, the default ("optimal") first.
std::vector<std::string> RegionPlannerNames();

/// The best grasp the fingers can be placed on: the first that is verified
/// and has certified arcs; nullptr when there is none.
const IndependentRegions* BestPlaceableGrasp(const std::vector<IndependentRegions>& grasps);

/// Whether two grasps share a triple up to a permutation of the fingers:
/// some assignment of a's regions to b's regions intersects pairwise. The
/// grasps of one plan never do.
bool GraspsOverlap(const IndependentRegions& a, const IndependentRegions& b, int n);

}  // namespace trigrasp
