/// `trigrasp cross-engine`: the judge's checks and validate runs in two
/// engines (default box2d and bullet), paired trial by trial; writes the
/// agreement, each engine's judge checks and every disagreement with the
/// `trigrasp simulate` line that replays it (sim::RunCrossEngineReport).

#include "commands.hpp"
#include "input.hpp"
#include "judge_options.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/progress.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner/text.hpp"
#include "trigrasp/sim/cross_engine_report.hpp"
#include "trigrasp/sim/engines.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct CrossArgs {
  std::string out_dir = "results/cross_engine";
  std::string objects_dir = "scenarios/objects";
  std::string engine = sim::kDefaultCrossEngines;
  std::vector<std::string> retired_engines;  // the old --engines A B
  unsigned long long seed = 1;
  int threads = 0;
  long long triples = 150;
  long long threshold_triples = 40;
  long long vertex_triples = 60;
  long long validate_trials = 100;
  double validate_mu = 0.5;
  std::string method = "optimal";
};

// One pair of engines, written to @p out_dir.
void RunCrossEnginePair(const CrossArgs& a, const std::array<std::string, 2>& pair, const std::string& out_dir) {
  const sim::JudgeConfig config = JudgeConfigFrom(a.seed, a.threads, a.triples, a.threshold_triples, a.vertex_triples);
  CheckCount("--validate-trials", a.validate_trials, 0, sim::kMaxTrials);
  if (!(a.validate_mu > 0) || !std::isfinite(a.validate_mu)) {
    throw InputError("--validate-mu " + RoundTrip(a.validate_mu) + " must be finite and > 0");
  }
  const std::array<std::unique_ptr<sim::Engine>, 2> engines = {sim::MakeEngine(pair[0]), sim::MakeEngine(pair[1])};
  // Read before any work, so a bad scenario object leaves no output.
  std::vector<sim::ReportObject> scenario;
  for (const auto& f : CsvFilesIn(a.objects_dir)) scenario.push_back({LoadNamedObject(f), f});
  sim::CrossEngineOptions options;
  options.out_dir = a.out_dir;
  options.write_dir = out_dir;
  options.engine_list = a.engine;
  options.validate_trials = a.validate_trials;
  options.validate_mu = a.validate_mu;
  options.method = a.method;

  InterruptGuard guard;
  PhaseBars bars;
  const sim::CrossEngineReport report = sim::RunCrossEngineReport(
      {engines[0].get(), engines[1].get()}, scenario, config, options, sim::BarReportControl(bars));
  bars.Finish();
  WriteFilesAtomic(report.files);
  std::fputs(report.summary.c_str(), stdout);
  if (report.interrupted) {
    ExitInterrupted("the report holds the trials that finished and says it is partial: " +
                    (std::filesystem::path(out_dir) / "report.md").string());
  }
}

// --engine A,B compares A with B in --out; a list of more engines compares
// every pair, each in its own folder --out/A_B.
void RunCrossEngine(const CrossArgs& a) {
  if (!a.retired_engines.empty()) {
    throw InputError("cross-engine: --engines A B is now spelled --engine A,B (--engine " + a.retired_engines[0] + "," +
                     a.retired_engines.back() + ")");
  }
  const std::vector<std::string> list = sim::ParseEngineList(a.engine);
  if (list.size() < 2) throw InputError("cross-engine: --engine " + a.engine + " needs two or more engines (box2d,bullet)");
  for (size_t i = 0; i < list.size(); ++i) {
    for (size_t k = i + 1; k < list.size(); ++k) {
      const std::string dir =
          list.size() == 2 ? a.out_dir : (std::filesystem::path(a.out_dir) / (list[i] + "_" + list[k])).string();
      RunCrossEnginePair(a, {list[i], list[k]}, dir);
    }
  }
}

}  // namespace

void RegisterCrossEngine(CLI::App& app) {
  auto args = std::make_shared<CrossArgs>();
  CLI::App* cmd = app.add_subcommand(
      "cross-engine", "Judge checks and validate runs in two engines, paired; write results/cross_engine/");
  cmd->add_option("--out", args->out_dir, "Output directory");
  cmd->add_option("--objects-dir", args->objects_dir, "Directory of scenario object CSVs, used when present");
  cmd->add_option("--engine", args->engine, "Engines compared, as a comma list (more than two: every pair)")
      ->capture_default_str();
  cmd->add_option("--engines", args->retired_engines, "Retired: use --engine A,B")->expected(1, 2)->group("");
  cmd->add_option("--seed", args->seed, "Run seed");
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)");
  cmd->add_option("--triples", args->triples, "Judge (b) random triples per object");
  cmd->add_option("--threshold-triples", args->threshold_triples, "Judge (c) triples per object");
  cmd->add_option("--vertex-triples", args->vertex_triples, "Judge (d) vertex triples per object");
  cmd->add_option("--validate-trials", args->validate_trials, "Validate trials per arm and object");
  cmd->add_option("--validate-mu", args->validate_mu, "Friction of the validate runs");
  cmd->add_option("--method", args->method, "Planner of the validate runs: optimal (default) or paper")
      ->check(CLI::IsMember(RegionPlannerNames()));
  cmd->callback([args]() { RunCrossEngine(*args); });
}

}  // namespace trigrasp::cli
