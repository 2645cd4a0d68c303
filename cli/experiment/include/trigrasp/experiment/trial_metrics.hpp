#pragma once
/// @file trial_metrics.hpp
/// The analytic measures of one trial, at its simulated contacts and from
/// the plan it drew on: what trials.csv's metric columns hold
/// (trials_csv.hpp kMetricColumns, docs/experiments.md) and what the report's
/// ROC analysis (roc.hpp, metrics.md) ranks as predictors of "held".

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/grasp_quality.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/validation.hpp"

#include <array>
#include <optional>
#include <string>

namespace trigrasp::experiment {

/// What the metrics of one arm take from its plan at one object and mu,
/// computed once per cell.
struct ArmPlanMetrics {
  double mu = 0.0;         ///< The planned mu (the metrics are at it).
  WrenchFrame frame;       ///< ObjectWrenchFrame of the object in engine units.
  double perimeter = 0.0;  ///< Engine units.
  /// The arm draws from a grasp with certified arcs (regions and centres
  /// arms with a placeable grasp); the fields below are set only then.
  bool has_grasp = false;
  std::array<sim::RegionArc, 3> arcs{};  ///< The grasp's certified arcs, finger f on arcs[f].
  double margin_q = 0.0;                 ///< The Q the plan was certified for (spec min_quality).
  double plan_margin = 0.0;   ///< Least Ferrari-Canny L1 quality over the samples of I x J x K (>= margin_q).
  int shortest_region = 0;    ///< Samples of the shortest of I, J, K (IndependentRegions::min_region).
  double shortest_arc = 0.0;  ///< The shortest certified arc, fraction of the perimeter.
};

/// The ArmPlanMetrics of @p arm on @p object (PrepareObject of the spec's
/// object) at @p mu from its plan @p plan.
ArmPlanMetrics MakeArmPlanMetrics(const ExperimentSpec& spec, const sim::SimObject& object, const ObjectPlan& plan,
                                  const Arm& arm, double mu);

/// The least Ferrari-Canny (L1) quality over every sample triple of the
/// grasp's regions I x J x K, in the object's frame; 0 when one is not force
/// closure. Exhaustive (|I| |J| |K| hull computations).
double PlanMargin(const Object& object, double mu, const IndependentRegions& grasp);

/// The metrics of one trial whose grasp was simulated.
struct TrialMetrics {
  double quality_l1 = 0.0;    ///< FerrariCannyQuality at the simulated contacts and the planned mu.
  double quality_linf = 0.0;  ///< FerrariCannyQualityLinf, the same.
  double critical_mu = 0.0;   ///< mu* = CriticalFriction of the contacts (infinite when none).
  double mu_ratio = 0.0;      ///< Planned mu / mu* (0 when mu* is infinite).
  /// Each contact's signed arc-length distance to the nearest end of its
  /// finger's certified arc, a fraction of the perimeter: positive inside
  /// the arc, negative outside (moved out by the positioning error). Only
  /// with the plan's has_grasp.
  std::optional<std::array<double, 3>> arc_distance;
};

/// The signed distance of position @p s (1-based) to the nearest end of
/// @p arc, a fraction of the perimeter (see TrialMetrics::arc_distance).
double ArcEndDistance(const sim::SimObject& object, const sim::RegionArc& arc, double s);

/// The metrics of a trial at positions @p s whose simulated contacts (engine
/// units, sim::GraspSetup::contacts) are @p contacts with mu* @p critical_mu.
TrialMetrics ComputeTrialMetrics(const ArmPlanMetrics& plan, const sim::SimObject& object,
                                 const std::array<double, 3>& s, const Triple& contacts, double critical_mu);

/// The metric fields of a trial row, in kMetricColumns' order, each
/// preceded by a comma: numbers by "%.6g" ("inf" for an infinite mu*),
/// empty where a metric does not apply; all empty without @p metrics (a
/// trial that was not simulated).
std::string MetricFields(const ArmPlanMetrics& plan, const std::optional<TrialMetrics>& metrics);

}  // namespace trigrasp::experiment
