/// `trigrasp judge`: the checks that the physics judge itself is right,
/// written as a Markdown report and JSON (sim::RunJudgeReport).

#include "commands.hpp"
#include "judge_options.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/progress.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/judge_report.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct JudgeArgs {
  std::string out_dir = "results/judge";
  std::string objects_dir = "scenarios/objects";
  std::vector<std::string> objects;
  unsigned long long seed = 1;
  int threads = 0;
  long long triples = 100;
  long long threshold_triples = 25;
  long long vertex_triples = 40;
  std::string engine = "box2d";
};

void RunJudge(const JudgeArgs& a) {
  const sim::JudgeConfig config = JudgeConfigFrom(a.seed, a.threads, a.triples, a.threshold_triples, a.vertex_triples);
  const std::vector<std::string> list = sim::ParseEngineList(a.engine);
  if (list.size() != 1) {
    throw InputError("--engine " + a.engine + ": judge checks one engine; cross-engine --engine " + a.engine +
                     " compares them");
  }
  const auto engine = sim::MakeEngine(list[0]);
  const std::vector<std::string> files = a.objects.empty() ? CsvFilesIn(a.objects_dir) : a.objects;
  std::vector<Object> objects;
  for (const auto& f : files) objects.push_back(LoadNamedObject(f));

  InterruptGuard guard;
  PhaseBars bars;
  const sim::JudgeReport report =
      sim::RunJudgeReport(*engine, objects, config, a.out_dir, sim::BarReportControl(bars));
  bars.Finish();
  WriteFilesAtomic(report.files);
  std::fputs(report.summary.c_str(), stdout);
  if (report.interrupted) {
    ExitInterrupted("the report holds the trials that finished and says it is partial: " +
                    (std::filesystem::path(a.out_dir) / "judge.md").string());
  }
}

}  // namespace

void RegisterJudge(CLI::App& app) {
  auto args = std::make_shared<JudgeArgs>();
  CLI::App* cmd = app.add_subcommand("judge", "Check the physics judge against theory; write results/judge/");
  cmd->add_option("--out", args->out_dir, "Output directory");
  cmd->add_option("--objects", args->objects, "Object CSV files (default: built-in objects + --objects-dir)");
  cmd->add_option("--objects-dir", args->objects_dir, "Directory of scenario object CSVs, used when present");
  cmd->add_option("--seed", args->seed, "Run seed");
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)");
  cmd->add_option("--triples", args->triples, "(b) random triples per object");
  cmd->add_option("--threshold-triples", args->threshold_triples, "(c) triples per object");
  cmd->add_option("--vertex-triples", args->vertex_triples, "(d) vertex triples per object");
  cmd->add_option("--engine", args->engine, "Physics engine (one name: box2d or bullet)");
  cmd->callback([args]() { RunJudge(*args); });
}

}  // namespace trigrasp::cli
