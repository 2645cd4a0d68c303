#pragma once
/// @file cell_file.hpp
/// The cell-file format inside the experiment library (runner.cpp runs,
/// merge.cpp merges, cell_file.cpp reads and writes): a trial row of
/// trials.csv and of a cell file, the row counting and the reading of
/// trials.csv back by cell. The public half (FormatCellFile, CheckCellFile,
/// AssembleTrials, ReadShardMarker, CheckFolderAgreement) is in runner.hpp.

#include "trials_csv.hpp"

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/runner.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace trigrasp::experiment {

/// The header line of trials.csv and of every cell file (the schema).
inline const std::string kTrialHeader = TrialCsvHeader();
/// The header of the current format before the sweep's columns
/// (kSweepColumns): its rows are resumed (RowsByCell).
inline const std::string kTrialHeaderWithoutSweep = TrialCsvHeader(kSweepColumns);

/// The wall times of a run (Table I's planning time), beside trials.csv:
/// not part of the outputs that are the same from run to run.
inline constexpr const char* kTimingFile = "timing.json";

/// The first columns of a trial row, the cell's labels (kLabelColumnCount),
/// with the comma after them.
std::string LabelColumns(const CellLabels& l);

/// One trial row (with its newline) of the cell labelled @p l: trial
/// @p trial (0-based), its seed, the contact positions @p s (none: no
/// grasp), the outcome and the metric fields @p metric_fields (MetricFields,
/// trial_metrics.hpp: each preceded by its comma).
std::string TrialRow(const CellLabels& l, int trial, std::uint64_t seed, const std::optional<std::array<double, 3>>& s,
                     const TrialOutcome& t, const std::string& metric_fields);

/// The number of lines (newlines) of @p text.
long long CountLines(const std::string& text);

/// Why the rows of one cell (labels @p l) are not the @p trials trials of a
/// run of seed @p seed: "" when trial t + 1 is row t and carries its seed
/// CellTrialSeed(seed, l, t); else e.g. "the seeds of another run".
std::string RowsProblem(const std::string& rows, std::uint64_t seed, const CellLabels& l, int trials);

/// The rows of trials.csv text by their label columns (LabelColumns), in
/// order, in the current columns; empty when the text does not start with
/// the trials header (or, with @p earlier_too, the header of a file written
/// before some of the later columns, whose rows get those columns' values,
/// RowsInTrialColumns, and are read for their labels, trial and seed only).
std::map<std::string, std::string> RowsByCell(const std::string& csv, bool earlier_too = false);

}  // namespace trigrasp::experiment
