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

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

namespace trigrasp::cli {
namespace {

struct ExperimentArgs {
  std::string spec;
  std::string out;
  std::string shard = "1/1";
  int threads = 0;
  bool restart = false;
  bool quiet = false;
  std::string check;
  std::string write_baseline;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void RunExperimentCommand(const ExperimentArgs& a) {
  // Everything that can be wrong with the input is checked before a trial runs.
  const experiment::Shard shard = experiment::ParseShard(a.shard);
  if (a.threads < 0) throw InputError("--threads must be >= 1, got " + std::to_string(a.threads));
  const experiment::ExperimentSpec spec = experiment::ReadSpec(a.spec);
  if ((!a.check.empty() || !a.write_baseline.empty()) && shard.n != 1)
    throw InputError("--check and --write-baseline need the whole matrix, not --shard " + a.shard);
  if (!a.check.empty() && !std::filesystem::is_regular_file(a.check))
    throw InputError("--check " + a.check + ": baseline file does not exist");
  const std::string out = a.out.empty() ? "results/" + spec.name : a.out;
  int threads = a.threads;
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  const experiment::TrialBackend backend = experiment::MakeProtocolBackend(spec, threads);
  experiment::RunOptions options;
  options.out_dir = out;
  options.shard = shard;
  options.threads = threads;
  options.restart = a.restart;
  options.quiet = a.quiet;
  const experiment::RunStats stats = experiment::RunExperiment(spec, backend, options);
  std::fprintf(stderr, "experiment %s: shard %d/%d, %d cells (%d resumed), %lld trials run, %.1f s on %d threads -> %s\n",
               spec.name.c_str(), shard.k, shard.n, stats.cells, stats.cells_resumed, stats.trials_run, stats.seconds,
               threads, out.c_str());

  if (a.check.empty() && a.write_baseline.empty()) return;
  const std::string trials = (std::filesystem::path(out) / "trials.csv").string();
  const auto rows = experiment::SummarizeTrials(ReadFile(trials), trials);
  if (!a.write_baseline.empty()) {
    experiment::WriteBaseline(rows, a.write_baseline);
    std::fprintf(stderr, "baseline written: %s (%zu rows)\n", a.write_baseline.c_str(), rows.size());
  }
  if (!a.check.empty()) {
    const auto failures = experiment::CheckBaseline(rows, a.check);
    for (const auto& f : failures) std::fprintf(stderr, "trigrasp: regression: %s\n", f.c_str());
    if (!failures.empty()) throw ExitStatus{1};
    std::fprintf(stderr, "regression check passed: %zu rows against %s\n", rows.size(), a.check.c_str());
  }
}

}  // namespace

void RegisterExperiment(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand("experiment", "Run a robustness experiment matrix from a TOML spec");
  cmd->add_option("spec", args->spec, "Experiment spec (TOML)")->required();
  cmd->add_option("--out", args->out, "Output folder (default results/<spec name>)");
  cmd->add_option("--shard", args->shard, "Run the k-th of n deterministic slices of the matrix (k/n)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores; results do not depend on it)");
  cmd->add_flag("--restart", args->restart, "Discard finished cells in the output folder and run everything");
  cmd->add_flag("--quiet", args->quiet, "No per-cell progress lines");
  cmd->add_option("--check", args->check, "Compare held rates with this baseline JSON; exit 1 on a significant drop");
  cmd->add_option("--write-baseline", args->write_baseline, "Write the held counts of this run as the baseline JSON");
  cmd->callback([args]() { RunExperimentCommand(*args); });
}

}  // namespace trigrasp::cli
