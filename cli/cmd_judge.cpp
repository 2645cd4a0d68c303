/// `trigrasp judge`: the checks that the physics judge itself is right,
/// written as a Markdown report and JSON (sim::RunJudgeReport).

#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/judge_report.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct JudgeArgs {
  std::string out_dir = "results/judge";
  std::string objects_dir = "scenarios/objects";
  std::vector<std::string> objects;
  sim::JudgeOptions judge;
  std::string engine = "box2d";
};

void RunJudge(const JudgeArgs& a) {
  const sim::JudgeConfig config = a.judge.Config();
  const auto engine = sim::MakeEngine(sim::ParseJudgeEngine(a.engine));
  const std::vector<std::string> files = a.objects.empty() ? EntriesWithExtension(a.objects_dir, ".csv") : a.objects;
  std::vector<Object> objects;
  objects.reserve(files.size());
  for (const auto& f : files) objects.push_back(ReadNamedObjectCsv(f));

  RunFileReport(
      [&](const sim::ReportControl& control) {
        return sim::RunJudgeReport(*engine, objects, config, a.out_dir, control);
      },
      (std::filesystem::path(a.out_dir) / "judge.md").string());
}

}  // namespace

void RegisterJudge(CLI::App& app) {
  auto args = std::make_shared<JudgeArgs>();
  CLI::App* cmd = app.add_subcommand("judge", "Check the physics judge against theory; write results/judge/");
  cmd->add_option("--out", args->out_dir, "Output directory");
  cmd->add_option("--objects", args->objects, "Object CSV files (default: built-in objects + --objects-dir)");
  cmd->add_option("--objects-dir", args->objects_dir, "Directory of scenario object CSVs, used when present");
  AddJudgeOptions(cmd, args->judge, "");
  cmd->add_option("--engine", args->engine, "Physics engine: one of " + sim::EngineListText(sim::AvailableEngines()));
  cmd->callback([args]() { RunJudge(*args); });
}

}  // namespace trigrasp::cli
