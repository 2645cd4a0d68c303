#pragma once
/// @file trials_csv.hpp
/// The one schema of trials.csv (and of the cell files, which hold the same
/// rows): its columns, in order. The runner writes the header from this
/// table and the report reads each row by column name through it.

#include "json_text.hpp"

#include "trigrasp/support/input_error.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp::experiment {

/// The columns of a trial row: the cell's seven labels, the 1-based trial,
/// its seed, the three contact samples (empty without a grasp), the status
/// (ok, no_grasp, rejected), the verdict (analytic_fc and held are 0 or 1
/// when the status is ok), each direction's outcome (held_by_direction,
/// FormatHeldByDirection), with a sweep ([sweep]) the breaking magnitudes
/// (the weakest direction's, and each direction's:
/// FormatBreakingColumns), a note, then the trial's metrics (from
/// quality_l1 on: TrialMetrics and ArmPlanMetrics, trial_metrics.hpp;
/// docs/experiments.md).
inline constexpr std::array<std::string_view, 34> kTrialColumns{"object",
                                                                "mu",
                                                                "method",
                                                                "position_error",
                                                                "friction_error",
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
                                                                "breaking_magnitude",
                                                                "breaking_by_direction",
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
inline constexpr size_t kFirstMetricColumn = 23;
static_assert(kTrialColumns[kFirstMetricColumn] == "quality_l1");

/// The columns added to the schema after folders were committed (results/):
/// a trials.csv written before lacks them, and its readers take it, each
/// such field reading as the column's value here (friction_error: 0, the
/// planned mu was simulated; held_by_direction, the breaking magnitudes
/// and the metric columns: empty, unknown or not swept).
inline constexpr std::array<std::array<std::string_view, 2>, 15> kLaterTrialColumns{{{"held_by_direction", ""},
                                                                                     {"breaking_magnitude", ""},
                                                                                     {"breaking_by_direction", ""},
                                                                                     {"friction_error", "0"},
                                                                                     {"quality_l1", ""},
                                                                                     {"quality_linf", ""},
                                                                                     {"critical_mu", ""},
                                                                                     {"mu_ratio", ""},
                                                                                     {"arc_distance_1", ""},
                                                                                     {"arc_distance_2", ""},
                                                                                     {"arc_distance_3", ""},
                                                                                     {"margin_q", ""},
                                                                                     {"plan_margin", ""},
                                                                                     {"shortest_region", ""},
                                                                                     {"shortest_arc", ""}}};

/// What a file without the column @p name means, for a column of
/// kLaterTrialColumns; nullopt for any other.
constexpr std::optional<std::string_view> LaterTrialColumnValue(std::string_view name) {
  for (const auto& later : kLaterTrialColumns)
    if (later[0] == name) return later[1];
  return std::nullopt;
}

/// Whether a trials.csv may lack the column @p name (kLaterTrialColumns).
constexpr bool IsLaterTrialColumn(std::string_view name) { return LaterTrialColumnValue(name).has_value(); }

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

/// The later columns a file of the current format may lack: a row without
/// them means no sweep, as a run of the same fingerprint would write it
/// ([sweep] is part of the fingerprint), so such a folder is resumed, not
/// run again (RowsByCell).
inline constexpr std::array<std::string_view, 2> kSweepColumns{"breaking_magnitude", "breaking_by_direction"};

/// breaking_by_direction: each direction's breaking magnitude (relative to
/// F, 6 significant digits), in the protocol's order, separated by ';';
/// breaking_magnitude is the smallest of them (the weakest direction).
/// Both empty without a sweep.
inline constexpr char kBreakingSeparator = ';';

/// The two fields, breaking_magnitude then breaking_by_direction, with the
/// comma between them.
inline std::string FormatBreakingColumns(const std::vector<double>& breaking) {
  if (breaking.empty()) return ",";
  std::string by;
  for (const double b : breaking) by += (by.empty() ? "" : std::string(1, kBreakingSeparator)) + Printf("%.6g", b);
  return Printf("%.6g", *std::min_element(breaking.begin(), breaking.end())) + ',' + by;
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
static_assert(kLabelColumnCount == 7 && kTrialColumns[0] == "object" && kTrialColumns[6] == "engine");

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
  /// The field of @p row (of size() fields) in column @p name (Of); for a
  /// later column (kLaterTrialColumns) that the file lacks, the value such
  /// a file means (LaterTrialColumnValue).
  std::string At(const std::vector<std::string>& row, std::string_view name, const std::string& where) const {
    if (!Has(name))
      if (const std::optional<std::string_view> value = LaterTrialColumnValue(name)) return std::string(*value);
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

/// The header line of trials.csv, with its newline; without the columns
/// @p left_out (a header an earlier build wrote).
inline std::string TrialCsvHeader(std::span<const std::string_view> left_out = {}) {
  std::string header;
  for (const std::string_view name : kTrialColumns) {
    if (std::find(left_out.begin(), left_out.end(), name) != left_out.end()) continue;
    if (!header.empty()) header += ',';
    header += name;
  }
  return header + '\n';
}

/// The rows @p rows (whole lines) of a file whose header line is @p header
/// (with its newline) in the columns of kTrialColumns: rows of the current
/// header as they are; rows of a header that lacks some of the
/// kLaterTrialColumns (and has the others in order) with each missing
/// column's value inserted. nullopt when @p header is neither.
inline std::optional<std::string> RowsInTrialColumns(const std::string& header, const std::string& rows) {
  if (header == TrialCsvHeader()) return rows;
  // The file's columns, and which of the schema's it lacks.
  std::vector<std::string_view> names;
  for (size_t p = 0; p < header.size();) {
    const size_t end = std::min(header.find_first_of(",\n", p), header.size());
    names.emplace_back(header.data() + p, end - p);
    p = end + 1;
  }
  std::vector<bool> absent(kTrialColumns.size(), false);
  size_t next = 0;
  for (size_t i = 0; i < kTrialColumns.size(); ++i) {
    if (next < names.size() && names[next] == kTrialColumns[i]) {
      ++next;
    } else if (IsLaterTrialColumn(kTrialColumns[i])) {
      absent[i] = true;
    } else {
      return std::nullopt;
    }
  }
  if (next != names.size() || header.empty() || header.back() != '\n') return std::nullopt;
  std::string out;
  out.reserve(rows.size() + rows.size() / 8);
  for (size_t at = 0; at < rows.size();) {
    const size_t end = std::min(rows.find('\n', at), rows.size());
    std::vector<std::string_view> fields;  // the line's, in the file's order
    for (size_t p = at;;) {
      const size_t comma = std::min(rows.find(',', p), end);
      fields.emplace_back(rows.data() + p, comma - p);
      if (comma == end) break;
      p = comma + 1;
    }
    // Every column in the current order; a row short of fields stays short (readers refuse it).
    std::string line;
    size_t field = 0;
    for (size_t i = 0; i < kTrialColumns.size() && field < fields.size(); ++i) {
      line += (i ? "," : "") + std::string(absent[i] ? *LaterTrialColumnValue(kTrialColumns[i]) : fields[field++]);
    }
    for (; field < fields.size(); ++field) line += "," + std::string(fields[field]);
    out += line + '\n';
    at = end + 1;
  }
  return out;
}

}  // namespace trigrasp::experiment
