#pragma once
/// @file trials_csv.hpp
/// The one schema of trials.csv (and of the cell files, which hold the same
/// rows): its columns, in order. The runner writes the header from this
/// table and the report reads each row by column name through it.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace trigrasp::experiment {

/// The columns of a trial row: the cell's six labels, the 1-based trial,
/// its seed, the three contact samples (empty without a grasp), the status
/// (ok, no_grasp, rejected), the verdict (analytic_fc and held are 0 or 1
/// when the status is ok), each direction's outcome (held_by_direction,
/// FormatHeldByDirection), a note, then the trial's metrics (from
/// quality_l1 on: TrialMetrics and ArmPlanMetrics, trial_metrics.hpp;
/// docs/experiments.md).
inline constexpr std::array<std::string_view, 31> kTrialColumns{"object",
                                                                "mu",
                                                                "method",
                                                                "position_error",
                                                                "magnitude",
                                                                "engine",
                                                                "trial",
                                                                "seed",
                                                                "s1",
                                                                "s2",
                                                                "s3",
                                                                "status",
                                                                "analytic_fc",
                                                                "held",
                                                                "held_directions",
                                                                "directions",
                                                                "max_displacement",
                                                                "max_rotation_deg",
                                                                "held_by_direction",
                                                                "note",
                                                                "quality_l1",
                                                                "quality_linf",
                                                                "critical_mu",
                                                                "mu_ratio",
                                                                "arc_distance_1",
                                                                "arc_distance_2",
                                                                "arc_distance_3",
                                                                "margin_q",
                                                                "plan_margin",
                                                                "shortest_region",
                                                                "shortest_arc"};

/// The first metric column: the metric columns are kTrialColumns from it on.
inline constexpr size_t kFirstMetricColumn = 20;
static_assert(kTrialColumns[kFirstMetricColumn] == "quality_l1");

/// The columns added to the schema after folders were committed (results/):
/// a trials.csv written before lacks them, and its readers take it (such a
/// field reads empty).
inline constexpr std::array<std::string_view, 12> kLaterTrialColumns{
    "held_by_direction", "quality_l1",     "quality_linf", "critical_mu", "mu_ratio",        "arc_distance_1",
    "arc_distance_2",    "arc_distance_3", "margin_q",     "plan_margin", "shortest_region", "shortest_arc"};

/// Whether a trials.csv may lack the column @p name (kLaterTrialColumns).
constexpr bool IsLaterTrialColumn(std::string_view name) {
  for (const std::string_view later : kLaterTrialColumns)
    if (later == name) return true;
  return false;
}

/// held_by_direction: one character per disturbance direction, in the
/// protocol's order (DisturbanceDirections), 'H' where that direction's run
/// held and 'x' where it did not (letters, so no reader takes the field for
/// a number); empty unless the status is ok.
inline constexpr char kDirectionHeld = 'H', kDirectionNotHeld = 'x';

template <class Bools>
std::string FormatHeldByDirection(const Bools& held) {
  std::string out;
  for (const bool h : held) out += h ? kDirectionHeld : kDirectionNotHeld;
  return out;
}

/// The place of the column @p name in a trial row (kTrialColumns.size()
/// for a name that is not a column; a compile-time constant for a literal).
constexpr size_t TrialColumn(std::string_view name) {
  size_t i = 0;
  while (i < kTrialColumns.size() && kTrialColumns[i] != name) ++i;
  return i;
}

/// The header line of trials.csv, with its newline; with @p earlier, the
/// header files had before the later columns (kLaterTrialColumns).
inline std::string TrialCsvHeader(bool earlier = false) {
  std::string header;
  for (const std::string_view name : kTrialColumns) {
    if (earlier && IsLaterTrialColumn(name)) continue;
    if (!header.empty()) header += ',';
    header += name;
  }
  return header + '\n';
}

}  // namespace trigrasp::experiment
