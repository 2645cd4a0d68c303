#include "trigrasp/experiment/report.hpp"

#include "json_text.hpp"

#include "trigrasp/experiment/analysis.hpp"
#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/svg_writer.hpp"
#include "trigrasp/planner/text.hpp"
#include "trigrasp/sim/statistics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace trigrasp::experiment {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// What a missing file of an output folder says.
constexpr const char* kNotAnOutput = "read (not an experiment output folder?)";

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string CellKey(const SummaryRow& r) {
  return r.object + "|" + r.mu + "|" + r.method + "|" + r.position_error + "|" + r.magnitude + "|" + r.engine;
}

// "0.95 [0.76, 0.99] (19/20)", or "n/a (no grasp)". In LaTeX the rate over
// its interval, and the valid trials only when fewer than the cell's.
std::string RateText(const SummaryRow& r, bool latex) {
  if (r.valid == 0) return r.no_grasp > 0 ? "n/a (no grasp)" : "n/a";
  if (latex) {
    return "\\begin{tabular}[t]{@{}c@{}}$" + Printf("%.2f", r.rate) + "$\\\\[-2pt]{\\tiny[" + Printf("%.2f", r.ci_low) +
           ", " + Printf("%.2f", r.ci_high) + "]}" +
           (r.valid < r.trials ? "\\\\[-3pt]{\\tiny $n=" + std::to_string(r.valid) + "$}" : "") + "\\end{tabular}";
  }
  return Printf("%.2f", r.rate) + " [" + Printf("%.2f", r.ci_low) + ", " + Printf("%.2f", r.ci_high) + "] (" +
         std::to_string(r.held) + "/" + std::to_string(r.valid) + ")";
}

std::string Latex(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '_' || c == '&' || c == '%' || c == '#') o += '\\';
    o += c;
  }
  return o;
}

// A method's color: its place in the matrix's list, in the Dark2 palette.
std::string MethodColor(const std::vector<std::string>& methods, const std::string& m) {
  static const char* const kPalette[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                         "#66a61e", "#e6ab02", "#a6761d", "#666666"};
  const size_t k = static_cast<size_t>(std::find(methods.begin(), methods.end(), m) - methods.begin());
  return kPalette[k % (sizeof kPalette / sizeof kPalette[0])];
}

// A table as rows of cells; rendered to Markdown or LaTeX.
struct TextTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::string Markdown(const TextTable& t) {
  std::ostringstream o;
  o << "**" << t.caption << "**\n\n|";
  for (const auto& h : t.header) o << ' ' << h << " |";
  o << "\n|";
  for (size_t i = 0; i < t.header.size(); ++i) o << (i == 0 ? " :-- |" : " --: |");
  o << "\n";
  for (const auto& r : t.rows) {
    o << "|";
    for (const auto& c : r) o << ' ' << c << " |";
    o << "\n";
  }
  o << "\n";
  return o.str();
}

// A LaTeX table a paper can use (booktabs): one float, a caption, groups of
// rows each under a spanning title row, optional notes under the tabular.
// Cells are LaTeX already.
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

std::string Render(const LatexFloat& t, int ncols) {
  std::ostringstream o;
  o << "% Needs \\usepackage{booktabs}.\n\\begin{table*}[t]\n\\centering\n\\caption{" << t.caption << "}\n\\label{"
    << t.label << "}\n\\scriptsize\n\\setlength{\\tabcolsep}{2.5pt}\n\\begin{tabular}{" << t.columns
    << "}\n\\toprule\n";
  for (const auto& h : t.head) o << h << "\n";
  for (const auto& group : t.groups) {
    o << "\\midrule\n\\multicolumn{" << ncols << "}{@{}l}{" << group.title << "} \\\\\n";
    for (const auto& r : group.rows) {
      for (size_t i = 0; i < r.size(); ++i) o << (i ? " & " : "") << r[i];
      o << " \\\\\n";
    }
  }
  o << "\\bottomrule\n\\end{tabular}\n";
  for (const auto& n : t.notes) o << "\n\\smallskip\n{\\footnotesize\\raggedright " << n << "\\par}\n";
  o << "\\end{table*}\n";
  return o.str();
}

// ---- SVG line plots with Wilson interval bars ----

struct PlotPoint {
  double x = 0.0, rate = 0.0, lo = 0.0, hi = 1.0;
};
struct PlotSeries {
  std::string name;
  std::string color;
  std::vector<PlotPoint> points;
  bool band = false;  // one value drawn as a horizontal line with its interval as a band
};

std::string F2(double v) { return SvgWriter::TwoDecimals(v); }

// One plot panel in the rectangle (left, top, pw, ph): grid, ticks, axes
// labels, the series with Wilson interval bars, dodged sideways so bars do
// not hide each other, and the legend to the right when @p legend. A
// horizontal dotted line marks @p reference when it is in [0, 1];
// @p tick_labels, when given, label the x ticks.
void DrawPanel(SvgWriter& o, double left, double top, double pw, double ph, const std::string& title,
               const std::string& xlabel, const std::vector<double>& xticks, const std::vector<PlotSeries>& series,
               bool legend, double reference = -1.0, const std::vector<std::string>& tick_labels = {}) {
  double xmin = xticks.empty() ? 0.0 : *std::min_element(xticks.begin(), xticks.end());
  double xmax = xticks.empty() ? 1.0 : *std::max_element(xticks.begin(), xticks.end());
  if (!(xmax > xmin)) {
    xmin -= 0.5 * (std::abs(xmin) > 0 ? std::abs(xmin) : 1.0);
    xmax += 0.5 * (std::abs(xmax) > 0 ? std::abs(xmax) : 1.0);
  }
  const double pad = 0.06 * (xmax - xmin);
  xmin -= pad;
  xmax += pad;
  auto X = [&](double x) { return left + (x - xmin) / (xmax - xmin) * pw; };
  auto Y = [&](double y) { return top + (1.0 - y) * ph; };
  o.Text(left + pw / 2, top - 26, title, "text-anchor=\"middle\" font-size=\"14\"");
  // Axes, grid and ticks.
  for (int k = 0; k <= 5; ++k) {
    const double y = k / 5.0;
    o.Line(left, Y(y), left + pw, Y(y), "stroke=\"#dddddd\"");
    o.Text(left - 8, Y(y) + 4, Fixed(y, 1), "text-anchor=\"end\"");
  }
  if (reference >= 0.0 && reference <= 1.0) {
    o.Line(left, Y(reference), left + pw, Y(reference), "stroke=\"#888888\" stroke-dasharray=\"2 3\"");
  }
  for (size_t k = 0; k < xticks.size(); ++k) {
    const double x = xticks[k];
    o.Line(X(x), top + ph, X(x), top + ph + 5, "stroke=\"black\"");
    o.Text(X(x), top + ph + 20, k < tick_labels.size() ? tick_labels[k] : Significant(x, 6), "text-anchor=\"middle\"");
  }
  o.Rect(left, top, pw, ph, "fill=\"none\" stroke=\"black\"");
  o.Text(left + pw / 2, top + ph + 45, xlabel, "text-anchor=\"middle\"");
  o.Text(left - 52, top + ph / 2, "held rate (Wilson 95% interval)",
         "text-anchor=\"middle\" transform=\"rotate(-90 " + F2(left - 52) + " " + F2(top + ph / 2) + ")\"");
  const double dodge = 6.0;
  int drawn = 0;
  for (size_t si = 0; si < series.size(); ++si) {
    const PlotSeries& s = series[si];
    o.Open("g", {{"id", EscapeXml("series-" + s.name)}, {"stroke", s.color}, {"fill", s.color}});
    if (s.band && !s.points.empty()) {
      const PlotPoint& p = s.points.front();
      o.Rect(left, Y(p.hi), pw, Y(p.lo) - Y(p.hi), "fill-opacity=\"0.15\" stroke=\"none\"");
      o.Line(left, Y(p.rate), left + pw, Y(p.rate), "stroke-width=\"2\" stroke-dasharray=\"6 4\"");
    } else {
      const double off = (static_cast<double>(drawn) - 0.5 * static_cast<double>(series.size() - 1)) * dodge;
      ++drawn;
      std::string path;
      for (size_t k = 0; k < s.points.size(); ++k) {
        const PlotPoint& p = s.points[k];
        path += (k ? " L " : "M ") + F2(X(p.x) + off) + " " + F2(Y(p.rate));
      }
      if (s.points.size() > 1) o.Element("path", {{"d", path}}, "fill=\"none\" stroke-width=\"2\"");
      for (const PlotPoint& p : s.points) {
        const double x = X(p.x) + off;
        o.Line(x, Y(p.lo), x, Y(p.hi), "stroke-width=\"1.5\"");
        o.Line(x - 4, Y(p.lo), x + 4, Y(p.lo));
        o.Line(x - 4, Y(p.hi), x + 4, Y(p.hi));
        o.Circle(x, Y(p.rate), "r=\"3.5\"");
      }
    }
    o.Close("g");
    if (!legend) continue;
    const double ly = top + 10 + 22.0 * static_cast<double>(si);
    o.Line(left + pw + 15, ly, left + pw + 40, ly,
           "stroke=\"" + s.color + "\" stroke-width=\"2\"" + (s.band ? " stroke-dasharray=\"6 4\"" : ""));
    o.Text(left + pw + 46, ly + 4, s.name);
  }
}

void BeginPlot(SvgWriter& o, double w, double h) {
  o.Begin(w, h, true, "font-family=\"sans-serif\" font-size=\"12\"");
  o.Element("rect", {{"width", F2(w)}, {"height", F2(h)}}, "fill=\"white\"");
}

std::string LinePlotSvg(const std::string& title, const std::string& xlabel, const std::vector<double>& xticks,
                        const std::vector<PlotSeries>& series) {
  const double W = 720, H = 440, left = 70, right = 200, top = 50, bottom = 60;
  SvgWriter o;
  BeginPlot(o, W, H);
  DrawPanel(o, left, top, W - left - right, H - top - bottom, title, xlabel, xticks, series, true);
  o.Close("svg");
  return o.str();
}

// One plot panel of a figure of panels.
struct Panel {
  std::string title;
  std::vector<PlotSeries> series;
};

// Panels in a grid of @p columns (row-major), one x axis and one legend
// (the first row's last panel's) for all, a dotted line at @p reference;
// @p tick_labels, when given, label the x ticks.
std::string PanelPlotSvg(const std::string& title, const std::string& xlabel, const std::vector<double>& xticks,
                         const std::vector<Panel>& panels, int columns, double reference,
                         const std::vector<std::string>& tick_labels) {
  const double pw = 300, ph = 240, left = 80, gap_x = 90, gap_y = 110, top = 90, legend = 200;
  const int rows = static_cast<int>((panels.size() + static_cast<size_t>(columns) - 1) / static_cast<size_t>(columns));
  const double W = left + columns * pw + (columns - 1) * gap_x + legend;
  const double H = top + rows * ph + (rows - 1) * gap_y + 70;
  SvgWriter o;
  BeginPlot(o, W, H);
  o.Text(W / 2, 26, title, "text-anchor=\"middle\" font-size=\"15\"");
  for (size_t k = 0; k < panels.size(); ++k) {
    const int r = static_cast<int>(k) / columns, c = static_cast<int>(k) % columns;
    const double x0 = left + c * (pw + gap_x), y0 = top + r * (ph + gap_y);
    DrawPanel(o, x0, y0, pw, ph, panels[k].title, xlabel, xticks, panels[k].series,
              k + 1 == static_cast<size_t>(std::min<int>(columns, static_cast<int>(panels.size()))), reference,
              tick_labels);
  }
  o.Close("svg");
  return o.str();
}

double Num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

}  // namespace

std::string RowName(const SummaryRow& r) {
  return r.object + " mu=" + r.mu + " " + r.method + " error=" + r.position_error + " magnitude=" + r.magnitude + " " +
         r.engine;
}

std::vector<SummaryRow> SummarizeTrials(const std::string& text, const std::string& source) {
  std::vector<SummaryRow> rows;
  std::map<std::string, size_t> index;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      if (line.rfind("object,mu,method,", 0) != 0)
        throw InputError(source + ":" + std::to_string(line_no) + ": not a trials header");
      header = false;
      continue;
    }
    const auto f = Split(line, ',');
    if (f.size() != 19) {
      throw InputError(source + ":" + std::to_string(line_no) + ": expected 19 fields, got " +
                       std::to_string(f.size()));
    }
    SummaryRow key;
    key.object = f[0];
    key.mu = f[1];
    key.method = f[2];
    key.position_error = f[3];
    key.magnitude = f[4];
    key.engine = f[5];
    const std::string k = CellKey(key);
    auto it = index.find(k);
    if (it == index.end()) {
      it = index.emplace(k, rows.size()).first;
      rows.push_back(key);
    }
    SummaryRow& r = rows[it->second];
    ++r.trials;
    const std::string& status = f[11];
    if (status == "ok") {
      if ((f[12] != "0" && f[12] != "1") || (f[13] != "0" && f[13] != "1"))
        throw InputError(source + ":" + std::to_string(line_no) + ": analytic_fc and held must be 0 or 1");
      ++r.valid;
      const bool fc = f[12] == "1", held = f[13] == "1";
      r.held += held;
      r.analytic_fc += fc;
      r.agree += (fc == held);
    } else if (status == "no_grasp") {
      ++r.no_grasp;
    } else if (status == "rejected") {
      ++r.rejected;
    } else {
      throw InputError(source + ":" + std::to_string(line_no) + ": unknown status '" + status + "'");
    }
  }
  if (header) throw InputError(source + ": no trials header");
  for (SummaryRow& r : rows) {
    r.rate = r.valid ? static_cast<double>(r.held) / static_cast<double>(r.valid) : 0.0;
    const auto ci = sim::WilsonInterval(r.held, r.valid);
    r.ci_low = ci.first;
    r.ci_high = ci.second;
  }
  return rows;
}

namespace {

// What the report takes from experiment.json, read once so that a missing or
// mistyped field is reported against that file.
// Its implicit move is noexcept; clang-tidy 14 follows nlohmann::json's noexcept move
// into a constructor branch that throws and is never taken there.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct MetaView {
  struct CellEntry {
    SummaryRow key;  // labels only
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
};

// A cell label that becomes part of a plot's file name
// (plots/rate_vs_error_OBJECT_muMU_ENGINE.svg).
std::string FileLabel(const json& cell, const char* key) {
  return FileNamePart(cell.at(key).get<std::string>(), std::string("cell ") + key);
}

MetaView ReadMeta(const json& meta, const std::string& source) {
  return ReadJsonFields(source, [&] {
    MetaView v;
    for (const auto& c : meta.at("cells")) {
      MetaView::CellEntry e;
      e.key.object = FileLabel(c, "object");
      e.key.mu = FileLabel(c, "mu");
      e.key.method = c.at("method").get<std::string>();
      e.key.position_error = c.at("position_error").get<std::string>();
      e.key.magnitude = c.at("magnitude").get<std::string>();
      e.key.engine = FileLabel(c, "engine");
      e.id = c.at("id").get<std::string>();
      v.cells.push_back(std::move(e));
    }
    for (const char* k : {"format", "experiment", "spec_file", "seed", "trials_per_cell", "seeds", "position_error",
                          "backend", "objects", "matrix", "engines", "protocol", "planner"}) {
      if (meta.contains(k)) v.summary[k] = meta[k];
    }
    for (const auto& o : meta.at("objects")) {
      MetaView::PaperObject po;
      po.name = o.at("name").get<std::string>();
      po.label = o.contains("paper") ? o.at("paper").get<std::string>() : "paper";
      // Folders written before paper_same_object said so in the label only.
      po.same = o.contains("paper_same_object") ? o.at("paper_same_object").get<bool>()
                                                : po.label.find("different object") == std::string::npos;
      for (const auto& g : o.at("published")) {
        po.published.push_back({g.at("cell_i").get<std::string>(), g.at("cell_j").get<std::string>(),
                                g.at("I").get<std::string>(), g.at("J").get<std::string>(),
                                g.at("K").get<std::string>(), std::to_string(JsonInt(g.at("shortest"), "shortest"))});
      }
      v.objects.push_back(std::move(po));
    }
    v.planner = meta.contains("planner") ? meta.at("planner").value("method", "") : "";
    if (meta.contains("planner") && meta.at("planner").contains("planners")) {
      for (const auto& p : meta.at("planner").at("planners")) v.planners.push_back(p.get<std::string>());
    }
    // Each arm's planner ("" for best_quality and random_fc); folders
    // written before arms named planners: regions and centres use [planner] method.
    if (meta.at("matrix").contains("arms")) {
      for (const auto& a : meta.at("matrix").at("arms")) {
        v.arm_planner[a.at("name").get<std::string>()] =
            a.contains("planner") ? a.at("planner").get<std::string>() : "";
      }
    } else {
      for (const auto& m : meta.at("matrix").at("methods")) {
        const std::string name = m.get<std::string>();
        v.arm_planner[name] = name == "regions" || name == "centres" ? v.planner : "";
      }
    }
    // get<std::uint64_t>() of a float or a negative number would be undefined behaviour.
    const json& seed = meta.at("seed");
    if (!seed.is_number_unsigned()) throw JsonFieldError("seed must be an integer >= 0, got " + seed.dump());
    v.seed = seed.get<std::uint64_t>();
    v.trials_per_cell = JsonInt(meta.at("trials_per_cell"), "trials_per_cell");
    for (const auto& e : meta.at("engines")) {
      v.versions +=
          (v.versions.empty() ? "" : ", ") + e.at("name").get<std::string>() + " " + e.at("version").get<std::string>();
    }
    v.plot_magnitude = meta.at("report").at("plot_magnitude").get<double>();
    v.plot_error = meta.at("report").at("plot_error").get<double>();
    for (const auto& e : meta.at("matrix").at("position_error")) v.errors.push_back(Printf("%.6g", e.get<double>()));
    for (const auto& m : meta.at("matrix").at("mu")) v.mus.push_back(Printf("%.6g", m.get<double>()));
    for (const auto& e : meta.at("matrix").at("engines")) v.engine_names.push_back(e.get<std::string>());
    const json protocol = meta.contains("protocol") ? meta.at("protocol") : json::object();
    for (const auto& [k, x] : protocol.items()) {
      if (k == "units") continue;
      v.protocol_text += (v.protocol_text.empty() ? "" : ", ") + k + " " +
                         (x.is_number_float() ? Printf("%.6g", x.get<double>()) : x.dump());
    }
    for (const auto& m : meta.at("matrix").at("magnitude")) v.magnitudes.push_back(Printf("%.6g", m.get<double>()));
    for (const auto& m : meta.at("matrix").at("methods")) v.methods.push_back(m.get<std::string>());
    return v;
  });
}

// Planning times by "object|mu|planner" from timing.json, when the run
// measured them (rows without a planner are of [planner] method's).
std::map<std::string, double> ReadPlanningTimes(const std::string& text, const std::string& source,
                                                const std::string& planner) {
  std::map<std::string, double> seconds;
  if (text.empty()) return seconds;
  const json timing = ParseJsonText(text, source);
  ReadJsonFields(source, [&] {
    for (const auto& t : timing.at("planning")) {
      const std::string p = t.contains("planner") ? t.at("planner").get<std::string>() : planner;
      seconds[t.at("object").get<std::string>() + "|" + t.at("mu").get<std::string>() + "|" + p] =
          t.at("seconds").get<double>();
    }
  });
  return seconds;
}

std::string SecondsText(double s) { return s < 1.0 ? Printf("%.3g", 1e3 * s) + " ms" : Printf("%.3g", s) + " s"; }

// "0.031", "< 0.01" (below the grid), "> 0.32" (above it).
std::string ErrorText(double e, double grid_min, double grid_max) {
  if (std::isnan(e)) return "n/a";
  if (e == -std::numeric_limits<double>::infinity()) return "< " + Printf("%.3g", grid_min);
  if (e == std::numeric_limits<double>::infinity()) return "> " + Printf("%.3g", grid_max);
  return Printf("%.3g", e);
}

// "estimate [low, high]". An estimate below the grid is "none" when the
// grid starts at 0 (the rate is below the target even without error); an
// open low end is 0 (errors are >= 0).
std::string ThresholdText(const ErrorThreshold& t, double grid_min, double grid_max) {
  if (t.levels == 0) return "n/a";
  const double inf = std::numeric_limits<double>::infinity();
  const std::string estimate =
      t.estimate == -inf && grid_min == 0.0 ? std::string("none") : ErrorText(t.estimate, grid_min, grid_max);
  const std::string low = t.low == -inf ? std::string("0") : ErrorText(t.low, grid_min, grid_max);
  return estimate + " [" + low + ", " + ErrorText(t.high, grid_min, grid_max) + "]";
}

json ThresholdJson(const ErrorThreshold& t) {
  const auto v = [](double x) -> json {
    if (std::isnan(x)) return nullptr;
    if (std::isinf(x)) return x < 0 ? "below the grid" : "above the grid";
    return std::stod(Printf("%.6g", x));
  };
  return {{"estimate", v(t.estimate)}, {"low", v(t.low)}, {"high", v(t.high)}, {"levels", t.levels}};
}

// The analysis across cells: thresholds.md (the error at which each
// method's held rate, pooled over the objects, falls below 0.95),
// appendix.md (the same per object, in fractions of the perimeter and in
// region half-widths), pairwise.md (sign tests between methods over
// independent strata, Holm-adjusted), analysis.json (all of it), and the
// headline figure plots/pooled_rate_vs_error.svg (a panel per mu and
// engine). Rendered from the same files as every table.
template <class Emit>
void RenderAnalysis(const MetaView& meta, const json& planning, const std::string& planning_source,
                    const std::vector<SummaryRow>& rows, const std::string& partial, const Emit& emit) {
  constexpr double kTarget = 0.95;
  // The numeric error levels, ascending (a legacy "region" level is not one).
  std::vector<std::pair<double, std::string>> levels;
  for (const auto& e : meta.errors) levels.emplace_back(Num(e), e);
  std::sort(levels.begin(), levels.end());
  if (levels.empty()) return;
  const double grid_min = levels.front().first, grid_max = levels.back().first;
  const std::string caption_prefix = partial.empty() ? "" : partial + ". ";
  const std::string protocol_line = "Seed " + std::to_string(meta.seed) + ", " + std::to_string(meta.trials_per_cell) +
                                    " trials per cell; " + meta.versions + "; protocol: " + meta.protocol_text +
                                    ".\n\n";
  const std::string partial_paragraph =
      partial.empty() ? "" : "**" + partial + "**: every number below is of the cells present only.\n\n";

  // Counts by (object, mu, method, error, magnitude, engine).
  std::map<std::string, const SummaryRow*> by;
  for (const auto& r : rows) by[CellKey(r)] = &r;
  const auto counts = [&](const std::string& o, const std::string& mu, const std::string& m, const std::string& e,
                          const std::string& g, const std::string& x) -> std::pair<long long, long long> {
    SummaryRow k{o, mu, m, e, g, x};
    const auto it = by.find(CellKey(k));
    return it == by.end() ? std::pair<long long, long long>{0, 0} : std::pair{it->second->held, it->second->valid};
  };
  std::vector<std::string> objects;
  for (const auto& c : meta.cells)
    if (std::find(objects.begin(), objects.end(), c.key.object) == objects.end()) objects.push_back(c.key.object);

  // Region half-width h (fraction of P) per object, mu and planner: half the
  // shortest certified arc of the grasp the regions arms use.
  std::map<std::string, double> half_width;
  ReadJsonFields(planning_source, [&] {
    for (const auto& p : planning) {
      const std::string key = p.at("object").get<std::string>() + "|" + p.at("mu").get<std::string>() + "|";
      for (const auto& g : p.at("grasps")) {
        const std::string pl = g.contains("planner") ? g.at("planner").get<std::string>() : meta.planner;
        if (half_width.count(key + pl)) continue;
        const bool placed = g.contains("placed") ? g.at("placed").get<bool>() : true;
        if (!placed || !g.contains("length_percent") || !g.at("length_percent").is_array()) continue;
        double shortest = std::numeric_limits<double>::infinity();
        for (const auto& v : g.at("length_percent")) shortest = std::min(shortest, v.get<double>());
        if (shortest > 0 && std::isfinite(shortest)) half_width[key + pl] = shortest / 200.0;
      }
    }
  });
  const auto hw_of = [&](const std::string& o, const std::string& mu, const std::string& m) -> double {
    const auto a = meta.arm_planner.find(m);
    const std::string pl = a != meta.arm_planner.end() && !a->second.empty() ? a->second : meta.planner;
    const auto it = half_width.find(o + "|" + mu + "|" + pl);
    return it == half_width.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  };

  json jout;
  jout["target"] = kTarget;
  jout["seed"] = meta.seed;
  jout["trials_per_cell"] = meta.trials_per_cell;
  jout["engines"] = meta.versions;
  jout["protocol"] = meta.protocol_text;
  if (!partial.empty()) jout["partial"] = partial;
  jout["threshold_method"] =
      "estimate: the first crossing of the observed held rates below the target, linearly interpolated between "
      "the levels around it; interval [low, high]: low = the largest level below high whose Wilson 95% lower "
      "bound is >= the target, high = the smallest level whose Wilson 95% upper bound is below it (pointwise, "
      "not simultaneous over the grid); 'below the grid' / 'above the grid': open ends";

  // Pooled over objects: per magnitude, engine, mu and method.
  std::string md = "# The positioning error at which the held rate falls below 0.95\n\n" + partial_paragraph +
                   "Per method, the held rate pooled over the " + std::to_string(objects.size()) +
                   " objects (held / valid trials summed over the objects' cells) at each positioning error e "
                   "(a fraction of the perimeter P; every method, the regions arms too: fingers aimed as the method "
                   "says, then moved by an arc length uniform in [-e P, e P]). Each entry is `estimate [low, high]`: "
                   "the estimate is the first crossing of 0.95 by the observed rates, linearly interpolated between "
                   "the two levels around it; low is the largest level (below high) whose Wilson 95% lower bound "
                   "is at least 0.95 (confidently holding), high the smallest level whose Wilson 95% upper bound is "
                   "below 0.95 (confidently broken). Each end is one level's pointwise 95% bound chosen after "
                   "seeing the data, so the bracket is not a simultaneous 95% statement over the grid, and it is "
                   "never narrower than the grid spacing. `> e`: no level of the grid qualifies (the rate "
                   "never falls below 0.95, or is never confidently below it); a low end of 0: no level is "
                   "confidently at or above 0.95; `none`: below 0.95 already without error. In units of the region "
                   "half-width: `appendix.md` (the half-width differs by "
                   "object).\n\n" +
                   protocol_line;
  json jpooled = json::array();
  std::vector<Panel> panels;
  for (const auto& g : meta.magnitudes) {
    for (const auto& x : meta.engine_names) {
      TextTable t;
      t.caption = caption_prefix +
                  "Error at which the held rate falls below 0.95 (fraction of P), pooled over the "
                  "objects: magnitude " +
                  g + ", " + x;
      t.header = {"Method"};
      for (const auto& mu : meta.mus) t.header.push_back("mu = " + mu);
      for (const auto& m : meta.methods) {
        std::vector<std::string> row{m};
        for (const auto& mu : meta.mus) {
          std::vector<ErrorLevel> lv;
          for (const auto& [e, label] : levels) {
            ErrorLevel l{e, 0, 0};
            for (const auto& o : objects) {
              const auto [h, v] = counts(o, mu, m, label, g, x);
              l.held += h;
              l.valid += v;
            }
            lv.push_back(l);
          }
          const ErrorThreshold th = EstimateErrorThreshold(lv, kTarget);
          row.push_back(ThresholdText(th, grid_min, grid_max));
          json j = ThresholdJson(th);
          j["method"] = m;
          j["mu"] = mu;
          j["magnitude"] = g;
          j["engine"] = x;
          json jl = json::array();
          for (const auto& l : lv)
            jl.push_back({{"error", std::stod(Printf("%.6g", l.error))}, {"held", l.held}, {"valid", l.valid}});
          j["levels"] = jl;
          jpooled.push_back(j);
        }
        t.rows.push_back(row);
      }
      md += Markdown(t);
    }
  }
  jout["pooled"] = jpooled;
  // The headline figure: pooled held rate against the error, a panel per mu
  // (columns) and engine (rows), at the plot magnitude.
  {
    const std::string pm = Printf("%.6g", meta.plot_magnitude);
    // The levels equally spaced (they are usually geometric), labelled with their values.
    std::vector<double> xt;
    std::vector<std::string> tick_labels;
    for (size_t k = 0; k < levels.size(); ++k) {
      xt.push_back(static_cast<double>(k));
      tick_labels.push_back(levels[k].second);
    }
    for (const auto& x : meta.engine_names) {
      for (const auto& mu : meta.mus) {
        Panel panel;
        panel.title = "mu = " + mu + ", " + x;
        for (const auto& m : meta.methods) {
          PlotSeries s;
          s.name = m;
          s.color = MethodColor(meta.methods, m);
          for (size_t k = 0; k < levels.size(); ++k) {
            const std::string& label = levels[k].second;
            long long held = 0, valid = 0;
            for (const auto& o : objects) {
              const auto [h, v] = counts(o, mu, m, label, pm, x);
              held += h;
              valid += v;
            }
            if (valid == 0) continue;
            const auto ci = sim::WilsonInterval(held, valid);
            s.points.push_back(
                {static_cast<double>(k), static_cast<double>(held) / static_cast<double>(valid), ci.first, ci.second});
          }
          if (!s.points.empty()) panel.series.push_back(s);
        }
        panels.push_back(panel);
      }
    }
    emit("plots/pooled_rate_vs_error.svg",
         PanelPlotSvg(caption_prefix + "Held rate vs positioning error, pooled over " + std::to_string(objects.size()) +
                          " objects (magnitude " + pm + "; dotted: 0.95; seed " + std::to_string(meta.seed) + ")",
                      "error e (fraction of P), levels equally spaced", xt, panels,
                      static_cast<int>(std::max<size_t>(1, meta.mus.size())), kTarget, tick_labels));
  }
  emit("thresholds.md", md);

  // Per object: the same thresholds, in fractions of P and in half-widths.
  std::string app = "# Appendix: per-object thresholds\n\n" + partial_paragraph +
                    "The error at which each method's held rate on one object falls below 0.95, computed as in "
                    "`thresholds.md` from that object's cells (so with far fewer trials per level: a level of " +
                    std::to_string(meta.trials_per_cell) +
                    " trials cannot be confidently at or above 0.95 unless it has enough of them, and the low end "
                    "is then open). Each entry: `estimate [low, high]` in fractions of the perimeter P, then `/` the "
                    "estimate in units of the region half-width h (half the shortest certified arc of the grasp the "
                    "method's planner places fingers on; for best_quality and random_fc the half-width of the '" +
                    meta.planner + "' planner's grasp). `h/P` columns: the half-width of each planner's grasp.\n\n" +
                    protocol_line;
  json jobjects = json::array();
  std::vector<std::string> planners = meta.planners.empty() ? std::vector<std::string>{meta.planner} : meta.planners;
  for (const auto& g : meta.magnitudes) {
    for (const auto& x : meta.engine_names) {
      TextTable t;
      t.caption =
          caption_prefix + "Per object: error at which the held rate falls below 0.95, magnitude " + g + ", " + x;
      t.header = {"Object", "mu"};
      for (const auto& pl : planners) t.header.push_back("h/P " + pl);
      for (const auto& m : meta.methods) t.header.push_back(m);
      for (const auto& o : objects) {
        for (const auto& mu : meta.mus) {
          std::vector<std::string> row{o, mu};
          for (const auto& pl : planners) {
            const auto it = half_width.find(o + "|" + mu + "|" + pl);
            row.push_back(it == half_width.end() ? "-" : Printf("%.3g", it->second));
          }
          for (const auto& m : meta.methods) {
            std::vector<ErrorLevel> lv;
            for (const auto& [e, label] : levels) {
              const auto [h, v] = counts(o, mu, m, label, g, x);
              lv.push_back({e, h, v});
            }
            const ErrorThreshold th = EstimateErrorThreshold(lv, kTarget);
            const double hw = hw_of(o, mu, m);
            std::string cell = ThresholdText(th, grid_min, grid_max);
            if (th.levels > 0 && std::isfinite(th.estimate)) {
              cell += " / " + (std::isnan(hw) ? std::string("-") : Printf("%.3g", th.estimate / hw) + " h");
            }
            row.push_back(cell);
            json j = ThresholdJson(th);
            j["object"] = o;
            j["mu"] = mu;
            j["method"] = m;
            j["magnitude"] = g;
            j["engine"] = x;
            j["half_width_of_P"] = std::isnan(hw) ? json(nullptr) : json(std::stod(Printf("%.6g", hw)));
            jobjects.push_back(j);
          }
          t.rows.push_back(row);
        }
      }
      app += Markdown(t);
    }
  }
  jout["per_object"] = jobjects;
  emit("appendix.md", app);

  // Pairwise tests. A stratum is one object, mu and error: its cells of
  // different magnitudes and engines share contacts (one contact stream),
  // so they are summed, not counted as independent; different strata use
  // different streams.
  std::vector<StratumCounts> strata;
  for (const auto& r : rows) {
    if (r.position_error == "region") continue;
    strata.push_back({r.object + "|" + r.mu + "|" + r.position_error, r.method, r.held, r.valid});
  }
  const std::vector<PairwiseTest> tests = ComparePairwise(meta.methods, strata);
  std::string pw = "# Pairwise tests between methods\n\n" + partial_paragraph +
                   "For each pair of methods a and b: the strata are the (object, mu, positioning error) "
                   "combinations where both have valid trials; in each, the held counts are summed over the "
                   "magnitudes and engines (those cells share the trials' contacts, so they are not independent; "
                   "different strata draw from different contact streams). A stratum is a win for a when a's held "
                   "rate is higher. Under \"no difference\" wins are a fair coin: the two-sided exact sign test "
                   "(McNemar's test on the paired strata) gives p. The p-values of all pairs are adjusted together "
                   "by Holm's step-down method (family-wise error rate); a difference is significant at 0.05 when "
                   "the adjusted p is below 0.05. The pooled held rates are over the strata of the pair.\n\n" +
                   protocol_line;
  TextTable t;
  t.caption = caption_prefix + "Pairwise sign tests, Holm-adjusted over " + std::to_string(tests.size()) + " pairs";
  t.header = {"a", "b", "strata", "a higher", "b higher", "ties", "held a", "held b", "p", "p (Holm)", "at 0.05"};
  json jp = json::array();
  for (const PairwiseTest& x : tests) {
    const auto rate = [](long long h, long long v) {
      return v ? Printf("%.3f", static_cast<double>(h) / static_cast<double>(v)) + " (" + std::to_string(h) + "/" +
                     std::to_string(v) + ")"
               : std::string("n/a");
    };
    const std::string verdict =
        x.p_holm < 0.05 ? (x.wins_a > x.wins_b ? x.a + " better" : x.b + " better") : "not significant";
    t.rows.push_back({x.a, x.b, std::to_string(x.strata), std::to_string(x.wins_a), std::to_string(x.wins_b),
                      std::to_string(x.ties), rate(x.held_a, x.valid_a), rate(x.held_b, x.valid_b), Printf("%.3g", x.p),
                      Printf("%.3g", x.p_holm), verdict});
    jp.push_back({{"a", x.a},
                  {"b", x.b},
                  {"strata", x.strata},
                  {"wins_a", x.wins_a},
                  {"wins_b", x.wins_b},
                  {"ties", x.ties},
                  {"held_a", x.held_a},
                  {"valid_a", x.valid_a},
                  {"held_b", x.held_b},
                  {"valid_b", x.valid_b},
                  {"p", std::stod(Printf("%.6g", x.p))},
                  {"p_holm", std::stod(Printf("%.6g", x.p_holm))},
                  {"significant_0.05", x.p_holm < 0.05}});
  }
  pw += Markdown(t);
  jout["pairwise_test"] =
      "two-sided exact sign test over (object, mu, error) strata, held counts summed over magnitudes and engines; "
      "Holm-adjusted over every pair";
  jout["pairwise"] = jp;
  emit("pairwise.md", pw);
  emit("analysis.json", jout.dump(2) + "\n");
}

}  // namespace

// What a report file holds, by its name (a plot by its prefix).
std::string ReportFileText(const std::string& file) {
  static const std::array<std::pair<const char*, const char*>, 12> kFiles{{
      {"table1.md", "Table I: the cells of T_pn and the independent regions each planner found, with their lengths"},
      {"table1.tex", "Table I as a LaTeX float (booktabs), the same caption"},
      {"table2.md", "Table II: held rate with its Wilson 95% interval per object, mu, engine and method"},
      {"table2.tex", "Table II as a LaTeX float (booktabs)"},
      {"summary.csv", "one row per cell of the matrix: trials, valid, held, held rate and its interval"},
      {"summary.json", "the rows of summary.csv with the run's seed, matrix and protocol"},
      {"pairwise.md", "pairwise sign tests between the methods, Holm-adjusted"},
      {"analysis.json", "the numbers of pairwise.md, thresholds.md and appendix.md"},
      {"thresholds.md",
       "per method, pooled over the objects: the positioning error at which the held rate falls "
       "below 0.95"},
      {"appendix.md", "the thresholds of thresholds.md per object"},
      {"plots/rate_vs_error_", "held rate against the positioning error, one plot per object, mu and engine"},
      {"plots/rate_vs_magnitude_", "held rate against the disturbance magnitude, one plot per object, mu and engine"},
  }};
  for (const auto& [name, text] : kFiles) {
    if (file.rfind(name, 0) == 0) return text;
  }
  if (file == "plots/pooled_rate_vs_error.svg") return "held rate against the positioning error, pooled over objects";
  return "";
}

// The README.md of an experiment folder: what each file holds and the
// commands that rerun and re-render it.
std::string FolderReadme(const MetaView& meta, const std::vector<std::pair<std::string, std::string>>& files,
                         bool timed) {
  const std::string spec = meta.summary.contains("spec_file") ? meta.summary.at("spec_file").get<std::string>() : "";
  const std::string name = meta.summary.contains("experiment") ? meta.summary.at("experiment").get<std::string>() : "";
  std::string o = "# Experiment " + name + "\n\nWritten by `trigrasp experiment " +
                  (spec.empty() ? std::string("SPEC.toml") : spec) + " --out DIR` (seed " + std::to_string(meta.seed) +
                  ", " + std::to_string(meta.trials_per_cell) +
                  " trials per cell), DIR this folder. Rerunning that command resumes the cells already run; "
                  "`trigrasp table DIR` re-renders every file of the second list, this one included, from the "
                  "first.\n\n## What the run wrote\n\n"
                  "- `experiment.json`: the spec as run: objects (with a hash of each object's points), matrix, "
                  "protocol, planner and every cell with its fingerprint\n"
                  "- `planning.json`: each object's plan at each mu: grasps, certified arcs, lengths\n"
                  "- `trials.csv`: one row per trial of every cell (1-based trials), the trial seed and its verdict\n"
                  "- `cells/`: the same rows, one file per cell, from which a rerun resumes\n"
                  "- `figures/`: each object's independent regions at each mu, per planner (SVG)\n";
  if (timed) o += "- `timing.json`: the planners' wall times (`[report] planning_time`)\n";
  o += "\n## What `trigrasp table DIR` renders\n\n";
  bool plots = false;
  for (const auto& [file, text] : files) {
    if (file.rfind("plots/", 0) == 0) {
      plots = true;
      continue;
    }
    o += "- `" + file + "`: " + ReportFileText(file) + "\n";
  }
  if (plots) {
    std::vector<std::string> kinds;
    for (const auto& [file, text] : files) {
      if (file.rfind("plots/", 0) != 0) continue;
      const std::string what = ReportFileText(file);
      if (std::find(kinds.begin(), kinds.end(), what) == kinds.end()) kinds.push_back(what);
    }
    o += "- `plots/`: SVG plots: ";
    for (size_t k = 0; k < kinds.size(); ++k) o += (k ? "; " : "") + kinds[k];
    o += "\n";
  }
  o += "- `README.md`: this file\n";
  return o;
}

Report RenderReport(const ReportSources& in) {
  const MetaView meta = ReadMeta(ParseJsonText(in.meta_text, in.meta_source), in.meta_source);
  const json planning = ParseJsonText(in.planning_text, in.planning_source);
  const std::map<std::string, double> planning_seconds =
      ReadPlanningTimes(in.timing_text, in.timing_source, meta.planner);
  const std::vector<SummaryRow> rows = SummarizeTrials(in.trials_text, in.trials_source);
  std::map<std::string, const SummaryRow*> by_key;
  for (const auto& r : rows) by_key[CellKey(r)] = &r;
  Report report;
  const auto emit = [&report](std::string file, std::string text) {
    report.files.emplace_back(std::move(file), std::move(text));
  };

  // Cells of the matrix with no rows: the report is then partial and says so
  // in every table and plot, so a shard or a --partial merge is never taken
  // for the experiment.
  ReportInfo& info = report.info;
  info.cells_in_matrix = static_cast<int>(meta.cells.size());
  for (const auto& c : meta.cells) {
    if (!by_key.count(CellKey(c.key))) info.missing.push_back(c.id);
  }
  const std::string partial = info.missing.empty()
                                  ? ""
                                  : "PARTIAL: " + std::to_string(info.missing.size()) + " of " +
                                        std::to_string(info.cells_in_matrix) + " cells of the matrix missing";
  const std::string partial_paragraph =
      partial.empty() ? "" : "**" + partial + "** (a shard or a partial merge; missing cells show as `missing`).\n\n";

  // summary.csv and summary.json
  {
    std::ostringstream csv;
    csv << "object,mu,method,position_error,magnitude,engine,trials,valid,held,held_rate,ci95_low,ci95_high,"
           "analytic_fc,agreement,no_grasp,rejected,contact_stream\n";
    json jrows = json::array();
    for (const auto& r : rows) {
      CellLabels l{r.object, r.mu, r.method, r.position_error, r.magnitude, r.engine};
      const std::string stream = Hex64(ContactStream(l));
      const double agreement = r.valid ? static_cast<double>(r.agree) / static_cast<double>(r.valid) : 0.0;
      csv << r.object << ',' << r.mu << ',' << r.method << ',' << r.position_error << ',' << r.magnitude << ','
          << r.engine << ',' << r.trials << ',' << r.valid << ',' << r.held << ',' << Printf("%.6f", r.rate) << ','
          << Printf("%.6f", r.ci_low) << ',' << Printf("%.6f", r.ci_high) << ',' << r.analytic_fc << ','
          << Printf("%.6f", agreement) << ',' << r.no_grasp << ',' << r.rejected << ',' << stream << '\n';
      json j;
      j["row"] = RowName(r);
      j["object"] = r.object;
      j["mu"] = r.mu;
      j["method"] = r.method;
      j["position_error"] = r.position_error;
      j["magnitude"] = r.magnitude;
      j["engine"] = r.engine;
      j["trials"] = r.trials;
      j["valid"] = r.valid;
      j["held"] = r.held;
      j["held_rate"] = std::stod(Printf("%.6f", r.rate));
      j["ci95"] = {std::stod(Printf("%.6f", r.ci_low)), std::stod(Printf("%.6f", r.ci_high))};
      j["analytic_fc"] = r.analytic_fc;
      j["agreement"] = std::stod(Printf("%.6f", agreement));
      j["no_grasp"] = r.no_grasp;
      j["rejected"] = r.rejected;
      j["contact_stream"] = stream;
      jrows.push_back(j);
    }
    emit("summary.csv", csv.str());
    json s = meta.summary;
    s["cells_in_matrix"] = meta.cells.size();
    s["cells_present"] = rows.size();
    if (!info.missing.empty()) {
      s["partial"] = true;
      s["partial_note"] = partial;
      s["cells_missing"] = info.missing;
    }
    s["rows"] = jrows;
    emit("summary.json", s.dump(2) + "\n");
  }

  // Table I: planner results beside the paper's (only where the paper's
  // object is ours), with each region's length and the planning time.
  {
    // "'paper' planner", or "'optimal' and 'paper' planners" when the run planned several.
    std::string planner = meta.planner.empty() ? "" : "'" + meta.planner + "'";
    if (meta.planners.size() > 1) {
      planner.clear();
      for (size_t k = 0; k < meta.planners.size(); ++k) {
        planner += (k == 0 ? "" : k + 1 == meta.planners.size() ? " and " : ", ") + ("'" + meta.planners[k] + "'");
      }
    }
    const std::string planner_noun = meta.planners.size() > 1 ? " planners" : " planner";
    bool published_same = false, published_other = false;
    for (const auto& o : meta.objects) {
      if (o.published.empty()) continue;
      (o.same ? published_same : published_other) = true;
    }
    // One caption, which the Markdown and the LaTeX both print: it claims
    // published numbers and planning times only where the folder has them.
    std::string caption = "Cells of T_pn and the independent regions I, J, K found by the " +
                          (planner.empty() ? std::string("planner") : planner + planner_noun) +
                          " (certified exhaustively), 1-based sample indices";
    if (published_same || published_other) {
      caption += std::string("; the paper's published numbers (Section IV) ") +
                 (published_same ? "beside ours where the paper's object is ours" : "") +
                 (published_same && published_other ? ", " : "") +
                 (published_other ? "in a note under the table where it is not" : "");
    }
    caption +=
        ". Shortest: samples in the shortest region. Length: for our grasps, the certified arc of each region (where "
        "its finger may land: a part of the arc from the region's first sample to its last)";
    if (published_same || published_other) caption += ", for the paper's published regions that whole sample arc";
    caption += ", in percent of the perimeter P (-: no certified arc). ";
    caption += planning_seconds.empty()
                   ? "Planning time: not measured in this run (-; [report] planning_time = true measures it)."
                   : "Planning time: wall time of the planner alone, the fastest of 3 runs.";
    caption += " Seed " + std::to_string(meta.seed) + ".";
    std::string md = "# Table I: independent regions\n\n" + caption + "\n\n" + partial_paragraph;
    LatexFloat tex;
    tex.caption = Latex((partial.empty() ? "" : partial + ". ") + caption);
    tex.label = "tab:regions";
    tex.columns = "@{}lllrlllrr@{}";
    tex.head = {
        "Source & Cell $i$ & Cell $j$ & $\\mathcal{C}$ & $I$ & $J$ & $K$ & Shortest & Length (\\% of $P$) \\\\"};
    // "12.3 / 4.5 / 6.7" from an [I, J, K] array of percentages ("-": none).
    const auto lengths = [](const json& percent) -> std::string {
      if (!percent.is_array()) return "-";
      std::string out;
      for (const auto& v : percent) out += (out.empty() ? "" : " / ") + Printf("%.1f", v.get<double>());
      return out;
    };
    ReadJsonFields(in.planning_source, [&] {
      for (const auto& p : planning) {
        const std::string object = p.at("object").get<std::string>();
        const std::string mu = p.at("mu").get<std::string>();
        std::string title =
            object + " (" + std::to_string(JsonInt(p.at("samples"), "samples")) + " samples), mu = " + mu;
        std::string title_tex = "\\textit{" + Latex(object) + "} (" +
                                std::to_string(JsonInt(p.at("samples"), "samples")) + " samples), $\\mu = " + mu + "$";
        // The planners of this plan, in planning.json's order ([planner] method's first).
        std::vector<std::string> planners;
        for (const auto& g : p.at("grasps")) {
          const std::string pl = g.contains("planner") ? g.at("planner").get<std::string>() : meta.planner;
          if (std::find(planners.begin(), planners.end(), pl) == planners.end()) planners.push_back(pl);
        }
        for (const std::string& pl : meta.planners) {
          if (std::find(planners.begin(), planners.end(), pl) == planners.end()) planners.push_back(pl);
        }
        if (planners.empty()) planners.push_back(meta.planner);
        std::string time_text;
        for (const std::string& pl : planners) {
          const auto time = planning_seconds.find(object + "|" + mu + "|" + pl);
          const std::string one = time == planning_seconds.end() ? "-" : SecondsText(time->second);
          time_text += (time_text.empty() ? "" : ", ") + (planners.size() > 1 ? pl + " " : std::string()) + one;
        }
        title += "; planning time " + time_text;
        title_tex += "; planning time " + (time_text == "-" ? std::string("--") : Latex(time_text));
        if (p.contains("best_quality") && !p.at("best_quality").is_null()) {
          const auto& b = p.at("best_quality");
          const std::string triple = "(" + std::to_string(JsonInt(b.at("samples").at(0), "best_quality samples")) +
                                     ", " + std::to_string(JsonInt(b.at("samples").at(1), "best_quality samples")) +
                                     ", " + std::to_string(JsonInt(b.at("samples").at(2), "best_quality samples")) +
                                     ")";
          title += "; Ferrari-Canny best sample triple " + triple + ", quality " +
                   Printf("%.4f", b.at("quality").get<double>());
          title_tex += "; Ferrari-Canny best sample triple " + triple + ", quality " +
                       Printf("%.4f", b.at("quality").get<double>());
        }
        TextTable t;
        t.caption = (partial.empty() ? "" : partial + ". ") + title;
        t.header = {"Source", "Cell i", "Cell j", "C", "I", "J", "K", "Shortest", "Length I / J / K (% of P)"};
        LatexFloat::Group group;
        std::string note;  // the paper's numbers of a different object, for a note under the table
        // Lengths of the paper's regions on this object, when planning.json has them.
        const auto published_length = [&p](int k) -> json {
          json none;
          if (!p.contains("published_length_percent")) return none;
          const json& all = p.at("published_length_percent");
          return k < static_cast<int>(all.size()) ? all.at(static_cast<size_t>(k)) : none;
        };
        for (const auto& o : meta.objects) {
          if (o.name != object) continue;
          const std::string& label = o.label;
          const bool same = o.same;
          int k = 1;
          for (const auto& g : o.published) {
            const std::vector<std::string> row{"paper, " + label + ", cell " + std::to_string(k),
                                               g[0],
                                               g[1],
                                               "4",
                                               g[2],
                                               g[3],
                                               g[4],
                                               g[5],
                                               lengths(published_length(k - 1))};
            if (same) {
              t.rows.push_back(row);
            } else {
              note += std::string(note.empty() ? "" : "; ") + "cell " + std::to_string(k) + ": cell i " + row[1] +
                      ", cell j " + row[2] + ", I " + row[4] + ", J " + row[5] + ", K " + row[6] + ", shortest " +
                      row[7];
            }
            ++k;
          }
          if (!note.empty()) {
            note = object + ": the paper's " + label +
                   " is not this object, so its published numbers are shown for "
                   "scale only, not beside ours: " +
                   note + ".";
          }
        }
        if (!note.empty()) {
          const std::string mark =
              "\\textsuperscript{" + std::string(1, static_cast<char>('a' + tex.notes.size())) + "}";
          title_tex += mark;
          tex.notes.push_back(mark + Latex(note));
        }
        for (const auto& g : p.at("grasps")) {
          // The optimal planner grows no grasp from a cell: "-".
          const bool cell = g.contains("cell_i");
          const std::string pl = g.contains("planner") ? g.at("planner").get<std::string>() : meta.planner;
          t.rows.push_back({(planners.size() > 1 ? "ours (" + pl + "), rank " : std::string("ours, rank ")) +
                                std::to_string(JsonInt(g.at("rank"), "rank")),
                            cell ? g.at("cell_i").get<std::string>() : "-",
                            cell ? g.at("cell_j").get<std::string>() : "-",
                            cell ? std::to_string(JsonInt(g.at("cell_c"), "cell_c")) : "-",
                            g.at("I").get<std::string>(), g.at("J").get<std::string>(), g.at("K").get<std::string>(),
                            std::to_string(JsonInt(g.at("shortest"), "shortest")),
                            lengths(g.contains("length_percent") ? g.at("length_percent") : json())});
        }
        if (p.at("grasps").empty()) t.rows.push_back({"ours", "-", "-", "-", "-", "-", "-", "none found", "-"});
        md += Markdown(t);
        if (!note.empty()) md += "Note: " + note + "\n\n";
        group.title = title_tex;
        for (const auto& r : t.rows) {
          std::vector<std::string> row;
          row.reserve(r.size());
          for (const auto& c : r) row.push_back(c == "-" ? "--" : Latex(c));
          group.rows.push_back(row);
        }
        tex.groups.push_back(group);
      }
    });
    emit("table1.md", md);
    emit("table1.tex", Render(tex, 9));
  }

  // Table II and the plots: per object, mu and engine.
  {
    const std::string pm = Printf("%.6g", meta.plot_magnitude), pe = Printf("%.6g", meta.plot_error);
    const std::vector<std::string>& errors = meta.errors;
    const std::vector<std::string>& magnitudes = meta.magnitudes;
    const std::vector<std::string>& methods = meta.methods;
    // One magnitude: its column would repeat the error sweep's, so no
    // magnitude sweep is drawn or tabled.
    const bool magnitude_sweep = magnitudes.size() > 1;
    const std::vector<std::string> swept_magnitudes = magnitude_sweep ? magnitudes : std::vector<std::string>{};
    // One caption, which the Markdown and the LaTeX both print.
    const std::string caption =
        "Held rate of each grasp method (a grasp is held when it resists every disturbance direction), its Wilson "
        "95% interval and held/valid trials, against the positioning error e (for every method each contact aimed as "
        "the method says - regions arms: uniform by arc length on the certified arcs - then moved by an arc length "
        "uniform in [-e P, e P], P the perimeter; disturbance " +
        pm + " F)" +
        (magnitude_sweep ? " and against the disturbance magnitude (relative to the grip force F; e = " + pe + ")"
                         : std::string(", the disturbance relative to the grip force F")) +
        ". -: not in the matrix; missing: a cell of the matrix with no trials here. " +
        std::to_string(meta.trials_per_cell) +
        " trials per cell (n: the valid ones where fewer, the others had no grasp or were rejected), seed " +
        std::to_string(meta.seed) + "; " + meta.versions + ".";
    std::string md = "# Table II: robustness of the grasp methods\n\n" + caption + "\n\n" + partial_paragraph;
    const std::string caption_prefix = partial.empty() ? "" : partial + ". ";
    // LaTeX: one table, a group of method rows per object, mu and engine;
    // the error sweep (at the plot magnitude) then the magnitude sweep (at
    // the plot error) side by side.
    LatexFloat tex;
    tex.caption = Latex(caption_prefix + caption);
    tex.label = "tab:robustness";
    // Which method and error combinations the matrix has: "-" marks the
    // others. Folders written before every method had the error axis hold
    // regions cells at the error "region": they get an "in region" column.
    std::set<std::string> in_matrix;
    for (const auto& c : meta.cells) in_matrix.insert(c.key.method + "|" + c.key.position_error);
    const auto has = [&](const std::string& m, const std::string& e) { return in_matrix.count(m + "|" + e) > 0; };
    const bool region_column = std::any_of(meta.cells.begin(), meta.cells.end(),
                                           [](const auto& c) { return c.key.position_error == "region"; });
    // The error of a method's magnitude sweep: the plot error, or "region".
    const auto sweep_error = [&](const std::string& m) { return has(m, pe) ? pe : std::string("region"); };
    const int ncols = (region_column ? 2 : 1) + static_cast<int>(errors.size() + swept_magnitudes.size());
    tex.columns = "@{}l" + std::string(static_cast<size_t>(ncols - 1), 'c') + "@{}";
    {
      const int e_last = (region_column ? 2 : 1) + static_cast<int>(errors.size());
      std::string h1 = " & \\multicolumn{" + std::to_string(errors.size() + (region_column ? 1 : 0)) +
                       "}{c}{Positioning error $e$ (magnitude " + pm + ")}";
      std::string rules = "\\cmidrule(lr){2-" + std::to_string(e_last) + "}";
      if (magnitude_sweep) {
        h1 +=
            " & \\multicolumn{" + std::to_string(magnitudes.size()) + "}{c}{Disturbance magnitude ($e = " + pe + "$)}";
        rules += "\\cmidrule(l){" + std::to_string(e_last + 1) + "-" + std::to_string(ncols) + "}";
      }
      h1 += " \\\\";
      std::string h2 = region_column ? "Method & in region" : "Method";
      for (const auto& e : errors) h2 += " & " + e;
      for (const auto& g : swept_magnitudes) h2 += " & " + g;
      tex.head = {h1, rules, h2 + " \\\\"};
    }
    // A cell that applies but has no rows is missing, not "-".
    const auto text = [](const SummaryRow* r, bool applicable, bool latex) -> std::string {
      if (!applicable) return "-";
      return r ? RateText(*r, latex) : "missing";
    };
    const auto get = [&](const std::string& o, const std::string& mu, const std::string& method, const std::string& err,
                         const std::string& mag, const std::string& eng) -> const SummaryRow* {
      SummaryRow k;
      k.object = o;
      k.mu = mu;
      k.method = method;
      k.position_error = err;
      k.magnitude = mag;
      k.engine = eng;
      auto it = by_key.find(CellKey(k));
      return it == by_key.end() ? nullptr : it->second;
    };
    std::vector<std::array<std::string, 3>> groups;  // object, mu, engine in order of first appearance
    // From the matrix, not the rows, so a group with no trials at all still shows as missing.
    for (const auto& c : meta.cells) {
      const std::array<std::string, 3> g{c.key.object, c.key.mu, c.key.engine};
      if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    }
    for (const auto& [object, mu, engine] : groups) {
      const std::string tag = object + ", mu = " + mu + ", " + engine;
      {
        TextTable t;
        t.caption = caption_prefix + "Held rate vs positioning error: " + tag + ", magnitude " + pm;
        t.header = {"Method"};
        if (region_column) t.header.emplace_back("in region");
        for (const auto& e : errors) t.header.push_back("e = " + e);
        for (const auto& m : methods) {
          std::vector<std::string> row{m};
          if (region_column) row.push_back(text(get(object, mu, m, "region", pm, engine), has(m, "region"), false));
          for (const auto& e : errors) row.push_back(text(get(object, mu, m, e, pm, engine), has(m, e), false));
          t.rows.push_back(row);
        }
        md += Markdown(t);
      }
      if (magnitude_sweep) {
        TextTable t;
        t.caption = caption_prefix + "Held rate vs disturbance magnitude: " + tag + ", positioning error " + pe;
        t.header = {"Method"};
        for (const auto& g : magnitudes) t.header.push_back("magnitude " + g);
        for (const auto& m : methods) {
          std::vector<std::string> row{m + (sweep_error(m) == "region" ? " (in region)" : "")};
          for (const auto& g : magnitudes) {
            row.push_back(text(get(object, mu, m, sweep_error(m), g, engine), has(m, sweep_error(m)), false));
          }
          t.rows.push_back(row);
        }
        md += Markdown(t);
      }
      {
        LatexFloat::Group group;
        group.title = "\\textit{" + Latex(object) + "}, $\\mu = " + mu + "$, " + Latex(engine);
        for (const auto& m : methods) {
          const auto cell = [&](const SummaryRow* r, bool applicable) {
            const std::string c = text(r, applicable, true);
            return c == "-" ? std::string("--") : c;
          };
          std::vector<std::string> row{Latex(m)};
          if (region_column) row.push_back(cell(get(object, mu, m, "region", pm, engine), has(m, "region")));
          for (const auto& e : errors) row.push_back(cell(get(object, mu, m, e, pm, engine), has(m, e)));
          for (const auto& g : swept_magnitudes) {
            row.push_back(cell(get(object, mu, m, sweep_error(m), g, engine), has(m, sweep_error(m))));
          }
          group.rows.push_back(row);
        }
        tex.groups.push_back(group);
      }
      // Plots.
      const std::string file_tag = object + "_mu" + mu + "_" + engine;
      {
        std::vector<PlotSeries> series;
        std::vector<double> xt;
        xt.reserve(errors.size());
        for (const auto& e : errors) xt.push_back(Num(e));
        for (const auto& m : methods) {
          PlotSeries s;
          s.band = !has(m, errors.front()) && has(m, "region");
          s.name = s.band ? m + " (in region)" : m;
          s.color = MethodColor(methods, m);
          if (s.band) {
            const SummaryRow* r = get(object, mu, m, "region", pm, engine);
            if (r && r->valid) s.points.push_back({0.0, r->rate, r->ci_low, r->ci_high});
          } else {
            for (const auto& e : errors) {
              const SummaryRow* r = get(object, mu, m, e, pm, engine);
              if (r && r->valid) s.points.push_back({Num(e), r->rate, r->ci_low, r->ci_high});
            }
          }
          if (!s.points.empty()) series.push_back(s);
        }
        emit("plots/rate_vs_error_" + file_tag + ".svg",
             LinePlotSvg(caption_prefix + "Held rate vs positioning error: " + tag + ", magnitude " + pm,
                         "positioning error e (fraction of the perimeter)", xt, series));
      }
      if (magnitude_sweep) {
        std::vector<PlotSeries> series;
        std::vector<double> xt;
        xt.reserve(magnitudes.size());
        for (const auto& g : magnitudes) xt.push_back(Num(g));
        for (const auto& m : methods) {
          PlotSeries s;
          s.name = sweep_error(m) == "region" ? m + " (in region)" : m + " (e = " + pe + ")";
          s.color = MethodColor(methods, m);
          for (const auto& g : magnitudes) {
            const SummaryRow* r = get(object, mu, m, sweep_error(m), g, engine);
            if (r && r->valid) s.points.push_back({Num(g), r->rate, r->ci_low, r->ci_high});
          }
          if (!s.points.empty()) series.push_back(s);
        }
        emit("plots/rate_vs_magnitude_" + file_tag + ".svg",
             LinePlotSvg(caption_prefix + "Held rate vs disturbance magnitude: " + tag,
                         "disturbance magnitude (relative to F)", xt, series));
      }
    }
    emit("table2.md", md);
    emit("table2.tex", Render(tex, ncols));
  }
  RenderAnalysis(meta, planning, in.planning_source, rows, partial, emit);
  emit("README.md", FolderReadme(meta, report.files, !in.timing_text.empty()));
  return report;
}

ReportInfo WriteReport(const std::string& dir_text) {
  const fs::path dir(dir_text);
  ReportSources in;
  in.meta_source = (dir / "experiment.json").string();
  in.planning_source = (dir / "planning.json").string();
  in.trials_source = (dir / "trials.csv").string();
  in.timing_source = (dir / "timing.json").string();
  in.meta_text = ReadFileText(in.meta_source, kNotAnOutput);
  in.planning_text = ReadFileText(in.planning_source, kNotAnOutput);
  in.trials_text = ReadFileText(in.trials_source, kNotAnOutput);
  std::error_code ec;
  if (fs::is_regular_file(in.timing_source, ec)) in.timing_text = ReadFileText(in.timing_source, kNotAnOutput);
  const Report report = RenderReport(in);
  // All or nothing: a report that cannot be written whole leaves the one before.
  std::vector<std::pair<std::string, std::string>> files;
  files.reserve(report.files.size());
  for (const auto& [file, text] : report.files) files.emplace_back((dir / file).string(), text);
  WriteFilesAtomic(std::move(files));
  return report.info;
}

std::vector<SummaryRow> SummarizeFolder(const std::string& dir) {
  const fs::path p = fs::path(dir) / "trials.csv";
  return SummarizeTrials(ReadFileText(p.string(), kNotAnOutput), p.string());
}

}  // namespace trigrasp::experiment
