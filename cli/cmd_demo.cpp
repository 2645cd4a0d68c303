/// `trigrasp demo`: the main job, as `experiment` on an embedded spec: the
/// paper's (scenarios/experiments/paper.toml, compiled in, so the paper's
/// published numbers of Section IV have one home) on its two objects built
/// into the program, with the planners' arms (regions and centres of paper
/// and optimal), as experiment::MakeDemoSpec (demo.hpp) sets it up, in the
/// engines of --engine. Prints the report's Table I (both planners beside the
/// published regions) and Table II (held rates with Wilson intervals).

#include "commands.hpp"

#include "trigrasp/experiment/demo.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/support/folder_lock.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/parallel.hpp"
#include "trigrasp/support/progress.hpp"

#include "demo_spec.hpp"  // kPaperSpecToml, generated from scenarios/experiments/paper.toml

#include <CLI/CLI.hpp>

#include <unistd.h>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  long long trials = 50;  // per cell: 100 per arm and engine over the two errors
  std::uint64_t seed = 1;
  int threads = 0;
  std::string engine;  // empty: every compiled engine
  std::string out;     // empty: a temporary folder, removed at the end
};

void RunDemo(const DemoArgs& a) {
  CheckCount("--trials", a.trials, 1, 10'000'000);
  CheckThreads(a.threads);
  const std::vector<std::string> engines = a.engine.empty() ? sim::AvailableEngines() : sim::ParseEngineList(a.engine);

  const experiment::TemporaryFolder scratch(fs::temp_directory_path() /
                                            ("trigrasp-demo-" + std::to_string(::getpid())));
  const experiment::ExperimentSpec spec =
      experiment::MakeDemoSpec(kPaperSpecToml, scratch.path, static_cast<int>(a.trials), a.seed, engines);
  const std::string out = a.out.empty() ? (scratch.path / "demo").string() : a.out;

  InterruptGuard guard;
  const FolderLock lock(out);
  experiment::RunOptions options;
  options.out_dir = out;
  options.threads = ResolveThreads(a.threads);
  options.quiet = true;
  const experiment::RunStats stats = experiment::RunExperimentWithProgress(spec, options, "demo");
  std::cout << experiment::DemoTables(stats.report);
  if (!a.out.empty()) std::cout << "\nThe whole report (plots, summary, LaTeX tables): " << out << "\n";
  std::cout << "\nMore: trigrasp plan --svg, trigrasp validate --csv, trigrasp experiment "
               "scenarios/experiments/paper.toml\n"
            << std::flush;
  if (stats.interrupted) ExitInterrupted("the rows above hold the trials that finished");
}

}  // namespace

void RegisterDemo(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The main job: the paper's experiment (paper.toml, built in) on ellipse40 and blob223 in the engines; "
      "prints Table I and Table II");
  cmd->add_option("--trials", args->trials, "Trials per cell (object, arm, error, engine); 100 per arm and engine")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Run seed")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)")->capture_default_str();
  cmd->add_option("--engine", args->engine, "Engines as a comma list (box2d,bullet); default: every compiled engine");
  cmd->add_option("--out", args->out, "Keep the experiment folder here (default: a temporary one); a rerun resumes");
  cmd->callback([args] { RunDemo(*args); });
}

}  // namespace trigrasp::cli
