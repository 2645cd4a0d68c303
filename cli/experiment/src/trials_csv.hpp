#pragma once
/// @file trials_csv.hpp
/// The one schema of trials.csv (and of the cell files, which hold the same
/// rows): its columns, in order. The runner writes the header from this
/// table and the report reads each row by column name through it.

#include "json_text.hpp"

#include "trigrasp/support/input_error.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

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

/// The number of label columns that start a trial row (the cell's labels,
/// CellLabels' fields in order): the columns before "trial".
inline constexpr size_t kLabelColumnCount = TrialColumn("trial");
static_assert(kLabelColumnCount == 6 && kTrialColumns[0] == "object" && kTrialColumns[5] == "engine");

/// Where each column of a CSV header is, by name: the one reader of a
/// trials.csv header (the report's and the gate's), and of a baseline's
/// column list (a subset of kTrialColumns).
class CsvColumns {
 public:
  CsvColumns() = default;
  /// The columns of @p header, a line of names separated by commas.
  explicit CsvColumns(const std::string& header) : names_(Split(header, ',')) {}
  /// The number of columns.
  size_t size() const { return names_.size(); }
  /// The place of column @p name; throws InputError "WHERE: no column 'NAME'".
  size_t Of(std::string_view name, const std::string& where) const {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) throw InputError(where + ": no column '" + std::string(name) + "'");
    return static_cast<size_t>(it - names_.begin());
  }
  /// The field of @p row (of size() fields) in column @p name (Of).
  const std::string& At(const std::vector<std::string>& row, std::string_view name, const std::string& where) const {
    return row[Of(name, where)];
  }
  /// Throws InputError "WHERE: not a trials header (no column NAME)" unless
  /// every column of kTrialColumns is there.
  void RequireTrialColumns(const std::string& where) const {
    for (const std::string_view name : kTrialColumns) {
      if (std::find(names_.begin(), names_.end(), name) == names_.end()) {
        throw InputError(where + ": not a trials header (no column " + std::string(name) + ")");
      }
    }
  }

 private:
  std::vector<std::string> names_;
};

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
