/// `trigrasp validate`: plan independent regions, then simulate many grasps
/// with every finger anywhere in its region, plus the baseline of the region
/// centres perturbed with the same spread (sim::RunValidateReport).

#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/validate_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/progress.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::cli {
namespace {

struct ValidateArgs {
  ObjectOption object;  // --object and its silhouette options
  std::string mu_text;
  sim::ValidationConfig config;  // --trials, --seed, --threads; mu and the protocol are set from their text
  std::string json_path;
  std::string csv_path;
  std::string magnitude_text;
  std::string engine = "box2d";
  sim::ValidateOptions options;  // --method; object_path and min_quality are set from their options
  double min_quality = 0.0;
  bool min_quality_given = false;  ///< Else QualityForMagnitude(the magnitude).
};

// --engine with a list (box2d,bullet,mujoco): the same trials (same seeds,
// same contacts) in each, every two paired, with the agreement and every
// disagreement replayable.
void RunValidate(const ValidateArgs& a) {
  const std::vector<std::string> list = sim::ParseEngineList(a.engine);
  const sim::ValidationConfig config = sim::ValidationConfigFromOptions(a.config, a.mu_text, a.magnitude_text);
  const sim::EngineSet engines(list);
  sim::ValidateOptions options = a.options;
  options.object_path = a.object.path;
  if (a.min_quality_given) options.min_quality = a.min_quality;
  const Object object = ReadObjectOption(a.object);

  InterruptGuard guard;
  PhaseBars bars;
  const sim::ValidateReport report =
      sim::RunValidateReport(engines.Pointers(), object, config, options, sim::BarReportControl(bars));
  bars.Finish();
  std::vector<std::pair<std::string, std::string>> files;  // both or neither
  if (!a.json_path.empty()) files.emplace_back(a.json_path, report.json);
  if (!a.csv_path.empty()) files.emplace_back(a.csv_path, report.csv);
  WriteFilesAtomic(std::move(files));
  if (a.json_path != "-" && a.csv_path != "-") std::fputs(report.summary.c_str(), stdout);
  // After Ctrl-C, once the finished trials are written: where they are.
  if (report.interrupted)
    ExitInterrupted(sim::InterruptedValidateNote(report, config.trials, {a.json_path, a.csv_path}));
}

}  // namespace

void RegisterValidate(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand("validate", "Plan independent regions and simulate grasps inside them");
  AddObjectMuOptions(cmd, args->object, args->mu_text, kPhysicsObjectMu);
  cmd->add_option("--trials", args->config.trials, "Trials per arm (regions and baseline)");
  cmd->add_option("--seed", args->config.seed, "Run seed");
  cmd->add_option("--threads", args->config.threads, "Threads (0: all cores)");
  cmd->add_option("--json", args->json_path, "Write JSON to PATH (- for stdout)");
  cmd->add_option("--csv", args->csv_path, "Write one row per trial to PATH (- for stdout)");
  cmd->add_option("--magnitude", args->magnitude_text, "Disturbance magnitude relative to F (default 0.05)");
  cmd->add_option("--engine", args->engine, "Physics engine, or a comma list (box2d,bullet,mujoco), every two paired");
  AddMethodOption(cmd, args->options.method, "Planner: optimal (default) or paper");
  CLI::Option* quality =
      cmd->add_option("--min-quality", args->min_quality,
                      "Plan with every triple of Ferrari-Canny quality >= Q (0: plain force closure; "
                      "default: the Q the magnitude calls for, docs/protocol.md)")
          ->check(NonNegativeReal());
  cmd->callback([args, quality]() {
    args->min_quality_given = quality->count() > 0;
    RunValidate(*args);
  });
}

}  // namespace trigrasp::cli
