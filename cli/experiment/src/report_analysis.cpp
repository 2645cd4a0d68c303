#include "json_text.hpp"
#include "report_parts.hpp"

#include "trigrasp/experiment/analysis.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

// The analysis across cells (analysis.hpp's thresholds and pairwise tests
// applied to a folder's rows): thresholds.md, appendix.md, pairwise.md,
// analysis.json and the headline figure.
namespace trigrasp::experiment::report_parts {
namespace {

constexpr double kTarget = 0.95;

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

// What every part of the analysis reads: the rows by cell, the objects,
// the numeric error grid, the region half-widths and the shared texts.
struct AnalysisInput {
  explicit AnalysisInput(const MetaView& m) : meta(m) {}
  const MetaView& meta;
  std::map<std::string, const SummaryRow*> by;         // counts by cell key
  std::vector<std::string> objects;                    // in the matrix's order
  std::vector<std::pair<double, std::string>> levels;  // the numeric error levels, ascending
  double grid_min = 0.0, grid_max = 0.0;               // their range
  std::map<std::string, double> half_width;            // "object|mu|planner" -> h (fraction of P)
  std::string caption_prefix, protocol_line, partial_paragraph;

  // Held and valid trials of one cell (0, 0 when it has no rows).
  std::pair<long long, long long> Counts(const std::string& o, const std::string& mu, const std::string& m,
                                         const std::string& e, const std::string& g, const std::string& x) const {
    const auto it = by.find(CellKey(CellLabels{o, mu, m, e, g, x}));
    return it == by.end() ? std::pair<long long, long long>{0, 0} : std::pair{it->second->held, it->second->valid};
  }
  // The held and valid trials at each error level, summed over the objects.
  std::vector<ErrorLevel> PooledLevels(const std::string& mu, const std::string& m, const std::string& g,
                                       const std::string& x) const {
    std::vector<ErrorLevel> lv;
    for (const auto& [e, label] : levels) {
      ErrorLevel l{e, 0, 0};
      for (const auto& o : objects) {
        const auto [h, v] = Counts(o, mu, m, label, g, x);
        l.held += h;
        l.valid += v;
      }
      lv.push_back(l);
    }
    return lv;
  }
  // The half-width of the grasp method @p m's planner places fingers on (NaN when unknown).
  double HalfWidth(const std::string& o, const std::string& mu, const std::string& m) const {
    const auto a = meta.arm_planner.find(m);
    const std::string pl = a != meta.arm_planner.end() && !a->second.empty() ? a->second : meta.planner;
    const auto it = half_width.find(o + "|" + mu + "|" + pl);
    return it == half_width.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  }
};

// Region half-width h (fraction of P) per object, mu and planner: half the
// shortest certified arc of the grasp the regions arms use.
std::map<std::string, double> ReadHalfWidths(const MetaView& meta, const json& planning,
                                             const std::string& planning_source) {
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
  return half_width;
}

AnalysisInput MakeAnalysisInput(const MetaView& meta, const json& planning, const std::string& planning_source,
                                const std::vector<SummaryRow>& rows, const std::string& partial) {
  AnalysisInput in(meta);
  // The numeric error levels, ascending (a legacy "region" level is not one).
  for (const auto& e : meta.errors) in.levels.emplace_back(Num(e), e);
  std::sort(in.levels.begin(), in.levels.end());
  if (in.levels.empty()) return in;
  in.grid_min = in.levels.front().first;
  in.grid_max = in.levels.back().first;
  in.caption_prefix = partial.empty() ? "" : partial + ". ";
  in.protocol_line = "Seed " + std::to_string(meta.seed) + ", " + std::to_string(meta.trials_per_cell) +
                     " trials per cell; " + meta.versions + "; protocol: " + meta.protocol_text + ".\n\n";
  in.partial_paragraph =
      partial.empty() ? "" : "**" + partial + "**: every number below is of the cells present only.\n\n";
  for (const auto& r : rows) in.by[CellKey(r)] = &r;
  for (const auto& c : meta.cells)
    if (std::find(in.objects.begin(), in.objects.end(), c.key.object) == in.objects.end())
      in.objects.push_back(c.key.object);
  in.half_width = ReadHalfWidths(meta, planning, planning_source);
  return in;
}

// thresholds.md: per magnitude and engine, a table of each method's
// threshold at each mu, pooled over the objects; their numbers into @p jpooled.
std::string ThresholdsMarkdown(const AnalysisInput& in, json& jpooled) {
  const MetaView& meta = in.meta;
  std::string md = "# The positioning error at which the held rate falls below 0.95\n\n" + in.partial_paragraph +
                   "Per method, the held rate pooled over the " + std::to_string(in.objects.size()) +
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
                   in.protocol_line;
  for (const auto& g : meta.magnitudes) {
    for (const auto& x : meta.engine_names) {
      TextTable t;
      t.caption = in.caption_prefix +
                  "Error at which the held rate falls below 0.95 (fraction of P), pooled over the "
                  "objects: magnitude " +
                  g + ", " + x;
      t.header = {"Method"};
      for (const auto& mu : meta.mus) t.header.push_back("mu = " + mu);
      for (const auto& m : meta.methods) {
        std::vector<std::string> row{m};
        for (const auto& mu : meta.mus) {
          const std::vector<ErrorLevel> lv = in.PooledLevels(mu, m, g, x);
          const ErrorThreshold th = EstimateErrorThreshold(lv, kTarget);
          row.push_back(ThresholdText(th, in.grid_min, in.grid_max));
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
      md += MarkdownTable(t);
    }
  }
  return md;
}

// The headline figure: pooled held rate against the error, a panel per mu
// (columns) and engine (rows), at the plot magnitude.
std::string PooledFigure(const AnalysisInput& in) {
  const MetaView& meta = in.meta;
  const std::string pm = Printf("%.6g", meta.plot_magnitude);
  // The levels equally spaced (they are usually geometric), labelled with their values.
  std::vector<double> xt;
  std::vector<std::string> tick_labels;
  for (size_t k = 0; k < in.levels.size(); ++k) {
    xt.push_back(static_cast<double>(k));
    tick_labels.push_back(in.levels[k].second);
  }
  std::vector<Panel> panels;
  for (const auto& x : meta.engine_names) {
    for (const auto& mu : meta.mus) {
      Panel panel;
      panel.title = "mu = " + mu + ", " + x;
      for (const auto& m : meta.methods) {
        PlotSeries s;
        s.name = m;
        s.color = MethodColor(meta.methods, m);
        const std::vector<ErrorLevel> lv = in.PooledLevels(mu, m, pm, x);
        for (size_t k = 0; k < lv.size(); ++k) {
          if (lv[k].valid == 0) continue;
          const auto ci = sim::WilsonInterval(lv[k].held, lv[k].valid);
          s.points.push_back({static_cast<double>(k),
                              static_cast<double>(lv[k].held) / static_cast<double>(lv[k].valid), ci.first, ci.second});
        }
        if (!s.points.empty()) panel.series.push_back(s);
      }
      panels.push_back(panel);
    }
  }
  return PanelPlotSvg(in.caption_prefix + "Held rate vs positioning error, pooled over " +
                          std::to_string(in.objects.size()) + " objects (magnitude " + pm + "; dotted: 0.95; seed " +
                          std::to_string(meta.seed) + ")",
                      "error e (fraction of P), levels equally spaced", xt, panels,
                      static_cast<int>(std::max<size_t>(1, meta.mus.size())), kTarget, tick_labels);
}

// One method's cell of the appendix: the threshold in fractions of P and
// in half-widths; its numbers into @p jobjects.
std::string AppendixCell(const AnalysisInput& in, const std::string& o, const std::string& mu, const std::string& m,
                         const std::string& g, const std::string& x, json& jobjects) {
  std::vector<ErrorLevel> lv;
  for (const auto& [e, label] : in.levels) {
    const auto [h, v] = in.Counts(o, mu, m, label, g, x);
    lv.push_back({e, h, v});
  }
  const ErrorThreshold th = EstimateErrorThreshold(lv, kTarget);
  const double hw = in.HalfWidth(o, mu, m);
  std::string cell = ThresholdText(th, in.grid_min, in.grid_max);
  if (th.levels > 0 && std::isfinite(th.estimate)) {
    cell += " / " + (std::isnan(hw) ? std::string("-") : Printf("%.3g", th.estimate / hw) + " h");
  }
  json j = ThresholdJson(th);
  j["object"] = o;
  j["mu"] = mu;
  j["method"] = m;
  j["magnitude"] = g;
  j["engine"] = x;
  j["half_width_of_P"] = std::isnan(hw) ? json(nullptr) : json(std::stod(Printf("%.6g", hw)));
  jobjects.push_back(j);
  return cell;
}

// appendix.md: the thresholds per object, in fractions of P and in
// half-widths; their numbers into @p jobjects.
std::string AppendixMarkdown(const AnalysisInput& in, json& jobjects) {
  const MetaView& meta = in.meta;
  std::string app = "# Appendix: per-object thresholds\n\n" + in.partial_paragraph +
                    "The error at which each method's held rate on one object falls below 0.95, computed as in "
                    "`thresholds.md` from that object's cells (so with far fewer trials per level: a level of " +
                    std::to_string(in.meta.trials_per_cell) +
                    " trials cannot be confidently at or above 0.95 unless it has enough of them, and the low end "
                    "is then open). Each entry: `estimate [low, high]` in fractions of the perimeter P, then `/` the "
                    "estimate in units of the region half-width h (half the shortest certified arc of the grasp the "
                    "method's planner places fingers on; for best_quality and random_fc the half-width of the '" +
                    in.meta.planner + "' planner's grasp). `h/P` columns: the half-width of each planner's grasp.\n\n" +
                    in.protocol_line;
  std::vector<std::string> planners = meta.planners.empty() ? std::vector<std::string>{meta.planner} : meta.planners;
  for (const auto& g : meta.magnitudes) {
    for (const auto& x : meta.engine_names) {
      TextTable t;
      t.caption =
          in.caption_prefix + "Per object: error at which the held rate falls below 0.95, magnitude " + g + ", " + x;
      t.header = {"Object", "mu"};
      for (const auto& pl : planners) t.header.push_back("h/P " + pl);
      for (const auto& m : meta.methods) t.header.push_back(m);
      for (const auto& o : in.objects) {
        for (const auto& mu : meta.mus) {
          std::vector<std::string> row{o, mu};
          for (const auto& pl : planners) {
            const auto it = in.half_width.find(o + "|" + mu + "|" + pl);
            row.push_back(it == in.half_width.end() ? "-" : Printf("%.3g", it->second));
          }
          for (const auto& m : meta.methods) row.push_back(AppendixCell(in, o, mu, m, g, x, jobjects));
          t.rows.push_back(row);
        }
      }
      app += MarkdownTable(t);
    }
  }
  return app;
}

// pairwise.md: sign tests between the methods. A stratum is one object, mu
// and error: its cells of different magnitudes and engines share contacts
// (one contact stream), so they are summed, not counted as independent;
// different strata use different streams. Their numbers into @p jp.
std::string PairwiseMarkdown(const AnalysisInput& in, const std::vector<SummaryRow>& rows, json& jp) {
  std::vector<StratumCounts> strata;
  for (const auto& r : rows) {
    if (r.position_error == "region") continue;
    strata.push_back({r.object + "|" + r.mu + "|" + r.position_error, r.method, r.held, r.valid});
  }
  const std::vector<PairwiseTest> tests = ComparePairwise(in.meta.methods, strata);
  std::string pw = "# Pairwise tests between methods\n\n" + in.partial_paragraph +
                   "For each pair of methods a and b: the strata are the (object, mu, positioning error) "
                   "combinations where both have valid trials; in each, the held counts are summed over the "
                   "magnitudes and engines (those cells share the trials' contacts, so they are not independent; "
                   "different strata draw from different contact streams). A stratum is a win for a when a's held "
                   "rate is higher. Under \"no difference\" wins are a fair coin: the two-sided exact sign test "
                   "(McNemar's test on the paired strata) gives p. The p-values of all pairs are adjusted together "
                   "by Holm's step-down method (family-wise error rate); a difference is significant at 0.05 when "
                   "the adjusted p is below 0.05. The pooled held rates are over the strata of the pair.\n\n" +
                   in.protocol_line;
  TextTable t;
  t.caption = in.caption_prefix + "Pairwise sign tests, Holm-adjusted over " + std::to_string(tests.size()) + " pairs";
  t.header = {"a", "b", "strata", "a higher", "b higher", "ties", "held a", "held b", "p", "p (Holm)", "at 0.05"};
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
  pw += MarkdownTable(t);
  return pw;
}

}  // namespace

// The analysis across cells: thresholds.md (the error at which each
// method's held rate, pooled over the objects, falls below 0.95),
// appendix.md (the same per object, in fractions of the perimeter and in
// region half-widths), pairwise.md (sign tests between methods over
// independent strata, Holm-adjusted), analysis.json (all of it), and the
// headline figure plots/pooled_rate_vs_error.svg (a panel per mu and
// engine). Rendered from the same files as every table.
void RenderAnalysis(const MetaView& meta, const json& planning, const std::string& planning_source,
                    const std::vector<SummaryRow>& rows, const std::string& partial, Report& report) {
  const AnalysisInput in = MakeAnalysisInput(meta, planning, planning_source, rows, partial);
  if (in.levels.empty()) return;
  json jout;
  jout["target"] = kTarget;
  jout["seed"] = in.meta.seed;
  jout["trials_per_cell"] = in.meta.trials_per_cell;
  jout["engines"] = in.meta.versions;
  jout["protocol"] = in.meta.protocol_text;
  if (!partial.empty()) jout["partial"] = partial;
  jout["threshold_method"] =
      "estimate: the first crossing of the observed held rates below the target, linearly interpolated between "
      "the levels around it; interval [low, high]: low = the largest level below high whose Wilson 95% lower "
      "bound is >= the target, high = the smallest level whose Wilson 95% upper bound is below it (pointwise, "
      "not simultaneous over the grid); 'below the grid' / 'above the grid': open ends";
  json jpooled = json::array();
  const std::string thresholds = ThresholdsMarkdown(in, jpooled);
  jout["pooled"] = jpooled;
  Emit(report, "plots/pooled_rate_vs_error.svg", PooledFigure(in));
  Emit(report, "thresholds.md", thresholds);
  json jobjects = json::array();
  Emit(report, "appendix.md", AppendixMarkdown(in, jobjects));
  jout["per_object"] = jobjects;
  json jp = json::array();
  const std::string pairwise = PairwiseMarkdown(in, rows, jp);
  jout["pairwise_test"] =
      "two-sided exact sign test over (object, mu, error) strata, held counts summed over magnitudes and engines; "
      "Holm-adjusted over every pair";
  jout["pairwise"] = jp;
  Emit(report, "pairwise.md", pairwise);
  Emit(report, "analysis.json", jout.dump(2) + "\n");
}

}  // namespace trigrasp::experiment::report_parts
