#pragma once
/// @file report.hpp
/// Everything an experiment folder shows, re-rendered from its files alone
/// (trials.csv, experiment.json, planning.json) without running anything:
/// the summary (CSV and JSON), Table I (planner results beside the paper's)
/// and Table II (held rates) in Markdown and LaTeX, and SVG plots.

#include "trigrasp/experiment/matrix.hpp"

#include <string>
#include <utility>
#include <vector>

namespace trigrasp::experiment {

/// Held rate of one cell, under the cell's labels as printed in trials.csv.
/// Invariant: held <= valid <= trials; rate and the Wilson 95% interval are
/// over the valid trials (0 and [0, 1] when none).
struct SummaryRow : CellLabels {
  long long trials = 0;       ///< Rows of the cell.
  long long valid = 0;        ///< Trials that ran (status ok).
  long long held = 0;         ///< Of those, held.
  long long analytic_fc = 0;  ///< Of those, force closure at the simulated contacts.
  long long agree = 0;        ///< Of those, held == analytic_fc.
  long long no_grasp = 0;     ///< The method had no grasp.
  long long rejected = 0;     ///< The protocol rejected the contacts.
  double rate = 0.0;          ///< held / valid.
  double ci_low = 0.0;        ///< Wilson 95% lower bound.
  double ci_high = 1.0;       ///< Wilson 95% upper bound.
};

/// Summarizes trials.csv text, one row per cell in order of first
/// appearance. Throws InputError "SOURCE:LINE: problem" for a malformed row.
std::vector<SummaryRow> SummarizeTrials(const std::string& csv_text, const std::string& source);

/// SummarizeTrials of DIR/trials.csv.
std::vector<SummaryRow> SummarizeFolder(const std::string& dir);

/// What WriteReport rendered.
struct ReportInfo {
  int cells_in_matrix = 0;           ///< Cells listed in experiment.json.
  std::vector<std::string> missing;  ///< Of those, the ids with no rows in trials.csv.
};

/// The files a report is rendered from, as text, each with the name
/// messages give it.
struct ReportSources {
  std::string meta_text, meta_source;          ///< experiment.json.
  std::string planning_text, planning_source;  ///< planning.json.
  std::string trials_text, trials_source;      ///< trials.csv.
  std::string timing_text, timing_source;      ///< timing.json; empty text when the run did not time planning.
};

/// A rendered report: what WriteReport writes, in memory.
struct Report {
  ReportInfo info;                                         ///< What it shows.
  std::vector<std::pair<std::string, std::string>> files;  ///< Path relative to the folder, content.
};

/// Renders the report of WriteReport without writing anything. Throws
/// InputError "SOURCE: problem" when experiment.json, planning.json or
/// timing.json is not valid JSON or lacks a field the report reads (or
/// holds one of the wrong type), when a cell label cannot be part of a
/// plot's file name, or for a malformed trials row.
Report RenderReport(const ReportSources& sources);

/// Reads DIR/trials.csv, DIR/experiment.json, DIR/planning.json and, when
/// present, DIR/timing.json, and
/// writes summary.csv, summary.json, table1.md, table1.tex, table2.md,
/// table2.tex and plots/*.svg into DIR. When cells of the matrix have no
/// rows the report is partial: every table caption, plot title and the
/// summary JSON say so, and Table II shows such cells as "missing" ("-" is
/// reserved for combinations that do not apply). Throws InputError for a
/// folder that is not an experiment output, before writing anything
/// (RenderReport).
ReportInfo WriteReport(const std::string& dir);

/// WriteReport, returning the whole report it wrote (each file's text), so
/// that a caller shows a table without reading it back.
Report WriteReportFiles(const std::string& dir);

}  // namespace trigrasp::experiment
