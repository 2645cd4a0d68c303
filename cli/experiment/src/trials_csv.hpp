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
/// when the status is ok), each direction's outcome (held_by_direction,
/// FormatHeldByDirection) and a note.
inline constexpr std::array<std::string_view, 20> kTrialColumns{"object",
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
                                                                "note"};

/// The columns added to the schema after folders were committed (results/):
/// a trials.csv written before lacks them, and its readers take it (such a
/// field reads empty).
inline constexpr std::array<std::string_view, 1> kLaterTrialColumns{"held_by_direction"};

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
  /// Whether column @p name is there.
  bool Has(std::string_view name) const { return std::find(names_.begin(), names_.end(), name) != names_.end(); }
  /// The field of @p row (of size() fields) in column @p name (Of); empty
  /// for a later column (kLaterTrialColumns) that the file lacks.
  const std::string& At(const std::vector<std::string>& row, std::string_view name, const std::string& where) const {
    static const std::string kAbsent;
    if (IsLaterTrialColumn(name) && !Has(name)) return kAbsent;
    return row[Of(name, where)];
  }
  /// Throws InputError "WHERE: not a trials header (no column NAME)" unless
  /// every column of kTrialColumns is there (a later column,
  /// kLaterTrialColumns, may be missing: a file written before it).
  void RequireTrialColumns(const std::string& where) const {
    for (const std::string_view name : kTrialColumns) {
      if (!IsLaterTrialColumn(name) && !Has(name)) {
        throw InputError(where + ": not a trials header (no column " + std::string(name) + ")");
      }
    }
  }

 private:
  std::vector<std::string> names_;
};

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
