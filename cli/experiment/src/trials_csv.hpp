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
/// when the status is ok) and a note.
inline constexpr std::array<std::string_view, 19> kTrialColumns{"object",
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
                                                                "note"};

/// The place of the column @p name in a trial row (kTrialColumns.size()
/// for a name that is not a column; a compile-time constant for a literal).
constexpr size_t TrialColumn(std::string_view name) {
  size_t i = 0;
  while (i < kTrialColumns.size() && kTrialColumns[i] != name) ++i;
  return i;
}

/// The header line of trials.csv, with its newline.
inline std::string TrialCsvHeader() {
  std::string header;
  for (const std::string_view name : kTrialColumns) {
    if (!header.empty()) header += ',';
    header += name;
  }
  return header + '\n';
}

}  // namespace trigrasp::experiment
