/// `trigrasp validate`: plan independent regions, then simulate many grasps
/// with every finger anywhere in its region, plus the baseline of the region
/// centres perturbed with the same spread (sim::RunValidateReport).

#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/option_values.hpp"
#include "trigrasp/planner/progress.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/validate_report.hpp"

#include <CLI/CLI.hpp>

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

// --engine with two engines (box2d,bullet): the same trials (same seeds, same
// contacts) in each, paired, with the agreement and every disagreement
// replayable.
void RunValidate(const ValidateArgs& a) {
  const std::vector<std::string> list = sim::ParseEngineList(a.engine);
  if (list.size() > 2) throw InputError("--engine " + a.engine + ": validate pairs two engines; run it once per pair");
  sim::ValidationConfig config;
  config.mu = ParsePositiveNumber("--mu", a.mu_text);
  CheckCount("--trials", a.trials, 1, sim::kMaxTrials);
  CheckThreads(a.threads);
  config.trials = a.trials;
  config.seed = a.seed;
  config.threads = a.threads;
  if (!a.magnitude_text.empty()) config.params.magnitude = ParsePositiveNumber("--magnitude", a.magnitude_text);
  sim::CheckParams(config.params);
  const sim::EngineSet engines(list);
  sim::ValidateOptions options;
  options.object_path = a.object_path;
  options.method = a.method;
  if (a.min_quality_given) options.min_quality = a.min_quality;
  const Object object = ReadObjectCsv(a.object_path);

  InterruptGuard guard;
  PhaseBars bars;
  const sim::ValidateReport report =
      sim::RunValidateReport(engines.Pointers(), object, config, options, sim::BarReportControl(bars));
  bars.Finish();
  if (!a.json_path.empty()) WriteFileAtomic(a.json_path, report.json);
  if (!a.csv_path.empty()) WriteFileAtomic(a.csv_path, report.csv);
  if (a.json_path != "-" && a.csv_path != "-") std::fputs(report.summary.c_str(), stdout);
  if (!report.interrupted) return;
  // After Ctrl-C, once the finished trials are written: where they are.
  std::string where;
  for (const std::string& p : {a.json_path, a.csv_path}) {
    if (!p.empty() && p != "-") where += (where.empty() ? "" : " and ") + p;
  }
  ExitInterrupted(std::to_string(report.finished_trials) + " of " + std::to_string(a.trials) +
                  " trials per arm finished" +
                  (where.empty() ? " (summary above)" : ", written to " + where + " with \"interrupted\": true"));
}

}  // namespace

void RegisterValidate(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand("validate", "Plan independent regions and simulate grasps inside them");
  AddObjectMuOptions(cmd, args->object_path, args->mu_text, kPhysicsObjectMu);
  cmd->add_option("--trials", args->trials, "Trials per arm (regions and baseline)");
  cmd->add_option("--seed", args->seed, "Run seed");
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)");
  cmd->add_option("--json", args->json_path, "Write JSON to PATH (- for stdout)");
  cmd->add_option("--csv", args->csv_path, "Write one row per trial to PATH (- for stdout)");
  cmd->add_option("--magnitude", args->magnitude_text, "Disturbance magnitude relative to F (default 0.05)");
  cmd->add_option("--engine", args->engine, "Physics engine, or two as a comma list (box2d,bullet), paired");
  AddMethodOption(cmd, args->method, "Planner: optimal (default) or paper");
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
