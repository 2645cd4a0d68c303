#include "json_text.hpp"
#include "report_parts.hpp"
#include "trials_csv.hpp"

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/roc.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

// metrics.md and its two figures: each trial metric (trials.csv's metric
// columns) as a predictor of held, by AUC with a bootstrap interval over
// the objects, ROC curves and held rate per metric decile.
namespace trigrasp::experiment::report_parts {

namespace {

// The bootstrap resamples of every interval.
constexpr int kReplicates = 2000;

// A metric as the analysis ranks it: its score is sign times the column's
// value (the least of the three for arc_distance), so that a higher score
// predicts held.
struct MetricDef {
  const char* name;
  const char* label;
  int sign;
};
constexpr std::array<MetricDef, 9> kMetrics{{
    {"quality_l1", "Ferrari-Canny quality L1", 1},
    {"quality_linf", "Ferrari-Canny quality Linf", 1},
    {"critical_mu", "critical friction mu* (lower predicts held)", -1},
    {"mu_ratio", "mu / mu*", 1},
    {"arc_distance", "least distance of a contact to its certified arc's nearest end", 1},
    {"margin_q", "the plan's margin Q", 1},
    {"plan_margin", "least quality over the plan's regions", 1},
    {"shortest_region", "shortest region (samples)", 1},
    {"shortest_arc", "shortest certified arc (fraction of P)", 1},
}};
constexpr size_t kMetricCount = kMetrics.size();

// One ok trial: its labels, held, and each metric's score (NaN where the
// metric does not apply).
struct Row {
  int object = 0, engine = 0, mu = 0;
  std::string position_error, friction_error;
  bool held = false;
  bool fc = false;  // analytic force closure at the simulated contacts
  std::array<double, kMetricCount> score{};
  double breaking = std::nan("");  // the weakest direction's breaking magnitude; NaN when not swept
};

double Field(const std::string& text, const std::string& where, const char* column) {
  if (text.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || std::isnan(v)) {
    throw InputError(where + ": " + column + " must be a number, got '" + text + "'");
  }
  return v;
}

// The index of @p name in @p list, appended when new.
int IndexOf(std::vector<std::string>& list, const std::string& name) {
  const auto it = std::find(list.begin(), list.end(), name);
  if (it != list.end()) return static_cast<int>(it - list.begin());
  list.push_back(name);
  return static_cast<int>(list.size()) - 1;
}

struct Trials {
  std::vector<Row> rows;
  std::vector<std::string> objects, engines, mus;
  bool friction = false;  // the friction_error column is there
  long long swept = 0;    // rows with a breaking magnitude ([sweep])
};

// The ok trials of trials.csv text; nullopt when it lacks a metric column.
std::optional<Trials> ReadTrials(const MetaView& meta, const std::string& text, const std::string& source) {
  Trials out;
  out.engines = meta.engine_names;
  out.mus = meta.mus;
  const bool complete = report_parts::ForEachTrialRow(
      text, source,
      [&](const CsvColumns& columns) {
        for (size_t i = kFirstMetricColumn; i < kTrialColumns.size(); ++i)
          if (!columns.Has(kTrialColumns[i])) return false;
        out.friction = columns.Has("friction_error");
        return true;
      },
      [&](const CsvColumns& columns, const std::vector<std::string>& f, const std::string& where) {
        if (columns.At(f, "status", where) != "ok") return;
        Row r;
        r.object = IndexOf(out.objects, columns.At(f, "object", where));
        r.engine = IndexOf(out.engines, columns.At(f, "engine", where));
        r.mu = IndexOf(out.mus, columns.At(f, "mu", where));
        r.position_error = columns.At(f, "position_error", where);
        if (out.friction) r.friction_error = columns.At(f, "friction_error", where);
        r.held = columns.At(f, "held", where) == "1";
        r.fc = columns.At(f, "analytic_fc", where) == "1";
        r.breaking = Field(columns.At(f, "breaking_magnitude", where), where, "breaking_magnitude");
        out.swept += std::isnan(r.breaking) ? 0 : 1;
        for (size_t m = 0; m < kMetricCount; ++m) {
          const std::string name = kMetrics[m].name;
          double v = 0.0;
          if (name == "arc_distance") {
            v = std::min({Field(columns.At(f, "arc_distance_1", where), where, "arc_distance_1"),
                          Field(columns.At(f, "arc_distance_2", where), where, "arc_distance_2"),
                          Field(columns.At(f, "arc_distance_3", where), where, "arc_distance_3")});
            if (columns.At(f, "arc_distance_1", where).empty()) v = std::nan("");
          } else {
            v = Field(columns.At(f, name, where), where, kMetrics[m].name);
          }
          r.score[m] = std::isnan(v) ? v : kMetrics[m].sign * v;
        }
        out.rows.push_back(std::move(r));
      });
  if (!complete) return std::nullopt;
  return out;
}

// The scored trials of metric @p m among the rows that @p keep selects.
template <typename Keep>
std::vector<ScoredTrial> Scored(const Trials& t, size_t m, const Keep& keep) {
  std::vector<ScoredTrial> out;
  for (const Row& r : t.rows) {
    if (!std::isnan(r.score[m]) && keep(r)) out.push_back({r.score[m], r.held, r.object});
  }
  return out;
}

// The AUC of metric @p m over a group named @p group (its bootstrap seed
// derives from the run seed and the group's name).
AucInterval GroupAuc(const MetaView& meta, const std::vector<ScoredTrial>& trials, const std::string& group, size_t m) {
  const std::uint64_t seed =
      sim::TrialSeed(meta.seed, Fnv1a64(std::string("metrics|") + group + "|" + kMetrics[m].name), 0);
  return BootstrapAuc(trials, kReplicates, seed);
}

std::string AucText(const AucInterval& a) {
  if (std::isnan(a.auc)) return "n/a";
  return Printf("%.3f", a.auc) +
         (std::isnan(a.low) ? "" : " [" + Printf("%.3f", a.low) + ", " + Printf("%.3f", a.high) + "]");
}

// A ranked table of every metric over the rows @p keep selects.
template <typename Keep>
TextTable RankedTable(const MetaView& meta, const Trials& t, const std::string& group, const std::string& caption,
                      const Keep& keep) {
  struct Entry {
    size_t m;
    AucInterval a;
  };
  std::vector<Entry> entries;
  for (size_t m = 0; m < kMetricCount; ++m) entries.push_back({m, GroupAuc(meta, Scored(t, m, keep), group, m)});
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    const double ax = std::isnan(x.a.auc) ? -1.0 : x.a.auc, ay = std::isnan(y.a.auc) ? -1.0 : y.a.auc;
    return ax > ay;
  });
  TextTable table;
  table.caption = caption;
  table.header = {"Rank", "Metric", "Column", "AUC [95% interval]", "Held", "Not held", "Objects"};
  int rank = 0;
  for (const Entry& e : entries) {
    table.rows.push_back({std::to_string(++rank), kMetrics[e.m].label, kMetrics[e.m].name, AucText(e.a),
                          std::to_string(e.a.positives), std::to_string(e.a.negatives), std::to_string(e.a.clusters)});
  }
  return table;
}

// A table of every metric's AUC (rows) at each level of a label (columns).
TextTable LevelTable(const MetaView& meta, const Trials& t, const std::string& label, const std::string& caption,
                     const std::vector<std::string>& levels, std::string Row::*field) {
  TextTable table;
  table.caption = caption;
  table.header = {"Metric"};
  for (const auto& l : levels) table.header.push_back(label + " = " + l);
  // What the AUCs discriminate: the held rate of the level's valid trials.
  std::vector<std::string> rate{"(held rate)"};
  for (const auto& l : levels) {
    long long held = 0, valid = 0;
    for (const Row& r : t.rows) {
      if (r.*field != l) continue;
      ++valid;
      held += r.held;
    }
    rate.push_back(
        Printf("%.3f (%lld/%lld)", valid ? static_cast<double>(held) / static_cast<double>(valid) : 0.0, held, valid));
  }
  table.rows.push_back(rate);
  for (size_t m = 0; m < kMetricCount; ++m) {
    std::vector<std::string> row{kMetrics[m].name};
    for (const auto& l : levels) {
      const auto trials = Scored(t, m, [&](const Row& r) { return r.*field == l; });
      row.push_back(AucText(GroupAuc(meta, trials, label + "=" + l, m)));
    }
    table.rows.push_back(row);
  }
  return table;
}

// Each metric's Spearman correlation with the breaking magnitude of the
// swept trials, for every engine and mu and over all of them.
TextTable BreakingTable(const Trials& t, const std::string& caption) {
  TextTable table;
  table.caption = caption;
  table.header = {"Metric", "all"};
  std::vector<std::pair<int, int>> groups{{-1, -1}};
  for (size_t e = 0; e < t.engines.size(); ++e)
    for (size_t m = 0; m < t.mus.size(); ++m) {
      groups.emplace_back(static_cast<int>(e), static_cast<int>(m));
      table.header.push_back(t.engines[e] + ", mu = " + t.mus[m]);
    }
  for (size_t k = 0; k < kMetricCount; ++k) {
    std::vector<std::string> row{kMetrics[k].name};
    for (const auto& [e, m] : groups) {
      std::vector<double> score, breaking;
      for (const Row& r : t.rows) {
        if (std::isnan(r.breaking) || std::isnan(r.score[k]) || (e >= 0 && (r.engine != e || r.mu != m))) continue;
        score.push_back(r.score[k]);
        breaking.push_back(r.breaking);
      }
      const double rho = SpearmanRho(score, breaking);
      row.push_back(std::isnan(rho) ? "n/a" : Printf("%+.3f (%zu)", rho, score.size()));
    }
    table.rows.push_back(row);
  }
  return table;
}

// The distinct values of @p field, in increasing numeric order.
std::vector<std::string> Levels(const Trials& t, std::string Row::*field) {
  std::vector<std::string> out;
  for (const Row& r : t.rows)
    if (std::find(out.begin(), out.end(), r.*field) == out.end()) out.push_back(r.*field);
  std::stable_sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) { return Num(a) < Num(b); });
  return out;
}

}  // namespace

void RenderMetrics(const MetaView& meta, const std::string& trials_text, const std::string& source,
                   const std::string& partial, Report& report) {
  const std::optional<Trials> read = ReadTrials(meta, trials_text, source);
  if (!read) return;
  const Trials& t = *read;
  const std::string prefix = partial.empty() ? "" : partial + ". ";
  std::string md =
      "# Which metric predicts held\n\n" + (partial.empty() ? "" : "**" + partial + "**.\n\n") +
      "Each metric of trials.csv's metric columns (docs/experiments.md) as a predictor of held: the area under its "
      "ROC curve (AUC, the Mann-Whitney probability that a held trial scores higher than a trial not held, ties "
      "counting one half; 0.5 is chance) over the valid trials where the metric applies, with a 95% percentile "
      "interval from " +
      std::to_string(kReplicates) +
      " bootstrap resamples of the objects (objects drawn with replacement, each with all its trials; seeded from "
      "the run seed " +
      std::to_string(meta.seed) +
      " and the group). critical_mu is scored negated (a lower mu* predicts held), so within one mu it ranks as "
      "mu_ratio does; arc_distance is the least of a trial's three; the arc and plan metrics apply to the regions "
      "and centres arms only. Pooled over every object, method, positioning error and magnitude" +
      std::string(t.friction ? ", friction error" : "") + " of the group.\n\n";
  md += MarkdownTable(RankedTable(meta, t, "all", prefix + "Every engine and mu", [](const Row&) { return true; }));
  // Beyond force closure: a trial that is not force closure at its
  // contacts scores 0 in both qualities and is rarely held, which every
  // quality ranks right; among the force-closure trials alone the AUC says
  // whether a metric predicts more than force closure.
  md += MarkdownTable(RankedTable(meta, t, "fc",
                                  prefix + "Every engine and mu, force-closure trials only (analytic_fc = 1)",
                                  [](const Row& r) { return r.fc; }));
  for (size_t e = 0; e < t.engines.size(); ++e) {
    for (size_t m = 0; m < t.mus.size(); ++m) {
      const std::string group = t.engines[e] + "|" + t.mus[m];
      md += MarkdownTable(RankedTable(meta, t, group, prefix + t.engines[e] + ", mu = " + t.mus[m], [&](const Row& r) {
        return r.engine == static_cast<int>(e) && r.mu == static_cast<int>(m);
      }));
    }
  }
  if (const auto levels = Levels(t, &Row::position_error); levels.size() > 1) {
    md += MarkdownTable(LevelTable(meta, t, "position_error", prefix + "AUC by positioning error (every engine and mu)",
                                   levels, &Row::position_error));
  }
  if (t.friction) {
    if (const auto levels = Levels(t, &Row::friction_error); levels.size() > 1) {
      md += MarkdownTable(LevelTable(meta, t, "friction_error", prefix + "AUC by friction error (every engine and mu)",
                                     levels, &Row::friction_error));
    }
  }
  // The continuous outcome where a sweep ran: how well each metric orders
  // the grasps by how much disturbance they take.
  if (t.swept > 0) {
    md +=
        "Where the spec sweeps ([sweep]): Spearman's rank correlation of each metric (scored as above) with the "
        "trial's breaking magnitude (its weakest direction's, relative to F), over the " +
        std::to_string(t.swept) +
        " swept trials where the metric applies (their number in brackets); +1: the metric orders the grasps "
        "as their breaking magnitudes do.\n\n";
    md += MarkdownTable(BreakingTable(t, prefix + "Rank correlation with the breaking magnitude"));
  }
  Emit(report, "metrics.md", md);

  // The ROC curves: a panel per engine and mu, a curve per metric (a metric
  // constant over the panel's trials has none: its AUC is 0.5). Within a
  // panel (one mu) mu*'s curve is mu_ratio's: it is drawn once, as mu_ratio.
  // Every panel lists every metric, so the legend (one panel's) names them all.
  std::vector<std::string> names;
  for (const auto& d : kMetrics)
    if (std::string(d.name) != "critical_mu") names.emplace_back(d.name);
  std::vector<Panel> roc;
  for (size_t e = 0; e < t.engines.size(); ++e) {
    for (size_t m = 0; m < t.mus.size(); ++m) {
      Panel p;
      p.title = t.engines[e] + ", mu = " + t.mus[m];
      for (size_t k = 0; k < kMetricCount; ++k) {
        if (std::find(names.begin(), names.end(), kMetrics[k].name) == names.end()) continue;
        const auto trials =
            Scored(t, k, [&](const Row& r) { return r.engine == static_cast<int>(e) && r.mu == static_cast<int>(m); });
        const auto curve = RocCurve(trials);
        PlotSeries s;
        s.name = kMetrics[k].name;
        s.color = MethodColor(names, s.name);
        s.markers = false;
        // No curve without both outcomes, nor for one threshold (a constant).
        if (curve.size() > 2)
          for (const auto& [fpr, tpr] : curve) s.points.push_back({fpr, tpr, tpr, tpr});
        p.series.push_back(s);
      }
      roc.push_back(p);
    }
  }
  const std::vector<double> unit{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  Emit(report, "plots/metrics_roc.svg",
       PanelPlotSvg(prefix + "ROC of each metric as a predictor of held",
                    "false positive rate (not held, predicted held)", unit, roc, 2, -1.0, {},
                    "true positive rate (held, predicted held)", true));

  // Calibration: a panel per metric, the held rate per decile of the metric
  // (Wilson 95% intervals), a series per engine and mu.
  std::vector<std::string> groups;
  for (const auto& e : t.engines)
    for (const auto& m : t.mus) groups.push_back(e + ", mu = " + m);
  std::vector<Panel> calibration;
  std::vector<double> deciles;
  for (int d = 1; d <= 10; ++d) deciles.push_back(d);
  for (size_t k = 0; k < kMetricCount; ++k) {
    Panel p;
    p.title = kMetrics[k].name;
    for (size_t e = 0; e < t.engines.size(); ++e) {
      for (size_t m = 0; m < t.mus.size(); ++m) {
        const auto trials =
            Scored(t, k, [&](const Row& r) { return r.engine == static_cast<int>(e) && r.mu == static_cast<int>(m); });
        PlotSeries s;
        s.name = t.engines[e] + ", mu = " + t.mus[m];
        s.color = MethodColor(groups, s.name);
        const auto bins = QuantileBins(trials, 10);
        for (size_t b = 0; b < bins.size(); ++b) {
          if (bins[b].trials == 0) continue;
          const auto ci = sim::WilsonInterval(bins[b].positives, bins[b].trials);
          s.points.push_back({static_cast<double>(b + 1),
                              static_cast<double>(bins[b].positives) / static_cast<double>(bins[b].trials), ci.first,
                              ci.second});
        }
        if (!s.points.empty()) p.series.push_back(s);
      }
    }
    calibration.push_back(p);
  }
  Emit(report, "plots/metrics_calibration.svg",
       PanelPlotSvg(prefix + "Held rate per decile of each metric (1: lowest score; mu* negated)",
                    "decile of the metric", deciles, calibration, 3, -1.0, {}));
}

}  // namespace trigrasp::experiment::report_parts
