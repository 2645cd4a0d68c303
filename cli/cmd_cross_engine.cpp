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
// every pair, each in its own folder --out/A_B (sim::CrossEnginePairs).
void RunCrossEngine(const CrossArgs& a) {
  if (!a.retired_engines.empty()) {
    throw InputError("cross-engine: --engines A B is now spelled --engine A,B (--engine " + a.retired_engines[0] + "," +
                     a.retired_engines.back() + ")");
  }
  sim::CrossEngineOptions options = a.options;
  const std::vector<sim::CrossEnginePair> pairs = sim::CrossEnginePairs(options.engine_list, options.out_dir);
  const sim::JudgeConfig config = a.judge.Config();
  sim::CheckCrossEngineOptions(options);
  // Read before any work, so a bad scenario object leaves no output.
  std::vector<sim::ReportObject> scenario;
  for (const auto& f : EntriesWithExtension(a.objects_dir, ".csv")) scenario.push_back({ReadNamedObjectCsv(f), f});

  // A longer list: every pair draws the judge's trials with the largest
  // skin of the list, so that all pairs run the same trials and the list's
  // agreement joins them.
  const std::vector<std::string> list = sim::ParseEngineList(options.engine_list);
  if (pairs.size() > 1) {
    for (const auto& name : list)
      options.draw_skin = std::max(options.draw_skin, sim::MakeEngine(name)->Info().polygon_skin);
  }
  std::vector<sim::CrossEngineReport> reports;
  for (const sim::CrossEnginePair& pair : pairs) {
    const sim::EngineSet engines({pair.engines[0], pair.engines[1]});
    options.write_dir = pair.dir;
    auto report = RunFileReport(
        [&](const sim::ReportControl& control) {
          return sim::RunCrossEngineReport({engines.Pointers()[0], engines.Pointers()[1]}, scenario, config, options,
                                           control);
        },
        (std::filesystem::path(pair.dir) / "report.md").string());
    if (pairs.size() > 1) reports.push_back(std::move(report));
  }
  if (pairs.size() > 1) {
    const sim::EngineListAgreement all =
        sim::CompareEngineList(list, reports, options.out_dir, sim::CrossEngineCommand(config, options));
    WriteFilesAtomic(all.files);
    std::fputs(all.summary.c_str(), stdout);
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
