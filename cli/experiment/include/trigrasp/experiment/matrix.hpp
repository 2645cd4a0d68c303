#pragma once
/// @file matrix.hpp
/// The experiment matrix: its cells in a fixed order, shards of it, the
/// per-trial seeds, and where each method puts the three contacts.

#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/planner/grasp_quality.hpp"
#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/validation.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// One cell of the matrix: indices into the spec's lists. Every method has
/// the positioning-error axis (the regions arms too: fingers aimed inside
/// the certified arcs, then moved by the error).
struct MatrixCell {
  int object = 0;     ///< Into spec.objects.
  int mu = 0;         ///< Into spec.mu.
  int method = 0;     ///< Into spec.methods (the arm).
  int error = 0;      ///< Into spec.position_error.
  int magnitude = 0;  ///< Into spec.magnitude.
  int engine = 0;     ///< Into spec.engines.
};

/// Every cell, in the canonical order: objects, mu, methods, position
/// errors, magnitudes, engines (the last varies fastest).
std::vector<MatrixCell> EnumerateCells(const ExperimentSpec& spec);

/// The printed values of a cell, exactly as they appear in every CSV:
/// numbers by "%.6g", the method the arm's name. (Folders written before the
/// regions arms had the error axis label their error "region".)
struct CellLabels {
  std::string object, mu, method, position_error, magnitude, engine;
};
CellLabels LabelCell(const ExperimentSpec& spec, const MatrixCell& cell);

/// A file-name-safe identifier, unique within the spec, e.g.
/// "ellipse40_mu0.3_centres_e0.01_m0.05_box2d".
std::string CellId(const ExperimentSpec& spec, const MatrixCell& cell);

/// The row name used in messages, e.g.
/// "ellipse40 mu=0.3 centres error=0.01 magnitude=0.05 box2d".
std::string RowName(const CellLabels& labels);

/// A deterministic slice of the matrix: cell c (0-based, canonical order)
/// belongs to shard k of n when c mod n == k - 1.
struct Shard {
  int k = 1;  ///< 1-based shard number.
  int n = 1;  ///< Number of shards.
};
/// Parses "k/n". Throws InputError unless 1 <= k <= n.
Shard ParseShard(const std::string& text);
inline bool InShard(int cell_index, const Shard& s) { return cell_index % s.n == s.k - 1; }

/// FNV-1a 64-bit hash of a string.
std::uint64_t Fnv1a64(const std::string& text);

/// The stream of a cell's contacts: FNV-1a of "object|mu|method|error". The
/// magnitude and the engine are left out on purpose, so trial t of every
/// magnitude and engine uses the same contacts (paired comparisons).
std::uint64_t ContactStream(const CellLabels& labels);

/// Seed of trial @p trial (0-based) of a cell: sim::TrialSeed(run seed,
/// ContactStream, trial); independent of shards and threads.
std::uint64_t CellTrialSeed(std::uint64_t run_seed, const CellLabels& labels, int trial);

/// What one planner gives for one object and friction coefficient.
struct PlannerGrasps {
  std::string planner;                     ///< "paper" or "optimal".
  std::vector<IndependentRegions> grasps;  ///< Verified independent regions, best first.
  std::vector<trigrasp::Cell>
      grasp_cells;  ///< The T_pn cell each grasp grew from (empty cells for the optimal planner).
};

/// What the planners give for one object and friction coefficient.
struct ObjectPlan {
  std::vector<PlannerGrasps> planners;  ///< Per planner of SpecPlanners, in that order.
  std::optional<SampleGrasp> best;      ///< Ferrari-Canny best sample triple.
  bool best_computed = false;           ///< best was searched for (a method needs it).

  /// The grasps of @p planner. Throws std::out_of_range when it was not planned.
  const PlannerGrasps& For(const std::string& planner) const;
};

/// Plans object @p object of the spec at mu with every planner of
/// SpecPlanners; the best-quality search only when the spec has the
/// best_quality method.
ObjectPlan PlanObject(const ExperimentSpec& spec, int object, double mu);

/// Where a regions arm's fingers must rest: the spec's finger radius in the
/// skin of every compiled engine (sim::EngineSkins), whichever engines the
/// spec runs, so that a cell's contacts do not depend on its engine.
sim::FingerRest SpecFingerRest(const ExperimentSpec& spec);

/// Where the fingers go in one trial (1-based boundary positions), drawn
/// from std::mt19937_64 seeded by @p seed: kRegions by sim::RegionArc::DrawAim
/// (SpecFingerRest) on each of the three certified arcs (sim::GraspArcs) of
/// the arm's planner's first placeable grasp; kCentres the arc-length midpoints of those arcs;
/// kBestQuality the plan's best triple; kRandomFc a random force-closure
/// triple drawn for this trial. Every contact then moves by an arc length
/// uniform in [-e P, e P] (P the perimeter), wrapping around. nullopt when
/// the method has no grasp (no placeable grasp, no force-closure triple, no
/// random one within spec.random_fc_draws, no resting aim on an arc within
/// sim::kMaxAimDraws draws).
std::optional<std::array<double, 3>> PlaceContacts(const ExperimentSpec& spec, const sim::SimObject& object,
                                                   const ObjectPlan& plan, const Arm& arm, double mu, double error,
                                                   std::uint64_t seed);

}  // namespace trigrasp::experiment
