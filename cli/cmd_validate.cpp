/// `trigrasp validate`: plan independent regions, then simulate many grasps
/// with every finger anywhere in its region, plus the baseline of the region
/// centres perturbed with the same spread.

#include "commands.hpp"
#include "input.hpp"
#include "progress.hpp"
#include "sim_output.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/sim/cross_engine.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/validation.hpp"
#include "trigrasp/planner/text.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <charconv>
#include <filesystem>
#include <cstdio>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct ValidateArgs {
  std::string object_path;
  std::string mu_text;
  long long trials = 200;
  unsigned long long seed = 1;
  int threads = 0;
  std::string json_path;
  std::string csv_path;
  std::string magnitude_text;
  std::string engine = "box2d";
  std::string method = "optimal";
  double min_quality = 0.0;
  bool min_quality_given = false;  ///< Else QualityForMagnitude(the magnitude).
};

SimJson ArmJson(const sim::ArmSummary& a) {
  SimJson j;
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

// One engine's run. Writes --json and --csv only when @p write; hands the
// result and the CSV text back for an engine list.
SimJson ValidateIn(const ValidateArgs& a, const std::string& engine_name, bool write, sim::ValidationResult& result,
                   std::string& csv_out) {
  sim::ValidationConfig config;
  config.mu = ParseMu(a.mu_text);
  CheckCount("--trials", a.trials, 1, sim::kMaxTrials);
  if (a.threads < 0) throw InputError("--threads " + std::to_string(a.threads) + " must be >= 0 (0: all cores)");
  config.trials = a.trials;
  config.seed = a.seed;
  config.threads = a.threads;
  if (!a.magnitude_text.empty()) {
    config.params.magnitude = ParseNumber("--magnitude", a.magnitude_text);
    if (!(config.params.magnitude > 0)) throw InputError("--magnitude '" + a.magnitude_text + "' must be greater than 0");
  }
  sim::CheckParams(config.params);
  const auto engine = sim::MakeEngine(engine_name);
  const sim::EngineInfo info = engine->Info();
  const sim::SimObject object = sim::PrepareObject(LoadObject(a.object_path));
  const int n = object.object.size();

  InterruptGuard guard;
  ProgressBar bar("validate (" + engine_name + ")");
  RunControl control;
  control.stop = &InterruptGuard::stop();
  control.progress = [&bar](long long done, long long total) { bar.Update(done, total); };
  PlannerOptions plan_options;
  // Three grasps, so that one with certified arcs remains when the best
  // sample grasp has none (RunValidation takes the first that has them).
  plan_options.max_grasps = 3;
  plan_options.min_quality = a.min_quality_given ? a.min_quality : sim::QualityForMagnitude(config.params.magnitude);
  const Plan plan = MakeRegionPlanner(a.method)->Run(object.object, config.mu, plan_options);
  result = sim::RunValidation(*engine, object, plan, config, control);
  const sim::ValidationResult& r = result;
  bar.Finish();

  SimJson j;
  j["object"] = SimObjectJson(object, a.object_path);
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
    SimJson grasp;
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
  SimJson baseline = ArmJson(r.baseline_summary);
  baseline["spread_half_width"] = r.baseline_spread / object.length_scale;
  j["baseline"] = baseline;
  j["protocol"] = ProtocolJson(config.params, info);
  j["sampling"] =
      "regions: each contact uniform by arc length on its certified arc (the polygon arc on which every contact is certified); "
      "baseline: each contact at its arc's centre moved along the boundary by U[-h, h], h = mean arc half-length; "
      "trial seed = TrialSeed(seed, arm 1 regions / 2 baseline, index) (splitmix64)";

  if (write && !a.json_path.empty()) WriteFileAtomic(a.json_path, DumpSimJson(j));
  {
    std::string csv = "arm,trial,seed,s1,s2,s3,analytic_fc,held,held_directions,directions,max_displacement,max_rotation_deg\n";
    auto rows = [&](const std::vector<sim::ValidationTrial>& trials) {
      for (const auto& t : trials) {
        csv += std::string(t.baseline ? "baseline" : "regions") + "," + std::to_string(t.index) + "," +
               std::to_string(t.seed) + "," + Shortest(t.s[0]) + "," + Shortest(t.s[1]) + "," + Shortest(t.s[2]) + "," +
               (t.analytic_fc ? "1" : "0") + "," + (t.held ? "1" : "0") + "," + std::to_string(t.held_directions) +
               "," + std::to_string(t.directions) + "," + Shortest(t.max_displacement) + "," + Shortest(t.max_rotation_deg) + "\n";
      }
    };
    rows(r.regions);
    rows(r.baseline);
    if (write && !a.csv_path.empty()) WriteFileAtomic(a.csv_path, csv);
    csv_out = std::move(csv);
  }
  if (a.json_path != "-" && a.csv_path != "-") {
    std::printf("%s, mu %g, magnitude %g, minimum quality %g, seed %llu, engine %s %s\n", object.object.name.c_str(),
                config.mu, config.params.magnitude, plan.min_quality, static_cast<unsigned long long>(config.seed),
                info.name.c_str(), info.version.c_str());
    if (!r.found) {
      std::printf("no verified grasp with certified arcs: nothing to simulate\n");
      return j;
    }
    std::printf("grasp I=%s J=%s K=%s (min region %d samples)\n", FormatInterval(r.grasp.I, n).c_str(),
                FormatInterval(r.grasp.J, n).c_str(), FormatInterval(r.grasp.K, n).c_str(), r.grasp.min_region);
    std::printf("certified arcs (positions) I=[%.3f, %.3f] J=[%.3f, %.3f] K=[%.3f, %.3f]\n", r.arcs[0].s_begin,
                r.arcs[0].s_end, r.arcs[1].s_begin, r.arcs[1].s_end, r.arcs[2].s_begin, r.arcs[2].s_end);
    auto line = [](const char* name, const sim::ArmSummary& s) {
      std::printf("%-9s held %lld/%lld = %.3f, 95%% CI [%.3f, %.3f]; analytic FC %.3f; agreement %.3f\n", name, s.held,
                  s.trials, s.held_rate, s.ci95.first, s.ci95.second, s.analytic_rate, s.agreement);
    };
    line("regions", r.regions_summary);
    line("baseline", r.baseline_summary);
    if (r.interrupted) std::printf("interrupted: %lld of %lld trials per arm finished\n", r.regions_summary.trials, config.trials);
  }
  return j;
}

// After Ctrl-C, once the finished trials are written: says where they are
// and exits non-zero.
void ExitIfInterrupted(const ValidateArgs& a, const sim::ValidationResult& r) {
  if (!r.interrupted) return;
  std::string where;
  for (const std::string& p : {a.json_path, a.csv_path}) {
    if (!p.empty() && p != "-") where += (where.empty() ? "" : " and ") + p;
  }
  ExitInterrupted(std::to_string(r.regions_summary.trials) + " of " + std::to_string(a.trials) +
                  " trials per arm finished" +
                  (where.empty() ? " (summary above)" : ", written to " + where + " with \"interrupted\": true"));
}

// --engine with two engines (box2d,bullet): the same trials (same seeds, same
// contacts) in each, paired, with the agreement and every disagreement
// replayable.
void RunValidate(const ValidateArgs& a) {
  sim::ValidationResult result;
  std::string csv;
  const std::vector<std::string> list = sim::ParseEngineList(a.engine);
  if (list.size() == 1) {
    ValidateIn(a, list[0], true, result, csv);
    ExitIfInterrupted(a, result);
    return;
  }
  if (list.size() != 2) {
    throw InputError("--engine " + a.engine + ": validate pairs two engines; run it once per pair");
  }
  const std::array<std::string, 2> names = {list[0], list[1]};
  std::array<SimJson, 2> runs;
  std::array<sim::ValidationResult, 2> results;
  std::string both_csv;
  for (int e = 0; e < 2; ++e) {
    runs[static_cast<size_t>(e)] = ValidateIn(a, names[static_cast<size_t>(e)], false, results[static_cast<size_t>(e)], csv);
    const size_t header_end = csv.find('\n');
    if (e == 0) both_csv = "engine," + csv.substr(0, header_end + 1);
    size_t pos = header_end + 1;
    while (pos < csv.size()) {
      const size_t end = csv.find('\n', pos);
      both_csv += names[static_cast<size_t>(e)] + "," + csv.substr(pos, end + 1 - pos);
      pos = end + 1;
    }
  }
  const double mu = ParseMu(a.mu_text);
  long long unpaired = 0;
  std::vector<sim::PairedTrial> paired;
  if (results[0].found && results[1].found) {
    paired = sim::PairValidation(std::filesystem::path(a.object_path).stem().string(), mu, results[0], results[1], unpaired);
  }
  const sim::Agreement ag = sim::ComputeAgreement(paired);
  const sim::SimObject object = sim::PrepareObject(LoadObject(a.object_path));
  SimJson disagreements = SimJson::array();
  for (auto& t : paired) {
    if (t.agree) continue;
    t.object_file = a.object_path;
    t.explanation = sim::ExplainDisagreement(t, names, sim::ProtocolParams{}.max_displacement / object.length_scale);
    disagreements.push_back({{"arm", t.set},
                             {"s", {t.s[0], t.s[1], t.s[2]}},
                             {"analytic_fc", t.analytic_fc},
                             {"held_by_engine", {{names[0], t.verdict[0].held}, {names[1], t.verdict[1].held}}},
                             {"explanation", t.explanation},
                             {"replay", "trigrasp simulate --object " + a.object_path + " --mu " + Shortest(mu) +
                                            " --contacts " + Shortest(t.s[0]) + "," + Shortest(t.s[1]) + "," + Shortest(t.s[2]) +
                                            " --engine " + sim::EngineListText(list)}});
  }
  SimJson j;
  j["engine"] = sim::EngineListText(list);
  j["trials"] = ag.trials;
  j["cross_engine_agreement"] = ag.rate;
  j["cross_engine_agree"] = ag.agree;
  j["unpaired"] = unpaired;
  j["disagreements"] = disagreements;
  j["runs"] = {runs[0], runs[1]};
  if (!a.json_path.empty()) WriteFileAtomic(a.json_path, DumpSimJson(j));
  if (!a.csv_path.empty()) WriteFileAtomic(a.csv_path, both_csv);
  if (a.json_path != "-" && a.csv_path != "-") {
    std::printf("engines agree on %lld/%lld trials = %.3f (unpaired %lld)\n", ag.agree, ag.trials, ag.rate, unpaired);
    for (const auto& d : disagreements) {
      std::printf("  %s\n    %s\n", d["explanation"].get<std::string>().c_str(), d["replay"].get<std::string>().c_str());
    }
  }
  // An interrupt stops the engine it lands in and leaves the other's run empty.
  ExitIfInterrupted(a, results[0].interrupted ? results[0] : results[1]);
}

}  // namespace

void RegisterValidate(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand("validate", "Plan independent regions and simulate grasps inside them");
  cmd->add_option("--object", args->object_path, "Object CSV file")->required();
  cmd->add_option("--mu", args->mu_text, "Friction coefficient (> 0)")->required();
  cmd->add_option("--trials", args->trials, "Trials per arm (regions and baseline)");
  cmd->add_option("--seed", args->seed, "Run seed");
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)");
  cmd->add_option("--json", args->json_path, "Write JSON to PATH (- for stdout)");
  cmd->add_option("--csv", args->csv_path, "Write one row per trial to PATH (- for stdout)");
  cmd->add_option("--magnitude", args->magnitude_text, "Disturbance magnitude relative to F (default 0.05)");
  cmd->add_option("--engine", args->engine, "Physics engine, or two as a comma list (box2d,bullet), paired");
  cmd->add_option("--method", args->method, "Planner: optimal (default) or paper")
      ->check(CLI::IsMember(RegionPlannerNames()));
  CLI::Option* quality = cmd->add_option("--min-quality", args->min_quality,
                                         "Plan with every triple of Ferrari-Canny quality >= Q (0: plain force closure; "
                                         "default: the Q the magnitude calls for, docs/protocol.md)")
                             ->check(NonNegativeReal());
  cmd->callback([args, quality]() {
    args->min_quality_given = quality->count() > 0;
    RunValidate(*args);
  });
}

}  // namespace trigrasp::cli
