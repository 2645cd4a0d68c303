#include "trigrasp/sim_report/validate_report.hpp"

#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <array>

namespace trigrasp::sim {
namespace {

ReportJson ArmJson(const ArmSummary& a) {
  ReportJson j;
  j["trials"] = a.trials;
  j["held"] = a.held;
  j["held_rate"] = a.held_rate;
  j["ci95"] = {a.ci95.first, a.ci95.second};
  j["analytic_fc"] = a.analytic_fc;
  j["analytic_fc_rate"] = a.analytic_rate;
  j["agree"] = a.agree;
  j["agreement"] = a.agreement;
  return j;
}

ReportJson RunJson(const SimObject& object, const ValidationResult& r, const Plan& plan, const EngineInfo& info,
                   const ValidationConfig& config, const std::string& object_path) {
  const int n = object.object.size();
  ReportJson j;
  j["object"] = SimObjectJson(object, object_path);
  j["mu"] = config.mu;
  j["method"] = plan.method;
  j["min_quality"] = plan.min_quality;
  j["seed"] = config.seed;
  j["engine"] = EngineJson(info);
  j["found_grasp"] = r.found;
  j["trials"] = r.regions_summary.trials;
  j["held_rate"] = r.regions_summary.held_rate;
  j["ci95"] = {r.regions_summary.ci95.first, r.regions_summary.ci95.second};
  j["agreement"] = r.regions_summary.agreement;
  j["analytic_fc_rate"] = r.regions_summary.analytic_rate;
  j["requested_trials"] = config.trials;
  j["interrupted"] = r.interrupted;
  if (r.found) {
    ReportJson grasp;
    const char* names[3] = {"I", "J", "K"};
    const std::array<CyclicInterval, 3> samples{r.grasp.I, r.grasp.J, r.grasp.K};
    for (int k = 0; k < 3; ++k) {
      const auto& arc = r.arcs[static_cast<size_t>(k)];
      grasp[names[k]] = {{"samples", FormatInterval(samples[static_cast<size_t>(k)], n)},
                         {"s_begin", arc.s_begin},
                         {"s_end", arc.s_end},
                         {"s_centre", arc.s_centre},
                         {"arc_length", arc.arc_length / object.length_scale}};
    }
    grasp["min_region"] = r.grasp.min_region;
    grasp["verified"] = r.grasp.verified;
    j["grasp"] = grasp;
  } else {
    j["grasp"] = nullptr;
  }
  j["regions"] = ArmJson(r.regions_summary);
  ReportJson baseline = ArmJson(r.baseline_summary);
  baseline["spread_half_width"] = r.baseline_spread / object.length_scale;
  j["baseline"] = baseline;
  j["protocol"] = ProtocolJson(config.params, info);
  j["sampling"] =
      "regions: each contact " + AimRuleText(FingerRest{config.params.finger_radius, config.rest_skins}) +
      "; baseline: each contact at its arc's centre moved along the boundary by U[-h, h], h = mean arc half-length; "
      "trial seed = TrialSeed(seed, arm 1 regions / 2 baseline, index) (splitmix64)";
  return j;
}

constexpr const char* kCsvHeader =
    "arm,trial,seed,s1,s2,s3,analytic_fc,held,held_directions,directions,max_displacement,max_rotation_deg\n";

// The CSV rows of a run, each after @p prefix.
std::string CsvRows(const ValidationResult& r, const std::string& prefix) {
  std::string csv;
  for (const auto* arm : {&r.regions, &r.baseline}) {
    for (const auto& t : *arm) {
      csv += prefix + (t.baseline ? "baseline" : "regions") + "," + std::to_string(t.index + 1) + "," +
             std::to_string(t.seed) + "," + Shortest(t.s[0]) + "," + Shortest(t.s[1]) + "," + Shortest(t.s[2]) + "," +
             (t.analytic_fc ? "1" : "0") + "," + (t.verdict.held ? "1" : "0") + "," +
             std::to_string(t.verdict.held_directions) + "," + std::to_string(t.verdict.directions) + "," +
             Shortest(t.verdict.max_displacement) + "," + Shortest(t.verdict.max_rotation_deg) + "\n";
    }
  }
  return csv;
}

std::string RunSummary(const SimObject& object, const ValidationResult& r, const Plan& plan, const EngineInfo& info,
                       const ValidationConfig& config, const ValidateOptions& options) {
  const int n = object.object.size();
  std::string s = Printf("%s, mu %g, magnitude %g, minimum quality %g, seed %llu, engine %s %s\n",
                         object.object.name.c_str(), config.mu, config.params.magnitude, plan.min_quality,
                         static_cast<unsigned long long>(config.seed), info.name.c_str(), info.version.c_str());
  // Which grasp: plan's default plans with Q = 0, so it may pick another.
  s += Printf(
      "planned with minimum quality Q = %g (%s); `trigrasp plan --object %s --mu %g --method %s "
      "--min-quality %g` plans this grasp (plan's default, Q = 0, may pick another)\n",
      plan.min_quality,
      options.min_quality
          ? "--min-quality"
          : Printf("the margin magnitude %g calls for, docs/protocol.md", config.params.magnitude).c_str(),
      options.object_path.c_str(), config.mu, options.method.c_str(), plan.min_quality);
  if (!r.found) return s + "no verified grasp with certified arcs: nothing to simulate\n";
  s += Printf("grasp I=%s J=%s K=%s (min region %d samples)\n", FormatInterval(r.grasp.I, n).c_str(),
              FormatInterval(r.grasp.J, n).c_str(), FormatInterval(r.grasp.K, n).c_str(), r.grasp.min_region);
  s += Printf("certified arcs (positions) I=[%.3f, %.3f] J=[%.3f, %.3f] K=[%.3f, %.3f]\n", r.arcs[0].s_begin,
              r.arcs[0].s_end, r.arcs[1].s_begin, r.arcs[1].s_end, r.arcs[2].s_begin, r.arcs[2].s_end);
  for (const auto& [name, a] : {std::pair{"regions", &r.regions_summary}, std::pair{"baseline", &r.baseline_summary}}) {
    s += Printf("%-9s held %lld/%lld = %.3f, 95%% CI [%.3f, %.3f]; analytic FC %.3f; agreement %.3f\n", name, a->held,
                a->trials, a->held_rate, a->ci95.first, a->ci95.second, a->analytic_rate, a->agreement);
  }
  if (r.interrupted) {
    s += Printf("interrupted: %lld of %lld trials per arm finished\n", r.regions_summary.trials, config.trials);
  }
  return s;
}

}  // namespace

ValidateReport RunValidateReport(const std::vector<const Engine*>& engines, const Object& object,
                                 const ValidationConfig& config, const ValidateOptions& options,
                                 const ReportControl& control) {
  if (engines.empty()) throw InputError("validate: no engine to run");
  ValidateReport report;
  const SimObject prepared = PrepareObject(object);
  ValidationConfig run_config = config;
  run_config.rest_skins = EngineSkins();  // the same contacts in every engine
  PlannerOptions plan_options;
  // Three grasps, so that one with certified arcs remains when the best
  // sample grasp has none (RunValidation takes the first that has them).
  plan_options.max_grasps = 3;
  plan_options.min_quality = options.min_quality ? *options.min_quality : QualityForMagnitude(config.params.magnitude);
  report.plan = MakeRegionPlanner(options.method)->Run(prepared.object, config.mu, plan_options);
  std::vector<ReportJson> runs;
  std::vector<std::string> names;
  for (const Engine* engine : engines) {
    report.engines.push_back(engine->Info());
    const EngineInfo& info = report.engines.back();
    names.push_back(info.name);
    report.results.push_back(
        RunValidation(*engine, prepared, report.plan, run_config, control.Phase("validate (" + info.name + ")")));
    const ValidationResult& r = report.results.back();
    runs.push_back(RunJson(prepared, r, report.plan, info, run_config, options.object_path));
    report.summary += RunSummary(prepared, r, report.plan, info, config, options);
    if (r.interrupted && !report.interrupted) {
      report.interrupted = true;
      report.finished_trials = r.regions_summary.trials;
    }
  }
  if (engines.size() == 1) {
    report.json = DumpReportJson(runs[0]);
    report.csv = kCsvHeader + CsvRows(report.results[0], "");
    return report;
  }

  // Every pair of engines, in list order: the trials paired, the agreement
  // and each disagreement with its replay command.
  ReportJson pairs = ReportJson::array();
  for (size_t a = 0; a < engines.size(); ++a) {
    for (size_t b = a + 1; b < engines.size(); ++b) {
      const std::array<std::string, 2> pair = {names[a], names[b]};
      std::vector<PairedTrial> paired;
      long long unpaired = 0;
      if (report.results[a].found && report.results[b].found) {
        paired = PairValidation(ObjectFileLabel(options.object_path), config.mu, report.results[a], report.results[b],
                                unpaired);
      }
      const Agreement agreement = ComputeAgreement(paired);
      ReportJson disagreements = ReportJson::array();
      report.summary += Printf("%s agree on %lld/%lld trials = %.3f (unpaired %lld)\n",
                               engines.size() == 2 ? "engines" : (pair[0] + " and " + pair[1]).c_str(), agreement.agree,
                               agreement.trials, agreement.rate, unpaired);
      for (auto& t : paired) {
        if (t.agree) continue;
        t.object_file = options.object_path;
        t.explanation = ExplainDisagreement(t, pair, config.params.max_displacement / prepared.length_scale);
        const std::string replay = "trigrasp simulate --object " + options.object_path + " --mu " +
                                   Shortest(config.mu) + " --contacts " + Shortest(t.s[0]) + "," + Shortest(t.s[1]) +
                                   "," + Shortest(t.s[2]) + " --engine " + pair[0] + "," + pair[1];
        disagreements.push_back({{"arm", t.set},
                                 {"s", {t.s[0], t.s[1], t.s[2]}},
                                 {"analytic_fc", t.analytic_fc},
                                 {"held_by_engine", {{pair[0], t.verdict[0].held}, {pair[1], t.verdict[1].held}}},
                                 {"explanation", t.explanation},
                                 {"replay", replay}});
        report.summary += "  " + t.explanation + "\n    " + replay + "\n";
      }
      ReportJson pj;
      pj["engine"] = pair[0] + "," + pair[1];
      pj["trials"] = agreement.trials;
      pj["cross_engine_agreement"] = agreement.rate;
      pj["cross_engine_agree"] = agreement.agree;
      pj["unpaired"] = unpaired;
      pj["disagreements"] = disagreements;
      pairs.push_back(pj);
      if (a == 0 && b == 1) {  // the first pair: what ValidateReport keeps
        report.paired = std::move(paired);
        report.agreement = agreement;
        report.unpaired = unpaired;
      }
    }
  }
  ReportJson j;
  if (engines.size() == 2) {
    j = pairs[0];
  } else {
    j["engine"] = EngineListText(names);
    j["pairs"] = pairs;
  }
  j["runs"] = runs;
  report.json = DumpReportJson(j);
  report.csv = std::string("engine,") + kCsvHeader;
  for (size_t e = 0; e < engines.size(); ++e) report.csv += CsvRows(report.results[e], names[e] + ",");
  return report;
}

ValidationConfig ValidationConfigFromOptions(ValidationConfig config, const std::string& mu_text,
                                             const std::string& magnitude_text) {
  config.mu = ParsePositiveNumber("--mu", mu_text);
  CheckCount("--trials", config.trials, 1, kMaxTrials);
  CheckThreads(config.threads);
  config.params = WithMagnitudeOption(config.params, magnitude_text);
  return config;
}

std::string InterruptedValidateNote(const ValidateReport& report, long long trials,
                                    const std::vector<std::string>& outputs) {
  std::string where;
  for (const std::string& p : outputs) {
    if (!p.empty() && p != "-") where += (where.empty() ? "" : " and ") + p;
  }
  return std::to_string(report.finished_trials) + " of " + std::to_string(trials) + " trials per arm finished" +
         (where.empty() ? " (summary above)" : ", written to " + where + " with \"interrupted\": true");
}

}  // namespace trigrasp::sim
