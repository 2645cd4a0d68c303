/// `trigrasp validate`: plan independent regions, then simulate many grasps
/// with every finger anywhere in its region, plus the baseline of the region
/// centres perturbed with the same spread.

#include "commands.hpp"
#include "input.hpp"
#include "progress.hpp"
#include "sim_output.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/validation.hpp"

#include <CLI/CLI.hpp>

#include <charconv>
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
};

std::string Num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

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

void RunValidate(const ValidateArgs& a) {
  sim::ValidationConfig config;
  config.mu = ParseMu(a.mu_text);
  if (a.trials < 1) throw InputError("--trials " + std::to_string(a.trials) + " must be at least 1");
  if (a.threads < 0) throw InputError("--threads " + std::to_string(a.threads) + " must be >= 0 (0: all cores)");
  config.trials = a.trials;
  config.seed = a.seed;
  config.threads = a.threads;
  if (!a.magnitude_text.empty()) {
    config.params.magnitude = ParseNumber("--magnitude", a.magnitude_text);
    if (!(config.params.magnitude > 0)) throw InputError("--magnitude '" + a.magnitude_text + "' must be greater than 0");
  }
  const auto engine = sim::MakeEngine(a.engine);
  const sim::EngineInfo info = engine->Info();
  const sim::SimObject object = sim::PrepareObject(LoadObject(a.object_path));
  const int n = object.object.size();

  InterruptGuard guard;
  ProgressBar bar("validate");
  sim::RunControl control;
  control.stop = &InterruptGuard::stop();
  control.progress = [&bar](long long done, long long total) { bar.Update(done, total); };
  const sim::ValidationResult r = sim::RunValidation(*engine, object, config, control);
  bar.Finish();

  SimJson j;
  j["object"] = SimObjectJson(object, a.object_path);
  j["mu"] = config.mu;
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
    for (int k = 0; k < 3; ++k) {
      const auto& arc = r.arcs[static_cast<size_t>(k)];
      grasp[names[k]] = {{"samples", FormatInterval(arc.samples, n)},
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
      "regions: each contact uniform by arc length on its region's arc (each sample owns the half edges beside it); "
      "baseline: each contact at its arc's centre moved along the boundary by U[-h, h], h = mean arc half-length; "
      "trial seed = TrialSeed(seed, arm 1 regions / 2 baseline, index) (splitmix64)";

  if (!a.json_path.empty()) WriteFileAtomic(a.json_path, DumpSimJson(j));
  if (!a.csv_path.empty()) {
    std::string csv = "arm,trial,seed,s1,s2,s3,analytic_fc,held,held_directions,directions,max_displacement,max_rotation_deg\n";
    auto rows = [&](const std::vector<sim::ValidationTrial>& trials) {
      for (const auto& t : trials) {
        csv += std::string(t.baseline ? "baseline" : "regions") + "," + std::to_string(t.index) + "," +
               std::to_string(t.seed) + "," + Num(t.s[0]) + "," + Num(t.s[1]) + "," + Num(t.s[2]) + "," +
               (t.analytic_fc ? "1" : "0") + "," + (t.held ? "1" : "0") + "," + std::to_string(t.held_directions) +
               "," + std::to_string(t.directions) + "," + Num(t.max_displacement) + "," + Num(t.max_rotation_deg) + "\n";
      }
    };
    rows(r.regions);
    rows(r.baseline);
    WriteFileAtomic(a.csv_path, csv);
  }
  if (a.json_path != "-" && a.csv_path != "-") {
    std::printf("%s, mu %g, seed %llu, engine %s %s\n", object.object.name.c_str(), config.mu,
                static_cast<unsigned long long>(config.seed), info.name.c_str(), info.version.c_str());
    if (!r.found) {
      std::printf("no verified grasp: nothing to simulate\n");
      return;
    }
    std::printf("grasp I=%s J=%s K=%s (min region %d samples)\n", FormatInterval(r.grasp.I, n).c_str(),
                FormatInterval(r.grasp.J, n).c_str(), FormatInterval(r.grasp.K, n).c_str(), r.grasp.min_region);
    auto line = [](const char* name, const sim::ArmSummary& s) {
      std::printf("%-9s held %lld/%lld = %.3f, 95%% CI [%.3f, %.3f]; analytic FC %.3f; agreement %.3f\n", name, s.held,
                  s.trials, s.held_rate, s.ci95.first, s.ci95.second, s.analytic_rate, s.agreement);
    };
    line("regions", r.regions_summary);
    line("baseline", r.baseline_summary);
    if (r.interrupted) std::printf("interrupted: %lld of %lld trials per arm finished\n", r.regions_summary.trials, config.trials);
  }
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
  cmd->add_option("--engine", args->engine, "Physics engine");
  cmd->callback([args]() { RunValidate(*args); });
}

}  // namespace trigrasp::cli
