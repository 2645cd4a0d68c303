/// `trigrasp cross-engine`: the judge's checks and validate runs in two
/// engines (default box2d and bullet), paired trial by trial; writes the
/// agreement, each engine's judge checks and every disagreement with the
/// `trigrasp simulate` line that replays it (sim::RunCrossEngineReport).

#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/cross_engine_report.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace trigrasp::cli {
namespace {

struct CrossArgs {
  // --out, --engine, --validate-trials, --validate-mu, --method; write_dir is each pair's.
  sim::CrossEngineOptions options{
      .out_dir = "results/cross_engine", .write_dir = {}, .engine_list = sim::kDefaultCrossEngines};
  std::string objects_dir = "scenarios/objects";
  std::vector<std::string> retired_engines;  // the old --engines A B
  sim::JudgeOptions judge{.triples = 150, .threshold_triples = 40, .vertex_triples = 60};
};

// --engine A,B compares A with B in --out; a list of more engines compares
// every pair, each in its own folder --out/A_B (sim::RunCrossEngineList).
void RunCrossEngine(const CrossArgs& a) {
  if (!a.retired_engines.empty()) {
    throw InputError("cross-engine: --engines A B is now spelled --engine A,B (--engine " + a.retired_engines[0] + "," +
                     a.retired_engines.back() + ")");
  }
  sim::CrossEnginePairs(a.options.engine_list, a.options.out_dir);  // a bad list first, as before any work
  const sim::JudgeConfig config = a.judge.Config();
  sim::CheckCrossEngineOptions(a.options);
  // Read before any work, so a bad scenario object leaves no output.
  std::vector<sim::ReportObject> scenario;
  for (const auto& f : EntriesWithExtension(a.objects_dir, ".csv")) scenario.push_back({ReadNamedObjectCsv(f), f});
  const auto all =
      sim::RunCrossEngineList(scenario, config, a.options, [](const sim::CrossEnginePair& pair, const auto& run) {
        return RunFileReport(run, (std::filesystem::path(pair.dir) / "report.md").string());
      });
  if (all) {
    WriteFilesAtomic(all->files);
    std::fputs(all->summary.c_str(), stdout);
  }
}

}  // namespace

void RegisterCrossEngine(CLI::App& app) {
  auto args = std::make_shared<CrossArgs>();
  CLI::App* cmd = app.add_subcommand(
      "cross-engine", "Judge checks and validate runs in two engines, paired; write results/cross_engine/");
  cmd->add_option("--out", args->options.out_dir, "Output directory");
  cmd->add_option("--objects-dir", args->objects_dir, "Directory of scenario object CSVs, used when present");
  cmd->add_option("--engine", args->options.engine_list,
                  "Engines compared, as a comma list (more than two: every pair)")
      ->capture_default_str();
  cmd->add_option("--engines", args->retired_engines, "Retired: use --engine A,B")->expected(1, 2)->group("");
  AddJudgeOptions(cmd, args->judge, "Judge ");
  cmd->add_option("--validate-trials", args->options.validate_trials, "Validate trials per arm and object");
  cmd->add_option("--validate-mu", args->options.validate_mu, "Friction of the validate runs");
  AddMethodOption(cmd, args->options.method, "Planner of the validate runs: optimal (default) or paper");
  cmd->callback([args]() { RunCrossEngine(*args); });
}

}  // namespace trigrasp::cli
