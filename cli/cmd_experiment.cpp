/// `trigrasp experiment`: runs a robustness experiment from a TOML spec
/// (docs/experiments.md), optionally one shard of it, resuming from the
/// cells a previous run finished, and checks the held rates against a
/// committed baseline.

#include "commands.hpp"

#include "trigrasp/experiment/regression.hpp"
#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/planner/folder_lock.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/parallel.hpp"
#include "trigrasp/planner/progress.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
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

void RunExperimentCommand(const ExperimentArgs& a) {
  // Everything that can be wrong with the input is checked before a trial runs.
  const experiment::Shard shard = experiment::ParseShard(a.shard);
  if (a.threads < 0) throw InputError("--threads must be >= 0 (0: all cores), got " + std::to_string(a.threads));
  const experiment::ExperimentSpec spec = experiment::ReadSpec(a.spec);
  if ((!a.check.empty() || !a.write_baseline.empty()) && shard.n != 1)
    throw InputError("--check and --write-baseline need the whole matrix, not --shard " + a.shard);
  if (!a.check.empty()) experiment::RequireBaselineFile(a.check);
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

  if (!a.write_baseline.empty()) {
    const auto rows = experiment::SummarizeFolder(out);
    experiment::WriteBaseline(rows, a.write_baseline);
    std::fprintf(stderr, "baseline written: %s (%zu rows)\n", a.write_baseline.c_str(), rows.size());
  }
  if (!a.check.empty()) CheckExperimentFolder(out, a.check);
}

}  // namespace

void CheckExperimentFolder(const std::string& dir, const std::string& baseline) {
  const experiment::FolderCheck check = experiment::CheckFolder(dir, baseline);
  for (const auto& f : check.failures) std::fprintf(stderr, "trigrasp: regression: %s\n", f.c_str());
  if (!check.failures.empty()) throw ExitStatus{1};
  std::fprintf(stderr, "regression check passed: %zu rows of %s against %s\n", check.rows, dir.c_str(),
               baseline.c_str());
}

void RegisterExperiment(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand("experiment", "Run a robustness experiment matrix from a TOML spec");
  cmd->add_option("spec", args->spec, "Experiment spec (TOML)")->required();
  cmd->add_option("--out", args->out, "Output folder (default results/<spec name>)");
  cmd->add_option("--shard", args->shard, "Run the k-th of n deterministic slices of the matrix (k/n)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores; results do not depend on it)");
  cmd->add_flag("--restart", args->run.restart, "Discard finished cells in the output folder and run everything");
  cmd->add_flag("--force", args->run.force,
                "Replace the results of another spec in the output folder (removes every file this run does not "
                "write); without it such a folder is refused");
  cmd->add_flag("--quiet", args->run.quiet, "No per-cell progress lines");
  cmd->add_option("--check", args->check, "Compare held rates with this baseline JSON; exit 1 on a significant drop");
  cmd->add_option("--write-baseline", args->write_baseline, "Write the held counts of this run as the baseline JSON");
  cmd->callback([args]() { RunExperimentCommand(*args); });
}

}  // namespace trigrasp::cli
