/// `trigrasp experiment`: runs a robustness experiment from a TOML spec
/// (docs/experiments.md), optionally one shard of it, resuming from the
/// cells a previous run finished, and checks the held rates against a
/// committed baseline.

#include "commands.hpp"

#include "trigrasp/experiment/regression.hpp"
#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/support/folder_lock.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/parallel.hpp"
#include "trigrasp/support/progress.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct ExperimentArgs {
  std::string spec;
  std::string out;
  std::string shard = "1/1";
  int threads = 0;
  experiment::RunOptions run;  // --restart, --quiet; the rest is set from the other options
  std::string check;
  std::string write_baseline;
};

void WriteBaselineShowingMoves(const experiment::ExperimentSpec& spec, const std::string& out, const std::string& path);

void RunExperimentCommand(const ExperimentArgs& a) {
  // Everything that can be wrong with the input is checked before a trial runs.
  const experiment::Shard shard = experiment::ParseShard(a.shard);
  CheckThreads(a.threads);
  const experiment::ExperimentSpec spec = experiment::ReadSpec(a.spec);
  if ((!a.check.empty() || !a.write_baseline.empty()) && shard.n != 1)
    throw InputError("--check and --write-baseline need the whole matrix, not --shard " + a.shard);
  for (const experiment::SpecObject& o : spec.skipped_objects) {
    std::fprintf(stderr, "trigrasp: warning: object %s skipped: its dataset folder %s is absent (optional in %s)\n",
                 o.name.c_str(), std::filesystem::path(o.path).parent_path().string().c_str(), spec.source.c_str());
  }
  // The baseline is read and matched to the spec before the first trial.
  if (!a.check.empty()) experiment::RequireBaselineFits(experiment::ReadGateBaseline(a.check), spec);
  if (!a.write_baseline.empty()) experiment::RequireBaselineWritable(spec);
  experiment::RunOptions options = a.run;
  options.out_dir = a.out.empty() ? "results/" + spec.name : a.out;
  options.shard = shard;
  options.threads = ResolveThreads(a.threads);
  const std::string& out = options.out_dir;

  // Ctrl-C, SIGTERM, SIGHUP: no new trial starts, the finished cells are
  // assembled and rendered, and the command says so and exits 128 + the
  // signal (a rerun resumes). One process at a time writes the folder.
  InterruptGuard guard;
  const FolderLock lock(out);
  const experiment::RunStats stats = experiment::RunExperimentWithProgress(spec, options, "experiment " + spec.name);
  if (stats.interrupted) ExitInterrupted(experiment::InterruptedRunNote(options, stats));
  std::fprintf(stderr, "%s\n", experiment::RunStatsLine(spec, options, stats).c_str());

  if (!a.write_baseline.empty()) WriteBaselineShowingMoves(spec, out, a.write_baseline);
  if (!a.check.empty()) CheckExperimentFolder(out, a.check, &spec);
}

// Writes the baseline, first printing what moved against the one it
// replaces, so that the commit that rewrites it shows why.
void WriteBaselineShowingMoves(const experiment::ExperimentSpec& spec, const std::string& out,
                               const std::string& path) {
  if (std::filesystem::is_regular_file(path)) {
    try {
      const experiment::GateBaseline previous = experiment::ReadGateBaseline(path);
      experiment::RequireBaselineFits(previous, spec);
      const experiment::GateResult moved = experiment::RunGate(previous, out, &spec);
      std::fprintf(stderr, "against the previous baseline:\n%s", experiment::GateMarkdown(moved, path).c_str());
    } catch (const InputError& e) {
      std::fprintf(stderr, "against the previous baseline: not comparable: %s\n", e.what());
    }
  } else {
    std::fprintf(stderr, "no previous baseline at %s\n", path.c_str());
  }
  experiment::WriteGateBaseline(spec, out, path);
  std::fprintf(stderr, "baseline written: %s (%zu rows)\n", path.c_str(), experiment::EnumerateCells(spec).size());
}

}  // namespace

void CheckExperimentFolder(const std::string& dir, const std::string& baseline,
                           const experiment::ExperimentSpec* spec) {
  const experiment::FolderCheck check = experiment::CheckFolder(dir, baseline, spec);
  for (const auto& f : check.failures) std::fprintf(stderr, "trigrasp: regression: %s\n", f.c_str());
  if (!check.failures.empty()) {
    std::fprintf(stderr, "%s(also in %s/gate.md)\n", check.summary.c_str(), dir.c_str());
    throw ExitStatus{1};
  }
  for (const auto& n : check.result.notes) std::fprintf(stderr, "trigrasp: note: %s\n", n.c_str());
  std::fprintf(stderr,
               "regression check passed: %zu rows, %zu trials paired, %zu tests, %zu gated grasps re-checked, of %s "
               "against %s\n",
               check.rows, check.result.trials, check.result.tests, check.result.grasps_rechecked, dir.c_str(),
               baseline.c_str());
}

void RegisterExperiment(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand("experiment", "Run a robustness experiment matrix from a TOML spec");
  cmd->add_option("spec", args->spec, "Experiment spec (TOML)")->required();
  cmd->add_option("--out", args->out, "Output folder (default results/<spec name>)");
  cmd->add_option("--shard", args->shard, "Run the k-th of n deterministic slices of the matrix (k/n)");
  cmd->add_option("--threads", args->threads, "Worker threads (0: all cores; results do not depend on it)");
  cmd->add_flag("--restart", args->run.restart, "Discard finished cells in the output folder and run everything");
  cmd->add_flag("--force", args->run.force,
                "Replace the results of another spec in the output folder (removes every file this run does not "
                "write); without it such a folder is refused");
  cmd->add_flag("--quiet", args->run.quiet, "No per-cell progress lines");
  cmd->add_option(
      "--check", args->check,
      "Run the regression gate against this baseline JSON (checked first); exit 1 when a row or measure moves");
  cmd->add_option("--write-baseline", args->write_baseline,
                  "Write this run as the gate's baseline JSON, printing what moved against the one it replaces");
  cmd->callback([args]() { RunExperimentCommand(*args); });
}

}  // namespace trigrasp::cli
