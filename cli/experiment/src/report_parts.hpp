#pragma once
/// @file report_parts.hpp
/// The parts of an experiment folder's report (report.hpp), shared by the
/// files that render it: the readers of experiment.json and timing.json
/// (report_readers.cpp), the LaTeX tables (report_tables.cpp), the SVG plots
/// (report_figures.cpp) and the analysis across cells (report_analysis.cpp).
/// report.cpp puts them together.

#include "trials_csv.hpp"
#include "trigrasp/experiment/report.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace trigrasp::experiment::report_parts {

using json = nlohmann::ordered_json;

/// Adds @p text as the report file @p file.
inline void Emit(Report& report, std::string file, std::string text) {
  report.files.emplace_back(std::move(file), std::move(text));
}

/// "object|mu|method|error|friction|magnitude|engine": a cell's key in maps by cell.
std::string CellKey(const CellLabels& labels);

/// A number label of experiment.json ("0.01") as a double.
double Num(const std::string& s);

// ---- readers (report_readers.cpp) ----

// What the report takes from experiment.json, read once so that a missing or
// mistyped field is reported against that file.
// Its implicit move is noexcept; clang-tidy 14 follows nlohmann::json's noexcept move
// into a constructor branch that throws and is never taken there.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct MetaView {
  struct CellEntry {
    CellLabels key;
    std::string id;
  };
  struct PaperObject {
    std::string name, label;
    bool same = true;                                   // the paper's object is ours
    std::vector<std::array<std::string, 6>> published;  // cell i, cell j, I, J, K, shortest
  };
  std::vector<CellEntry> cells;
  json summary;  // the fields summary.json repeats
  std::vector<PaperObject> objects;
  std::string planner;                // method, "" when not recorded
  std::vector<std::string> planners;  // every planner planned ([planner] planners), empty when not recorded
  std::map<std::string, std::string> arm_planner;  // method name -> its planner ("" for none)
  std::string protocol_text;                       // every protocol parameter, "key=value, ..."
  std::uint64_t seed = 0;
  int trials_per_cell = 0;
  std::string versions;  // "box2d 2.4.1, bullet 3.24"
  double plot_magnitude = 0.0, plot_error = 0.0;
  std::vector<std::string> errors, magnitudes, methods, mus, engine_names;
  std::vector<std::string> frictions;  // the friction errors; {"0"} without the axis
  bool friction_axis = false;          // the matrix has the friction_error axis (its tables show it)
};

/// Reads trials.csv @p text (named @p source in messages): @p header gets
/// the header's columns (every column of the schema but a later one there,
/// else InputError "SOURCE:LINE: not a trials header ...") and returns false
/// to stop; @p row gets each row's fields, as many as the header's, and
/// "SOURCE:LINE". Comment and empty lines are skipped; InputError for a
/// row of another length or text without a header. False when @p header
/// stopped the reading.
bool ForEachTrialRow(
    const std::string& text, const std::string& source, const std::function<bool(const CsvColumns&)>& header,
    const std::function<void(const CsvColumns&, const std::vector<std::string>&, const std::string&)>& row);

/// The MetaView of experiment.json @p meta; throws InputError naming @p source.
MetaView ReadMeta(const json& meta, const std::string& source);

/// Planning times by "object|mu|planner" from timing.json text, when the
/// run measured them (rows without a planner are of @p planner's).
std::map<std::string, double> ReadPlanningTimes(const std::string& text, const std::string& source,
                                                const std::string& planner);

// ---- tables (report_tables.cpp) ----

/// "0.95 [0.76, 0.99] (19/20)", or "n/a (no grasp)". In LaTeX the rate over
/// its interval, and the valid trials only when fewer than the cell's.
std::string RateText(const SummaryRow& r, bool latex);

/// @p s with LaTeX's special characters _ & % # escaped.
std::string Latex(const std::string& s);

/// "12.3 ms" below a second, else "1.23 s".
std::string SecondsText(double s);

/// A LaTeX table a paper can use (booktabs): one float, a caption, groups of
/// rows each under a spanning title row, optional notes under the tabular.
/// Cells are LaTeX already.
struct LatexFloat {
  std::string caption;            ///< LaTeX.
  std::string label;              ///< \label key.
  std::string columns;            ///< tabular column spec.
  std::vector<std::string> head;  ///< Header lines, each ending in "\\" (and rules).
  struct Group {
    std::string title;  ///< Spanning title row (LaTeX).
    std::vector<std::vector<std::string>> rows;
  };
  std::vector<Group> groups;
  std::vector<std::string> notes;  ///< Paragraphs under the tabular (LaTeX).
};

/// The float @p t, its title rows spanning @p ncols columns.
std::string Render(const LatexFloat& t, int ncols);

// ---- figures (report_figures.cpp): SVG line plots with Wilson interval bars ----

/// A method's color: its place in the matrix's list, in the Dark2 palette.
std::string MethodColor(const std::vector<std::string>& methods, const std::string& m);

struct PlotPoint {
  double x = 0.0, rate = 0.0, lo = 0.0, hi = 1.0;
};
struct PlotSeries {
  std::string name;
  std::string color;
  std::vector<PlotPoint> points;
  bool band = false;    // one value drawn as a horizontal line with its interval as a band
  bool markers = true;  // a dot and an interval bar at each point (false: the line only)
};

/// One plot panel of a figure of panels.
struct Panel {
  std::string title;
  std::vector<PlotSeries> series;
};

/// One panel with its legend to the right.
std::string LinePlotSvg(const std::string& title, const std::string& xlabel, const std::vector<double>& xticks,
                        const std::vector<PlotSeries>& series);

/// Panels in a grid of @p columns (row-major), one x axis and one legend
/// (the first row's last panel's) for all, a dotted line at @p reference;
/// @p tick_labels, when given, label the x ticks.
/// @p ylabel titles the y axis (of [0, 1]); @p diagonal draws a dotted
/// line from (x0, 0) to (x1, 1), x0 and x1 the first and last x tick (the
/// chance line of a ROC plot).
std::string PanelPlotSvg(const std::string& title, const std::string& xlabel, const std::vector<double>& xticks,
                         const std::vector<Panel>& panels, int columns, double reference,
                         const std::vector<std::string>& tick_labels,
                         const std::string& ylabel = "held rate (Wilson 95% interval)", bool diagonal = false);

// ---- analysis (report_analysis.cpp) ----

// ---- metrics (report_metrics.cpp) ----

/// metrics.md, plots/metrics_roc.svg and plots/metrics_calibration.svg:
/// the AUC of each trial metric as a predictor of held, per engine and mu,
/// from the trials.csv text @p trials_text (@p source for messages); nothing
/// when it lacks the metric columns (a folder written before them).
/// @p partial is "" or the partial-report note.
void RenderMetrics(const MetaView& meta, const std::string& trials_text, const std::string& source,
                   const std::string& partial, Report& report);

/// The analysis across cells: thresholds.md, appendix.md, pairwise.md,
/// analysis.json and plots/pooled_rate_vs_error.svg, added to @p report.
/// @p partial is "" or the partial-report note.
void RenderAnalysis(const MetaView& meta, const json& planning, const std::string& planning_source,
                    const std::vector<SummaryRow>& rows, const std::string& partial, Report& report);

}  // namespace trigrasp::experiment::report_parts
