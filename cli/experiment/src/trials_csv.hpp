#pragma once
/// @file trials_csv.hpp
/// The one schema of trials.csv (and of the cell files, which hold the same
/// rows): its columns, in order. The runner writes the header from this
/// table and the report reads each row by column name through it.

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp::experiment {

/// The columns of a trial row: the cell's seven labels, the 1-based trial,
/// its seed, the three contact samples (empty without a grasp), the status
/// (ok, no_grasp, rejected), the verdict (analytic_fc and held are 0 or 1
/// when the status is ok) and a note.
inline constexpr std::array<std::string_view, 20> kTrialColumns{"object",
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
                                                                "note"};

/// The place of the column @p name in a trial row (kTrialColumns.size()
/// for a name that is not a column; a compile-time constant for a literal).
constexpr size_t TrialColumn(std::string_view name) {
  size_t i = 0;
  while (i < kTrialColumns.size() && kTrialColumns[i] != name) ++i;
  return i;
}

/// The cell's labels are the first columns of a row, up to the engine.
inline constexpr size_t kTrialLabelColumns = TrialColumn("engine") + 1;

/// Columns that files written before them lack, each with the value such a
/// file means: a folder run before the friction axis simulated the planned mu.
inline constexpr std::array<std::array<std::string_view, 2>, 1> kLaterTrialColumns{{{"friction_error", "0"}}};

/// The value a file without the column @p name means, for a column of
/// kLaterTrialColumns; nullopt for any other.
constexpr std::optional<std::string_view> LaterTrialColumnValue(std::string_view name) {
  for (const auto& c : kLaterTrialColumns)
    if (c[0] == name) return c[1];
  return std::nullopt;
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

/// The rows @p rows (whole lines) of a file whose header line is @p header
/// (with its newline) in the columns of kTrialColumns: rows of the current
/// header as they are; rows of a header that lacks only kLaterTrialColumns
/// with those columns' values inserted. Empty when @p header is neither.
inline std::optional<std::string> RowsInTrialColumns(const std::string& header, const std::string& rows) {
  if (header == TrialCsvHeader()) return rows;
  // The header without the later columns.
  std::string legacy;
  for (const std::string_view name : kTrialColumns) {
    if (!LaterTrialColumnValue(name)) legacy += (legacy.empty() ? "" : ",") + std::string(name);
  }
  if (header != legacy + '\n') return std::nullopt;
  std::string out;
  out.reserve(rows.size() + rows.size() / 8);
  for (size_t at = 0; at < rows.size();) {
    const size_t end = std::min(rows.find('\n', at), rows.size());
    std::vector<std::string_view> fields;  // the line's, in the legacy order
    for (size_t p = at;;) {
      const size_t comma = std::min(rows.find(',', p), end);
      fields.emplace_back(rows.data() + p, comma - p);
      if (comma == end) break;
      p = comma + 1;
    }
    // Every column in the current order; a row short of fields stays short (readers refuse it).
    std::string line;
    size_t next = 0;
    for (size_t i = 0; i < kTrialColumns.size() && next < fields.size(); ++i) {
      const std::optional<std::string_view> later = LaterTrialColumnValue(kTrialColumns[i]);
      line += (i ? "," : "") + std::string(later ? *later : fields[next++]);
    }
    for (; next < fields.size(); ++next) line += "," + std::string(fields[next]);
    out += line + '\n';
    at = end + 1;
  }
  return out;
}

}  // namespace trigrasp::experiment
