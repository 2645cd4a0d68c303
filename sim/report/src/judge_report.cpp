#include "trigrasp/sim_report/judge_report.hpp"

#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

namespace trigrasp::sim {
namespace {

ReportJson TrialJson(const LabelledTrial& t) {
  ReportJson j;
  j["object"] = t.object;
  j["s"] = {t.s[0], t.s[1], t.s[2]};
  j["mu"] = t.mu;
  j["analytic_fc"] = t.analytic_fc;
  j["critical_mu"] = std::isfinite(t.critical_mu) ? ReportJson(t.critical_mu) : ReportJson(nullptr);
  j["margin_deg"] = t.margin_deg;
  j["faceting_deg"] = t.faceting_deg;
  j["label"] = LabelName(t.label);
  j["preload_equilibrium"] = t.preload_equilibrium;
  j["preload_margin"] = t.preload_margin;
  j["moved_out"] = t.moved_out;
  j.update(VerdictJson(t.verdict));
  return j;
}

ReportJson ConfusionJson(const Confusion& c) {
  ReportJson j;
  for (int l = 0; l < 4; ++l) {
    j[LabelName(static_cast<Label>(l))] = {{"held", c.held[static_cast<size_t>(l)]},
                                           {"failed", c.failed[static_cast<size_t>(l)]}};
  }
  return j;
}

std::string ConfusionTable(const Confusion& c) {
  TextTable t = ReportTable({"exact label", "held", "not held", "total"}, "-rrr");
  for (int l = 0; l < 4; ++l) {
    const long long h = c.held[static_cast<size_t>(l)];
    const long long f = c.failed[static_cast<size_t>(l)];
    t.rows.push_back({LabelName(static_cast<Label>(l)), std::to_string(h), std::to_string(f), std::to_string(h + f)});
  }
  return MarkdownTable(t);
}

// The table of labelled trials, one row a trial.
TextTable TrialTable() {
  return ReportTable({"object", "s", "mu", "mu*", "margin (deg)", "faceting (deg)", "preload margin / F", "settles",
                      "dirs held", "sim"},
                     "--rrrrr-r-");
}

std::vector<std::string> TrialCells(const LabelledTrial& t) {
  return {t.object,
          Fixed(t.s[0], 3) + ", " + Fixed(t.s[1], 3) + ", " + Fixed(t.s[2], 3),
          Fixed(t.mu, 3),
          std::isfinite(t.critical_mu) ? Fixed(t.critical_mu, 3) : std::string("inf"),
          Fixed(t.margin_deg, 2),
          Fixed(t.faceting_deg, 2),
          Fixed(t.preload_margin, 4),
          t.verdict.undisturbed_held ? "yes" : "no",
          std::to_string(t.verdict.held_directions) + "/" + std::to_string(t.verdict.directions),
          t.verdict.held ? "held" : "not held"};
}

// What the misjudged and marginal trials have in common: their preload's force margin.
std::string MarginalSummary(const RandomTriplesCheck& random, const JudgeConfig& config) {
  double fail_max = 0.0, held_min = 1e300, fail_margin_max = -1e300;
  long long fails = 0, helds = 0, settle_fails = 0;
  for (const auto& t : random.trials) {
    if (t.label != Label::kMarginalFc) continue;
    if (t.verdict.held) {
      ++helds;
      held_min = std::min(held_min, t.preload_margin);
    } else {
      ++fails;
      settle_fails += t.verdict.undisturbed_held ? 0 : 1;
      fail_max = std::max(fail_max, t.preload_margin);
      fail_margin_max = std::max(fail_margin_max, t.margin_deg);
    }
  }
  std::ostringstream md;
  md << "Marginal FC: " << helds << " held, " << fails << " not held (" << settle_fails
     << " of them already while settling).";
  if (fails > 0) {
    md << " Every marginal FC not held has a friction margin of at most " << Fixed(fail_margin_max, 2)
       << " deg and a preload force margin of at most " << Fixed(fail_max, 4) << " F";
    if (helds > 0) md << " (the held ones: from " << Fixed(held_min, 4) << " F)";
    md << ", against a disturbance of " << Fixed(config.params.magnitude, 3) << " F.";
  }
  md << "\n";
  return md.str();
}

ReportJson ReportJsonOf(const JudgeReport& r, const JudgeConfig& config, const EngineInfo& info) {
  const Confusion& cb = r.random.confusion;
  const DiscTorqueCheck& disc = r.disc;
  ReportJson j;
  j["seed"] = config.seed;
  j["engine"] = EngineJson(info);
  j["protocol"] = ProtocolJson(config.params, info);
  j["interrupted"] = r.interrupted;
  j["config"] = JudgeConfigJson(config);
  ReportJson jo = ReportJson::array();
  for (const auto& o : r.objects) jo.push_back(SimObjectJson(o, ""));
  j["objects"] = jo;
  j["a_disc_torque"] = {{"sides", disc.sides},
                        {"mu", disc.mu},
                        {"grip_force", disc.grip_force},
                        {"contact_radius", disc.contact_radius},
                        {"predicted_torque", disc.predicted_torque},
                        {"breaking_torque", {disc.breaking_torque[0], disc.breaking_torque[1]}},
                        {"ratio", {disc.ratio[0], disc.ratio[1]}},
                        {"tolerance", disc.tolerance},
                        {"pass", disc.pass}};
  ReportJson jb;
  jb["confusion"] = ConfusionJson(cb);
  jb["labelled"] = r.random.trials.size();
  jb["held_rate_clear_fc"] = r.random.held_rate_clear_fc;
  jb["held_rate_clear_fc_ci95"] = {WilsonInterval(cb.Held(Label::kClearFc), cb.Total(Label::kClearFc)).first,
                                   WilsonInterval(cb.Held(Label::kClearFc), cb.Total(Label::kClearFc)).second};
  jb["failed_rate_not_fc"] = r.random.failed_rate_not_fc;
  jb["failed_rate_not_fc_ci95"] = {WilsonInterval(cb.Failed(Label::kNotFc), cb.Total(Label::kNotFc)).first,
                                   WilsonInterval(cb.Failed(Label::kNotFc), cb.Total(Label::kNotFc)).second};
  jb["pass"] = r.random.pass;
  ReportJson tb = ReportJson::array();
  for (const auto& t : r.random.trials) tb.push_back(TrialJson(t));
  jb["trials"] = tb;
  j["b_random_triples"] = jb;
  const ThresholdCheck& threshold = r.threshold;
  ReportJson jt;
  jt["decided_double"] = threshold.decided_double;
  jt["held_double"] = threshold.held_double;
  jt["held_rate_double"] = threshold.held_rate_double;
  jt["decided_half"] = threshold.decided_half;
  jt["failed_half"] = threshold.failed_half;
  jt["failed_rate_half"] = threshold.failed_rate_half;
  jt["undecidable"] = threshold.undecidable;
  jt["pass"] = threshold.pass;
  ReportJson tt = ReportJson::array();
  for (size_t k = 0; k < threshold.at_double.size(); ++k) {
    tt.push_back({{"double", TrialJson(threshold.at_double[k])}, {"half", TrialJson(threshold.at_half[k])}});
  }
  jt["trials"] = tt;
  j["c_friction_threshold"] = jt;
  ReportJson jd;
  jd["undecidable_random"] = cb.Total(Label::kUndecidable);
  jd["undecidable_threshold"] = threshold.undecidable;
  jd["vertex_confusion"] = ConfusionJson(r.vertex.confusion);
  jd["vertex_labelled"] = r.vertex.trials.size();
  ReportJson tv = ReportJson::array();
  for (const auto& t : r.vertex.trials) tv.push_back(TrialJson(t));
  jd["vertex_trials"] = tv;
  j["d_undecidable"] = jd;
  return j;
}

std::string MarkdownOf(const JudgeReport& r, const JudgeConfig& config, const EngineInfo& info,
                       const std::string& out_dir) {
  const Confusion& cb = r.random.confusion;
  const DiscTorqueCheck& disc = r.disc;
  const RandomTriplesCheck& random = r.random;
  const ThresholdCheck& threshold = r.threshold;
  const RandomTriplesCheck& vertex = r.vertex;
  std::ostringstream md;
  md << "# Physics judge report\n\n";
  md << "Made by `trigrasp judge --out " << out_dir << " --seed " << config.seed << "` with engine " << info.name << " "
     << info.version << ". The output does not depend on the thread count."
     << (r.interrupted ? " **Interrupted: partial.**" : "") << "\n\n";
  const auto pass = [&](double rate) { return std::string(rate >= config.required_rate ? "yes" : "no"); };
  TextTable summary = ReportTable({"check", "result", "pass"}, "---");
  summary.rows = {
      {"(a) disc breaking torque / 3 mu F R",
       "+tau " + Fixed(disc.ratio[0], 3) + ", -tau " + Fixed(disc.ratio[1], 3) + " (within " +
           Fixed(100 * disc.tolerance, 0) + "%)",
       disc.pass ? "yes" : "no"},
      {"(b) held among clear-margin FC",
       CountRateText(cb.Held(Label::kClearFc), cb.Total(Label::kClearFc), random.held_rate_clear_fc),
       pass(random.held_rate_clear_fc)},
      {"(b) not held among non-FC",
       CountRateText(cb.Failed(Label::kNotFc), cb.Total(Label::kNotFc), random.failed_rate_not_fc),
       pass(random.failed_rate_not_fc)},
      {"(c) held at 2 mu*", CountRateText(threshold.held_double, threshold.decided_double, threshold.held_rate_double),
       pass(threshold.held_rate_double)},
      {"(c) not held at mu*/2",
       CountRateText(threshold.failed_half, threshold.decided_half, threshold.failed_rate_half),
       pass(threshold.failed_rate_half)},
      {"(d) undecidable, left out",
       "random " + std::to_string(cb.Total(Label::kUndecidable)) + "/" + std::to_string(random.trials.size()) +
           ", threshold " + std::to_string(threshold.undecidable) + "/" + std::to_string(threshold.at_double.size()) +
           ", vertex triples " + std::to_string(vertex.confusion.Total(Label::kUndecidable)) + "/" +
           std::to_string(vertex.trials.size()),
       "-"}};
  md << "## Summary\n\n" << MarkdownTable(summary);
  md << "Intervals are Wilson 95%. Labels: margin = atan(mu) - atan(mu*) at the simulated contacts; clear FC: margin "
        ">= "
     << Fixed(config.clear_margin_deg, 1)
     << " deg; undecidable: |margin| < local faceting (half the exterior angle at a "
        "vertex the finger touches). See docs/protocol.md.\n\n";
  md << "## Parameters\n\nseed " << config.seed << "; objects:";
  for (const auto& o : r.objects) {
    md << " " << o.object.name << " (" << o.object.size() << " samples, " << o.pieces.size() << " pieces)";
  }
  md << ".\n\n```json\n"
     << ProtocolJson(config.params, info).dump(2) << "\n"
     << JudgeConfigJson(config).dump(2) << "\n```\n\n";
  md << "## (a) Disc torque\n\n"
     << disc.sides << "-sided disc, mu " << disc.mu << ", fingers at 120 degrees; F = " << Fixed(disc.grip_force, 4)
     << ", R = " << Fixed(disc.contact_radius, 4)
     << " (face + skin), predicted 3 mu F R = " << Fixed(disc.predicted_torque, 4) << "; breaking torque +tau "
     << Fixed(disc.breaking_torque[0], 4) << ", -tau " << Fixed(disc.breaking_torque[1], 4) << " (engine units).\n\n";
  md << "## (b) Random triples at mu " << config.mu << " (" << random.trials.size() << " labelled)\n\n"
     << ConfusionTable(cb);
  TextTable misjudged = TrialTable();
  for (const auto& t : random.trials) {
    if ((t.label == Label::kClearFc && !t.verdict.held) || (t.label == Label::kNotFc && t.verdict.held) ||
        t.label == Label::kMarginalFc) {
      misjudged.rows.push_back(TrialCells(t));
    }
  }
  md << "Misjudged (clear FC not held, non-FC held) and every marginal FC:\n\n" << MarkdownTable(misjudged);
  md << MarginalSummary(random, config);
  md << "\n## (c) Friction threshold (" << threshold.at_double.size() << " triples, mu* in [" << config.threshold_mu_min
     << ", " << config.threshold_mu_max << "])\n\n";
  TextTable friction = ReportTable({"friction", "decided", "held", "not held"}, "-rrr");
  friction.rows = {
      {"2 mu*", std::to_string(threshold.decided_double), std::to_string(threshold.held_double),
       std::to_string(threshold.decided_double - threshold.held_double)},
      {"mu*/2", std::to_string(threshold.decided_half), std::to_string(threshold.decided_half - threshold.failed_half),
       std::to_string(threshold.failed_half)}};
  TextTable misses = TrialTable();
  for (size_t k = 0; k < threshold.at_double.size(); ++k) {
    const auto& d = threshold.at_double[k];
    const auto& h = threshold.at_half[k];
    if (d.label != Label::kUndecidable && !d.verdict.held) misses.rows.push_back(TrialCells(d));
    if (h.label != Label::kUndecidable && h.verdict.held) misses.rows.push_back(TrialCells(h));
  }
  md << MarkdownTable(friction) << "Misses:\n\n" << MarkdownTable(misses);
  TextTable undecidable = TrialTable();
  for (const auto* trials : {&vertex.trials, &random.trials}) {
    for (const auto& t : *trials) {
      if (t.label == Label::kUndecidable) undecidable.rows.push_back(TrialCells(t));
    }
  }
  md << "## (d) Contacts at polygon vertices (" << vertex.trials.size() << " triples at mu " << config.mu << ")\n\n"
     << ConfusionTable(vertex.confusion) << "Undecidable trials:\n\n"
     << MarkdownTable(undecidable);
  std::string text = md.str();
  text.pop_back();  // the last table's blank line: the file ends with its last row
  return text;
}

std::string SummaryOf(const JudgeReport& r, const std::string& report_path) {
  const Confusion& cb = r.random.confusion;
  return Printf("(a) disc torque ratio %.3f / %.3f: %s\n", r.disc.ratio[0], r.disc.ratio[1],
                r.disc.pass ? "pass" : "FAIL") +
         Printf("(b) clear FC held %lld/%lld, non-FC failed %lld/%lld: %s\n", cb.Held(Label::kClearFc),
                cb.Total(Label::kClearFc), cb.Failed(Label::kNotFc), cb.Total(Label::kNotFc),
                r.random.pass ? "pass" : "FAIL") +
         Printf("(c) held at 2mu* %lld/%lld, failed at mu*/2 %lld/%lld: %s\n", r.threshold.held_double,
                r.threshold.decided_double, r.threshold.failed_half, r.threshold.decided_half,
                r.threshold.pass ? "pass" : "FAIL") +
         Printf("(d) undecidable: random %lld, threshold %lld, vertex triples %lld of %zu\n",
                cb.Total(Label::kUndecidable), r.threshold.undecidable, r.vertex.confusion.Total(Label::kUndecidable),
                r.vertex.trials.size()) +
         "report: " + report_path + "\n";
}

}  // namespace

std::string ParseJudgeEngine(const std::string& text) {
  const std::vector<std::string> list = ParseEngineList(text);
  if (list.size() != 1) {
    throw InputError("--engine " + text + ": judge checks one engine; cross-engine --engine " + text +
                     " compares them");
  }
  return list[0];
}

JudgeConfig JudgeOptions::Config() const {
  CheckCount("--triples", triples, 0, kMaxTriplesPerObject);
  CheckCount("--threshold-triples", threshold_triples, 0, kMaxTriplesPerObject);
  CheckCount("--vertex-triples", vertex_triples, 0, kMaxTriplesPerObject);
  CheckThreads(threads);
  JudgeConfig config;
  config.seed = seed;
  config.threads = threads;
  config.triples_per_object = static_cast<int>(triples);
  config.threshold_triples_per_object = static_cast<int>(threshold_triples);
  config.vertex_triples_per_object = static_cast<int>(vertex_triples);
  return config;
}

JudgeReport RunJudgeReport(const Engine& engine, const std::vector<Object>& extra_objects, const JudgeConfig& config,
                           const std::string& out_dir, const ReportControl& control) {
  const EngineInfo info = engine.Info();
  std::vector<Object> objects = BuiltinJudgeObjects();
  std::set<std::string> names;
  for (const auto& o : objects) names.insert(o.name);
  for (const auto& o : extra_objects) {
    if (names.insert(o.name).second) objects.push_back(o);
  }
  JudgeReport r;
  for (const auto& o : objects) r.objects.push_back(PrepareObject(o));

  control.Phase("judge (a) disc");
  r.disc = CheckDiscTorque(engine, config.disc_sides, config.disc_mu, config.params);
  r.random = CheckRandomTriples(engine, r.objects, config, control.Phase("judge (b) random triples"));
  r.threshold = CheckFrictionThreshold(engine, r.objects, config, control.Phase("judge (c) friction threshold"));
  r.vertex = CheckRandomTriples(engine, r.objects, config, control.Phase("judge (d) vertex triples"), true);
  r.interrupted = control.Stopped();

  const std::filesystem::path out(out_dir);
  const std::string md_path = (out / "judge.md").string();
  r.files.emplace_back((out / "judge.json").string(), DumpReportJson(ReportJsonOf(r, config, info)));
  r.files.emplace_back(md_path, MarkdownOf(r, config, info, out_dir));
  r.summary = SummaryOf(r, md_path);
  return r;
}

}  // namespace trigrasp::sim
