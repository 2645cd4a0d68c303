#pragma once
/// @file validation.hpp
/// `trigrasp validate`: plan independent regions, then simulate grasps with
/// each finger anywhere in its region, against a baseline of the region
/// centres perturbed with the same spread.

#include "trigrasp/engine_api/engine.hpp"
#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/support/parallel.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::sim {

/// Where a finger must rest for the engines to see the contact it was aimed
/// at: a disc of finger_radius placed finger_radius + skin off the faces, in
/// each of the skins. validate, cross-engine and experiment take the skins of
/// every compiled engine (EngineSkins), so that one seed draws the same
/// contacts whichever engines run.
struct FingerRest {
  double finger_radius = 0.02;  ///< Disc radius (engine units), the protocol's.
  std::vector<double> skins;    ///< Polygon skins (engine units), one per engine.

  /// Whether a disc aimed at position @p s rests there in every skin:
  /// LocateContact does not move it out of a concave corner, so the contact
  /// each engine sees is the aimed point with its normal, which the arc
  /// certificate covers when s is on a certified arc. A disc moved out
  /// touches elsewhere, at a normal the certificate need not cover.
  bool At(const SimObject& object, double s) const;
};

/// How region contacts are aimed, for result files: "uniform by arc length
/// on its certified arc, redrawn (at most kMaxAimDraws draws) while a finger
/// disc of radius R aimed there would be moved out of a concave corner with
/// skin a, b (engine units), so that every engine sees the aimed contact".
std::string AimRuleText(const FingerRest& rest);

/// At most this many aims are drawn for one finger before its arc counts as
/// having no place where a finger rests.
inline constexpr int kMaxAimDraws = 1000;

/// Where a finger of a grasp lands: the grasp's certified arc
/// (IndependentRegions::arcs, arc_certificate.hpp) measured in engine arc length. The one
/// definition of a region's arc, used by validate, demo and experiment: every
/// contact on it passes the plan's predicate.
struct RegionArc {
  PositionArc positions;    ///< The certified arc (1-based positions).
  double arc_begin = 0.0;   ///< Arc length of its start from sample 1 (engine units).
  double arc_length = 0.0;  ///< Its length (engine units).
  double s_begin = 1.0;     ///< Start position (1-based).
  double s_end = 1.0;       ///< End position (1-based; smaller than s_begin when it wraps).
  double s_centre = 1.0;    ///< Position of the arc's midpoint by arc length.

  /// The position a fraction f in [0, 1] of the way along, by arc length.
  double PositionAt(const SimObject& object, double f) const;

  /// A finger's aim on the arc: uniform by arc length over the positions
  /// where @p rest holds, by rejection (PositionAt of UnitDraw(rng()), at
  /// most kMaxAimDraws draws); nullopt when none of the draws rests. The one
  /// draw of a region contact, for validate and experiment alike.
  std::optional<double> DrawAim(const SimObject& object, std::mt19937_64& rng, const FingerRest& rest) const;
};

/// The engine arc of positions @p arc.
RegionArc MakeRegionArc(const SimObject& object, const PositionArc& arc);

/// The arcs of a grasp's three fingers. Throws InputError when the grasp's
/// arcs are not certified (IndependentRegions::arcs_certified).
std::array<RegionArc, 3> GraspArcs(const SimObject& object, const IndependentRegions& grasp);

/// Upper bound on ValidationConfig::trials (per arm), as for an experiment's trials.
inline constexpr long long kMaxTrials = 10000000;

/// Settings of a validation run.
struct ValidationConfig {
  double mu = 0.5;         ///< Friction coefficient (the plan's).
  long long trials = 200;  ///< Trials in each arm (regions, baseline), in [1, kMaxTrials].
  std::uint64_t seed = 1;  ///< Run seed.
  int threads = 0;         ///< 0: all cores.
  ProtocolParams params;   ///< The protocol.
  /// Skins in which a region finger must rest on its aim (FingerRest), the
  /// run's engine's added when it is not among them: validate and
  /// cross-engine pass EngineSkins(), so that one seed draws the same
  /// contacts in every engine.
  std::vector<double> rest_skins;
};

/// One simulated grasp of a validation run.
struct ValidationTrial {
  bool baseline = false;      ///< Baseline arm (else regions).
  long long index = 0;        ///< Trial index within its arm.
  std::uint64_t seed = 0;     ///< TrialSeed(run seed, arm, index).
  std::array<double, 3> s{};  ///< Contact positions (1-based).
  bool analytic_fc = false;   ///< Exact verdict at the simulated contacts.
  TrialVerdict verdict;       ///< Simulation verdict (RunTrial's).
};

/// Counts of one arm. Invariant: held, analytic_fc, agree <= trials.
struct ArmSummary {
  long long trials = 0;                  ///< Finished trials.
  long long held = 0;                    ///< Held in simulation.
  long long analytic_fc = 0;             ///< Force closure by the exact test.
  long long agree = 0;                   ///< held == analytic_fc.
  double held_rate = 0.0;                ///< held / trials.
  std::pair<double, double> ci95{0, 1};  ///< Wilson 95% interval of held_rate.
  double analytic_rate = 0.0;            ///< analytic_fc / trials.
  double agreement = 0.0;                ///< agree / trials.
};

ArmSummary Summarize(const std::vector<ValidationTrial>& trials);

/// Result of a validation run. found is false when the plan has no
/// verified grasp with certified arcs (then nothing was simulated).
struct ValidationResult {
  bool found = false;                     ///< A verified grasp exists.
  IndependentRegions grasp;               ///< The plan's best grasp with certified arcs.
  std::array<RegionArc, 3> arcs{};        ///< Arcs of I, J, K.
  double baseline_spread = 0.0;           ///< Half-width h of the baseline perturbation (engine units).
  std::vector<ValidationTrial> regions;   ///< Finished region trials, by index.
  std::vector<ValidationTrial> baseline;  ///< Finished baseline trials, by index.
  ArmSummary regions_summary;             ///< Counts of the region arm.
  ArmSummary baseline_summary;            ///< Counts of the baseline arm.
  bool interrupted = false;               ///< Stopped before every trial ran.
};

/// Runs both arms on the plan's best grasp whose arcs are certified (plan
/// it with MakeRegionPlanner(...)->Run on object.object and config.mu).
/// Region trials draw each contact with RegionArc::DrawAim on its certified
/// arc, resting in the run's engine and in config.rest_skins; baseline trials put each contact at its arc's centre
/// moved along the boundary by a uniform offset in [-h, h], h the mean half-length of the three arcs. Draws whose
/// fingers would overlap are redrawn from the same trial generator. Throws InputError for bad mu, a plan made at
/// another mu or for another object size, trials < 1 or bad params.
ValidationResult RunValidation(const Engine& engine, const SimObject& object, const Plan& plan,
                               const ValidationConfig& config, const RunControl& control = {});

}  // namespace trigrasp::sim
