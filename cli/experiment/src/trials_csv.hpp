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
/// when the status is ok), a note, then the metric columns
/// (kMetricColumns, trial_metrics.hpp; docs/experiments.md).
inline constexpr std::array<std::string_view, 30> kTrialColumns{"object",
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

/// The metric columns of a trial row (TrialMetrics and ArmPlanMetrics,
/// trial_metrics.hpp): the trailing columns of kTrialColumns from
/// quality_l1 on. Folders written before them lack them; their readers
/// require every other column only.
inline constexpr size_t kFirstMetricColumn = 19;
static_assert(kTrialColumns[kFirstMetricColumn] == "quality_l1");

/// Whether the column @p name is one of the metric columns.
constexpr bool IsMetricColumn(std::string_view name) {
  for (size_t i = kFirstMetricColumn; i < kTrialColumns.size(); ++i)
    if (kTrialColumns[i] == name) return true;
  return false;
}

/// The place of the column @p name in a trial row (kTrialColumns.size()
/// for a name that is not a column; a compile-time constant for a literal).
constexpr size_t TrialColumn(std::string_view name) {
  size_t i = 0;
  while (i < kTrialColumns.size() && kTrialColumns[i] != name) ++i;
  return i;
}

/// The header line of trials.csv, with its newline: of its first
/// @p columns columns (all by default; kFirstMetricColumn: the header of
/// folders written before the metric columns).
inline std::string TrialCsvHeader(size_t columns = kTrialColumns.size()) {
  std::string header;
  for (size_t i = 0; i < columns && i < kTrialColumns.size(); ++i) {
    if (!header.empty()) header += ',';
    header += kTrialColumns[i];
  }
  return header + '\n';
}

}  // namespace trigrasp::experiment
