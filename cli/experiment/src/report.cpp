#include "trigrasp/experiment/report.hpp"

#include "json_text.hpp"
#include "report_parts.hpp"

#include "trigrasp/planner/object.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <utility>

// The report of an experiment folder put together: summary.csv and
// summary.json, Table I, Table II with its plots, the analysis
// (report_analysis.cpp) and the folder's README.md.
namespace trigrasp::experiment {
namespace fs = std::filesystem;
using report_parts::Emit;
using report_parts::json;
using report_parts::Latex;
using report_parts::LatexFloat;
using report_parts::MetaView;
using report_parts::SecondsText;

namespace {

// What a missing file of an output folder says.
constexpr const char* kNotAnOutput = "read (not an experiment output folder?)";

// What the parts of the report share: the meta data, the rows by cell and
// whether the report is partial.
struct ReportContext {
  explicit ReportContext(const MetaView& m) : meta(m) {}
  const MetaView& meta;
  std::map<std::string, const SummaryRow*> by_key;  // rows by CellKey
  std::string partial;                              // "" or "PARTIAL: n of m cells of the matrix missing"
  std::string partial_paragraph;                    // the paragraph Tables I and II print under their caption

  // The row of one cell, nullptr when it has none.
  const SummaryRow* Find(const std::string& o, const std::string& mu, const std::string& method, const std::string& err,
                         const std::string& mag, const std::string& eng, const std::string& friction) const {
    const auto it = by_key.find(report_parts::CellKey(CellLabels{o, mu, method, err, mag, eng, friction}));
    return it == by_key.end() ? nullptr : it->second;
  }
};

// summary.csv and summary.json: one row per cell.
void RenderSummary(const ReportContext& cx, const std::vector<SummaryRow>& rows, const ReportInfo& info,
                   Report& report) {
  const MetaView& meta = cx.meta;
  std::ostringstream csv;
  // The friction error column only with the axis: a folder without it renders as before.
  const bool friction = meta.friction_axis;
  csv << "object,mu,method,position_error," << (friction ? "friction_error," : "")
      << "magnitude,engine,trials,valid,held,held_rate,ci95_low,ci95_high,"
         "analytic_fc,agreement,no_grasp,rejected,contact_stream\n";
  json jrows = json::array();
  for (const auto& r : rows) {
    CellLabels l{r.object, r.mu, r.method, r.position_error, r.magnitude, r.engine};
    const std::string stream = Hex64(ContactStream(l));
    const double agreement = r.valid ? static_cast<double>(r.agree) / static_cast<double>(r.valid) : 0.0;
    csv << r.object << ',' << r.mu << ',' << r.method << ',' << r.position_error << ','
        << (friction ? r.friction_error + "," : "") << r.magnitude << ',' << r.engine << ',' << r.trials << ','
        << r.valid << ',' << r.held << ',' << Printf("%.6f", r.rate) << ',' << Printf("%.6f", r.ci_low) << ','
        << Printf("%.6f", r.ci_high) << ',' << r.analytic_fc << ',' << Printf("%.6f", agreement) << ',' << r.no_grasp
        << ',' << r.rejected << ',' << stream << '\n';
    json j;
    j["row"] = RowName(r);
    j["object"] = r.object;
    j["mu"] = r.mu;
    j["method"] = r.method;
    j["position_error"] = r.position_error;
    if (friction) j["friction_error"] = r.friction_error;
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
  Emit(report, "summary.csv", csv.str());
  json s = meta.summary;
  s["cells_in_matrix"] = meta.cells.size();
  s["cells_present"] = rows.size();
  if (!info.missing.empty()) {
    s["partial"] = true;
    s["partial_note"] = cx.partial;
    s["cells_missing"] = info.missing;
  }
  s["rows"] = jrows;
  Emit(report, "summary.json", s.dump(2) + "\n");
}

// ---- Table I: planner results beside the paper's ----

// Table I's caption, which the Markdown and the LaTeX both print: it claims
// published numbers and planning times only where the folder has them.
std::string Table1Caption(const MetaView& meta, bool timed) {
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
  caption += !timed ? "Planning time: not measured in this run (-; [report] planning_time = true measures it)."
                    : "Planning time: wall time of the planner alone, the fastest of 3 runs.";
  caption += " Seed " + std::to_string(meta.seed) + ".";
  return caption;
}

// "12.3 / 4.5 / 6.7" from an [I, J, K] array of percentages ("-": none).
std::string LengthsText(const json& percent) {
  if (!percent.is_array()) return "-";
  std::string out;
  for (const auto& v : percent) out += (out.empty() ? "" : " / ") + Printf("%.1f", v.get<double>());
  return out;
}

// The length of the paper's region @p k on the plan's object, when
// planning.json has it.
json PublishedLength(const json& p, int k) {
  json none;
  if (!p.contains("published_length_percent")) return none;
  const json& all = p.at("published_length_percent");
  return k < static_cast<int>(all.size()) ? all.at(static_cast<size_t>(k)) : none;
}

// The planners of the plan @p p, in planning.json's order ([planner]
// method's first).
std::vector<std::string> PlanPlanners(const MetaView& meta, const json& p) {
  std::vector<std::string> planners;
  for (const auto& g : p.at("grasps")) {
    const std::string pl = g.contains("planner") ? g.at("planner").get<std::string>() : meta.planner;
    if (std::find(planners.begin(), planners.end(), pl) == planners.end()) planners.push_back(pl);
  }
  for (const std::string& pl : meta.planners) {
    if (std::find(planners.begin(), planners.end(), pl) == planners.end()) planners.push_back(pl);
  }
  if (planners.empty()) planners.push_back(meta.planner);
  return planners;
}

// One plan's table title, in Markdown and in LaTeX: the object, its samples,
// mu, each planner's planning time and the best-quality triple.
std::pair<std::string, std::string> PlanTitles(const MetaView& meta, const json& p,
                                               const std::map<std::string, double>& planning_seconds) {
  const std::string object = p.at("object").get<std::string>();
  const std::string mu = p.at("mu").get<std::string>();
  std::string title = object + " (" + std::to_string(JsonInt(p.at("samples"), "samples")) + " samples), mu = " + mu;
  std::string title_tex = "\\textit{" + Latex(object) + "} (" + std::to_string(JsonInt(p.at("samples"), "samples")) +
                          " samples), $\\mu = " + mu + "$";
  const std::vector<std::string> planners = PlanPlanners(meta, p);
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
    const std::string triple = "(" + std::to_string(JsonInt(b.at("samples").at(0), "best_quality samples")) + ", " +
                               std::to_string(JsonInt(b.at("samples").at(1), "best_quality samples")) + ", " +
                               std::to_string(JsonInt(b.at("samples").at(2), "best_quality samples")) + ")";
    title +=
        "; Ferrari-Canny best sample triple " + triple + ", quality " + Printf("%.4f", b.at("quality").get<double>());
    title_tex +=
        "; Ferrari-Canny best sample triple " + triple + ", quality " + Printf("%.4f", b.at("quality").get<double>());
  }
  return {title, title_tex};
}

// The paper's published rows of the plan's object: into @p t where the
// paper's object is ours, else into @p note (for a note under the table).
void AddPublishedRows(const MetaView& meta, const json& p, TextTable& t, std::string& note) {
  const std::string object = p.at("object").get<std::string>();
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
                                         LengthsText(PublishedLength(p, k - 1))};
      if (same) {
        t.rows.push_back(row);
      } else {
        note += std::string(note.empty() ? "" : "; ") + "cell " + std::to_string(k) + ": cell i " + row[1] +
                ", cell j " + row[2] + ", I " + row[4] + ", J " + row[5] + ", K " + row[6] + ", shortest " + row[7];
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
}

// Our grasps of the plan, one row each, under their planner and rank.
void AddOurRows(const MetaView& meta, const json& p, TextTable& t) {
  const std::vector<std::string> planners = PlanPlanners(meta, p);
  for (const auto& g : p.at("grasps")) {
    // The optimal planner grows no grasp from a cell: "-".
    const bool cell = g.contains("cell_i");
    const std::string pl = g.contains("planner") ? g.at("planner").get<std::string>() : meta.planner;
    t.rows.push_back({(planners.size() > 1 ? "ours (" + pl + "), rank " : std::string("ours, rank ")) +
                          std::to_string(JsonInt(g.at("rank"), "rank")),
                      cell ? g.at("cell_i").get<std::string>() : "-", cell ? g.at("cell_j").get<std::string>() : "-",
                      cell ? std::to_string(JsonInt(g.at("cell_c"), "cell_c")) : "-", g.at("I").get<std::string>(),
                      g.at("J").get<std::string>(), g.at("K").get<std::string>(),
                      std::to_string(JsonInt(g.at("shortest"), "shortest")),
                      LengthsText(g.contains("length_percent") ? g.at("length_percent") : json())});
  }
  if (p.at("grasps").empty()) t.rows.push_back({"ours", "-", "-", "-", "-", "-", "-", "none found", "-"});
}

// table1.md and table1.tex: a table (a LaTeX group) per plan of planning.json.
void RenderTable1(const ReportContext& cx, const json& planning, const std::string& planning_source,
                  const std::map<std::string, double>& planning_seconds, Report& report) {
  const MetaView& meta = cx.meta;
  const std::string& partial = cx.partial;
  const std::string caption = Table1Caption(meta, !planning_seconds.empty());
  std::string md = "# Table I: independent regions\n\n" + caption + "\n\n" + cx.partial_paragraph;
  LatexFloat tex;
  tex.caption = Latex((partial.empty() ? "" : partial + ". ") + caption);
  tex.label = "tab:regions";
  tex.columns = "@{}lllrlllrr@{}";
  tex.head = {"Source & Cell $i$ & Cell $j$ & $\\mathcal{C}$ & $I$ & $J$ & $K$ & Shortest & Length (\\% of $P$) \\\\"};
  ReadJsonFields(planning_source, [&] {
    for (const auto& p : planning) {
      auto [title, title_tex] = PlanTitles(meta, p, planning_seconds);
      TextTable t;
      t.caption = (partial.empty() ? "" : partial + ". ") + title;
      t.header = {"Source", "Cell i", "Cell j", "C", "I", "J", "K", "Shortest", "Length I / J / K (% of P)"};
      std::string note;  // the paper's numbers of a different object, for a note under the table
      AddPublishedRows(meta, p, t, note);
      if (!note.empty()) {
        const std::string mark = "\\textsuperscript{" + std::string(1, static_cast<char>('a' + tex.notes.size())) + "}";
        title_tex += mark;
        tex.notes.push_back(mark + Latex(note));
      }
      AddOurRows(meta, p, t);
      md += MarkdownTable(t);
      if (!note.empty()) md += "Note: " + note + "\n\n";
      LatexFloat::Group group;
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
  Emit(report, "table1.md", md);
  Emit(report, "table1.tex", report_parts::Render(tex, 9));
}

// ---- Table II and its plots: held rates per object, mu and engine ----

// The axes of Table II and its plots: the error sweep (at the plot
// magnitude) and the magnitude sweep (at the plot error), and which method
// and error combinations the matrix has.
struct Table2Axes {
  std::string pm, pe;  // the plot magnitude and the plot error
  std::vector<std::string> errors, magnitudes, methods;
  // One magnitude: its column would repeat the error sweep's, so no
  // magnitude sweep is drawn or tabled.
  bool magnitude_sweep = false;
  std::vector<std::string> swept_magnitudes;  // magnitudes when magnitude_sweep, else none
  std::string caption_prefix;                 // "" or the partial note and ". "
  // "method|error" of the matrix's cells: "-" marks the others. Folders
  // written before every method had the error axis hold regions cells at the
  // error "region": they get an "in region" column.
  std::set<std::string> in_matrix;
  bool region_column = false;
  int ncols = 0;  // LaTeX columns

  explicit Table2Axes(const ReportContext& cx)
      : pm(Printf("%.6g", cx.meta.plot_magnitude)), pe(Printf("%.6g", cx.meta.plot_error)), errors(cx.meta.errors),
        magnitudes(cx.meta.magnitudes), methods(cx.meta.methods), magnitude_sweep(magnitudes.size() > 1),
        swept_magnitudes(magnitude_sweep ? magnitudes : std::vector<std::string>{}),
        caption_prefix(cx.partial.empty() ? "" : cx.partial + ". ") {
    for (const auto& c : cx.meta.cells) in_matrix.insert(c.key.method + "|" + c.key.position_error);
    region_column = std::any_of(cx.meta.cells.begin(), cx.meta.cells.end(),
                                [](const auto& c) { return c.key.position_error == "region"; });
    ncols = (region_column ? 2 : 1) + static_cast<int>(errors.size() + swept_magnitudes.size());
  }
  bool Has(const std::string& m, const std::string& e) const { return in_matrix.count(m + "|" + e) > 0; }
  // The error of a method's magnitude sweep: the plot error, or "region".
  std::string SweepError(const std::string& m) const { return Has(m, pe) ? pe : std::string("region"); }
};

// A cell's text: "-" where it does not apply; a cell that applies but has
// no rows is missing.
std::string CellText(const SummaryRow* r, bool applicable, bool latex) {
  if (!applicable) return "-";
  return r ? report_parts::RateText(*r, latex) : "missing";
}

// Table II's caption, which the Markdown and the LaTeX both print.
std::string Table2Caption(const MetaView& meta, const Table2Axes& ax) {
  const std::string& pm = ax.pm;
  const std::string& pe = ax.pe;
  const bool magnitude_sweep = ax.magnitude_sweep;
  // One caption, which the Markdown and the LaTeX both print.
  return "Held rate of each grasp method (a grasp is held when it resists every disturbance direction), its Wilson "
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
}

// A table's or plot's title of one object, mu and engine (and friction
// error, in a matrix with that axis).
std::string GroupTag(const MetaView& meta, const std::string& object, const std::string& mu, const std::string& engine,
                     const std::string& friction) {
  return object + ", mu = " + mu + ", " + engine + (meta.friction_axis ? ", friction error " + friction : "");
}

// The Markdown tables of one object, mu, engine and friction error.
std::string Table2Markdown(const ReportContext& cx, const Table2Axes& ax, const std::string& object,
                           const std::string& mu, const std::string& engine, const std::string& friction) {
  const std::string tag = GroupTag(cx.meta, object, mu, engine, friction);
  std::string md;
  {
    TextTable t;
    t.caption = ax.caption_prefix + "Held rate vs positioning error: " + tag + ", magnitude " + ax.pm;
    t.header = {"Method"};
    if (ax.region_column) t.header.emplace_back("in region");
    for (const auto& e : ax.errors) t.header.push_back("e = " + e);
    for (const auto& m : ax.methods) {
      std::vector<std::string> row{m};
      if (ax.region_column)
        row.push_back(CellText(cx.Find(object, mu, m, "region", ax.pm, engine, friction), ax.Has(m, "region"), false));
      for (const auto& e : ax.errors)
        row.push_back(CellText(cx.Find(object, mu, m, e, ax.pm, engine, friction), ax.Has(m, e), false));
      t.rows.push_back(row);
    }
    md += MarkdownTable(t);
  }
  if (ax.magnitude_sweep) {
    TextTable t;
    t.caption = ax.caption_prefix + "Held rate vs disturbance magnitude: " + tag + ", positioning error " + ax.pe;
    t.header = {"Method"};
    for (const auto& g : ax.magnitudes) t.header.push_back("magnitude " + g);
    for (const auto& m : ax.methods) {
      std::vector<std::string> row{m + (ax.SweepError(m) == "region" ? " (in region)" : "")};
      for (const auto& g : ax.magnitudes) {
        row.push_back(CellText(cx.Find(object, mu, m, ax.SweepError(m), g, engine, friction),
                               ax.Has(m, ax.SweepError(m)), false));
      }
      t.rows.push_back(row);
    }
    md += MarkdownTable(t);
  }
  return md;
}

// The LaTeX group of one object, mu, engine and friction error: the error
// sweep then the magnitude sweep side by side.
LatexFloat::Group Table2Group(const ReportContext& cx, const Table2Axes& ax, const std::string& object,
                              const std::string& mu, const std::string& engine, const std::string& friction) {
  LatexFloat::Group group;
  group.title = "\\textit{" + Latex(object) + "}, $\\mu = " + mu + "$, " + Latex(engine) +
                (cx.meta.friction_axis ? ", friction error " + friction : "");
  const auto cell = [](const SummaryRow* r, bool applicable) {
    const std::string c = CellText(r, applicable, true);
    return c == "-" ? std::string("--") : c;
  };
  for (const auto& m : ax.methods) {
    std::vector<std::string> row{Latex(m)};
    if (ax.region_column)
      row.push_back(cell(cx.Find(object, mu, m, "region", ax.pm, engine, friction), ax.Has(m, "region")));
    for (const auto& e : ax.errors)
      row.push_back(cell(cx.Find(object, mu, m, e, ax.pm, engine, friction), ax.Has(m, e)));
    for (const auto& g : ax.swept_magnitudes) {
      row.push_back(cell(cx.Find(object, mu, m, ax.SweepError(m), g, engine, friction), ax.Has(m, ax.SweepError(m))));
    }
    group.rows.push_back(row);
  }
  return group;
}

// plots/rate_vs_error_*.svg and, with a magnitude sweep,
// plots/rate_vs_magnitude_*.svg of one object, mu, engine and friction error.
void Table2Plots(const ReportContext& cx, const Table2Axes& ax, const std::string& object, const std::string& mu,
                 const std::string& engine, const std::string& friction, Report& report) {
  using report_parts::MethodColor;
  using report_parts::Num;
  using report_parts::PlotSeries;
  const std::string tag = GroupTag(cx.meta, object, mu, engine, friction);
  const std::string file_tag = PlotFileTag(CellLabels{object, mu, "", "", "", engine, friction});
  {
    std::vector<PlotSeries> series;
    std::vector<double> xt;
    xt.reserve(ax.errors.size());
    for (const auto& e : ax.errors) xt.push_back(Num(e));
    for (const auto& m : ax.methods) {
      PlotSeries s;
      s.band = !ax.Has(m, ax.errors.front()) && ax.Has(m, "region");
      s.name = s.band ? m + " (in region)" : m;
      s.color = MethodColor(ax.methods, m);
      if (s.band) {
        const SummaryRow* r = cx.Find(object, mu, m, "region", ax.pm, engine, friction);
        if (r && r->valid) s.points.push_back({0.0, r->rate, r->ci_low, r->ci_high});
      } else {
        for (const auto& e : ax.errors) {
          const SummaryRow* r = cx.Find(object, mu, m, e, ax.pm, engine, friction);
          if (r && r->valid) s.points.push_back({Num(e), r->rate, r->ci_low, r->ci_high});
        }
      }
      if (!s.points.empty()) series.push_back(s);
    }
    Emit(report, "plots/rate_vs_error_" + file_tag + ".svg",
         LinePlotSvg(ax.caption_prefix + "Held rate vs positioning error: " + tag + ", magnitude " + ax.pm,
                     "positioning error e (fraction of the perimeter)", xt, series));
  }
  if (ax.magnitude_sweep) {
    std::vector<PlotSeries> series;
    std::vector<double> xt;
    xt.reserve(ax.magnitudes.size());
    for (const auto& g : ax.magnitudes) xt.push_back(Num(g));
    for (const auto& m : ax.methods) {
      PlotSeries s;
      s.name = ax.SweepError(m) == "region" ? m + " (in region)" : m + " (e = " + ax.pe + ")";
      s.color = MethodColor(ax.methods, m);
      for (const auto& g : ax.magnitudes) {
        const SummaryRow* r = cx.Find(object, mu, m, ax.SweepError(m), g, engine, friction);
        if (r && r->valid) s.points.push_back({Num(g), r->rate, r->ci_low, r->ci_high});
      }
      if (!s.points.empty()) series.push_back(s);
    }
    Emit(report, "plots/rate_vs_magnitude_" + file_tag + ".svg",
         LinePlotSvg(ax.caption_prefix + "Held rate vs disturbance magnitude: " + tag,
                     "disturbance magnitude (relative to F)", xt, series));
  }
}

// table2.md, table2.tex and the per-cell plots.
void RenderTable2(const ReportContext& cx, Report& report) {
  const MetaView& meta = cx.meta;
  const Table2Axes ax(cx);
  const std::string caption = Table2Caption(meta, ax);
  std::string md = "# Table II: robustness of the grasp methods\n\n" + caption + "\n\n" + cx.partial_paragraph;
  LatexFloat tex;
  tex.caption = Latex(ax.caption_prefix + caption);
  tex.label = "tab:robustness";
  tex.columns = "@{}l" + std::string(static_cast<size_t>(ax.ncols - 1), 'c') + "@{}";
  const int e_last = (ax.region_column ? 2 : 1) + static_cast<int>(ax.errors.size());
  std::string h1 = " & \\multicolumn{" + std::to_string(ax.errors.size() + (ax.region_column ? 1 : 0)) +
                   "}{c}{Positioning error $e$ (magnitude " + ax.pm + ")}";
  std::string rules = "\\cmidrule(lr){2-" + std::to_string(e_last) + "}";
  if (ax.magnitude_sweep) {
    h1 += " & \\multicolumn{" + std::to_string(ax.magnitudes.size()) + "}{c}{Disturbance magnitude ($e = " + ax.pe +
          "$)}";
    rules += "\\cmidrule(l){" + std::to_string(e_last + 1) + "-" + std::to_string(ax.ncols) + "}";
  }
  h1 += " \\\\";
  std::string h2 = ax.region_column ? "Method & in region" : "Method";
  for (const auto& e : ax.errors) h2 += " & " + e;
  for (const auto& g : ax.swept_magnitudes) h2 += " & " + g;
  tex.head = {h1, rules, h2 + " \\\\"};
  // Object, mu, engine, friction error in order of first appearance.
  std::vector<std::array<std::string, 4>> groups;
  // From the matrix, not the rows, so a group with no trials at all still shows as missing.
  for (const auto& c : meta.cells) {
    const std::array<std::string, 4> g{c.key.object, c.key.mu, c.key.engine, c.key.friction_error};
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  }
  for (const auto& [object, mu, engine, friction] : groups) {
    md += Table2Markdown(cx, ax, object, mu, engine, friction);
    tex.groups.push_back(Table2Group(cx, ax, object, mu, engine, friction));
    Table2Plots(cx, ax, object, mu, engine, friction, report);
  }
  Emit(report, "table2.md", md);
  Emit(report, "table2.tex", report_parts::Render(tex, ax.ncols));
}

}  // namespace

// What a report file holds, by its name (a plot by its prefix).
std::string ReportFileText(const std::string& file) {
  static const std::array<std::pair<const char*, const char*>, 16> kFiles{{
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
      {"friction.md",
       "per method, pooled over the objects: the friction error at which the held rate falls below 0.95, and the "
       "region size of each method's grasp"},
      {"metrics.md", "each trial metric's AUC as a predictor of held, ranked, with bootstrap intervals over objects"},
      {"plots/metrics_roc.svg", "ROC curves of the trial metrics, per engine and mu"},
      {"plots/metrics_calibration.svg", "held rate per decile of each trial metric"},
      {"plots/rate_vs_error_", "held rate against the positioning error, one plot per object, mu and engine"},
      {"plots/rate_vs_magnitude_", "held rate against the disturbance magnitude, one plot per object, mu and engine"},
  }};
  for (const auto& [name, text] : kFiles) {
    if (file.rfind(name, 0) == 0) return text;
  }
  if (file == "plots/pooled_rate_vs_error.svg") return "held rate against the positioning error, pooled over objects";
  if (file == "plots/pooled_rate_vs_friction.svg") return "held rate against the friction error, pooled over objects";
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
  const MetaView meta = report_parts::ReadMeta(ParseJsonText(in.meta_text, in.meta_source), in.meta_source);
  const json planning = ParseJsonText(in.planning_text, in.planning_source);
  const std::map<std::string, double> planning_seconds =
      report_parts::ReadPlanningTimes(in.timing_text, in.timing_source, meta.planner);
  const std::vector<SummaryRow> rows = SummarizeTrials(in.trials_text, in.trials_source);
  ReportContext cx(meta);
  for (const auto& r : rows) cx.by_key[report_parts::CellKey(r)] = &r;
  Report report;
  // Cells of the matrix with no rows: the report is then partial and says so
  // in every table and plot, so a shard or a --partial merge is never taken
  // for the experiment.
  ReportInfo& info = report.info;
  info.cells_in_matrix = static_cast<int>(meta.cells.size());
  for (const auto& c : meta.cells) {
    if (!cx.by_key.count(report_parts::CellKey(c.key))) info.missing.push_back(c.id);
  }
  cx.partial = info.missing.empty() ? ""
                                    : "PARTIAL: " + std::to_string(info.missing.size()) + " of " +
                                          std::to_string(info.cells_in_matrix) + " cells of the matrix missing";
  cx.partial_paragraph =
      cx.partial.empty() ? ""
                         : "**" + cx.partial + "** (a shard or a partial merge; missing cells show as `missing`).\n\n";
  RenderSummary(cx, rows, info, report);
  RenderTable1(cx, planning, in.planning_source, planning_seconds, report);
  RenderTable2(cx, report);
  report_parts::RenderAnalysis(meta, planning, in.planning_source, rows, cx.partial, report);
  report_parts::RenderMetrics(meta, in.trials_text, in.trials_source, cx.partial, report);
  Emit(report, "README.md", FolderReadme(meta, report.files, !in.timing_text.empty()));
  return report;
}

ReportInfo WriteReport(const std::string& dir) { return WriteReportFiles(dir).info; }

Report WriteReportFiles(const std::string& dir_text) {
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
  return report;
}

std::vector<SummaryRow> SummarizeFolder(const std::string& dir) {
  const fs::path p = fs::path(dir) / "trials.csv";
  return SummarizeTrials(ReadFileText(p.string(), kNotAnOutput), p.string());
}

}  // namespace trigrasp::experiment
