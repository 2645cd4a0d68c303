/// `trigrasp scaling`: the scaling study (scaling_study.hpp) written as
/// scaling.md, scaling.csv, scaling.json and scaling.svg in --out.
/// Ctrl-C: the sizes measured so far are written, marked partial, and the
/// command exits 130.

#include "commands.hpp"

#include "trigrasp/planner_report/scaling_study.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/progress.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct ScalingArgs {
  std::string out_dir = "results/bench";
  ScalingOptions study;
};

void RunScaling(const ScalingArgs& args) {
  const std::filesystem::path out(args.out_dir);
  ScalingOptions study = args.study;
  study.scratch_csv = (out / ".scaling-object.csv").string();
  InterruptGuard guard;
  ProgressBar bar("scaling");
  const ScalingResult result = RunScalingStudy(study, BarStudyControl(bar, std::cerr));
  bar.Finish();
  const ScalingFiles files = RenderScalingStudy(result, study, args.out_dir);
  WriteFilesAtomic(files.InFolder(args.out_dir));
  std::cout << files.md;
  if (result.interrupted()) {
    std::cout.flush();
    ExitInterrupted(InterruptedScalingNote(result, args.out_dir));
  }
}

}  // namespace

void RegisterScaling(CLI::App& app) {
  auto args = std::make_shared<ScalingArgs>();
  CLI::App* cmd = app.add_subcommand("scaling",
                                     "Time reading, T_pn, the paper's plan, the optimal plan and the brute-force "
                                     "optimum against N on an ellipse and an irregular object; fit "
                                     "exponents; write scaling.md/.csv/.json/.svg");
  cmd->add_option("--out", args->out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--mu", args->study.mu, "Friction coefficient")->capture_default_str();
  cmd->add_option("--max-n", args->study.max_n, "Largest N (sizes 40 ... 1e6)")->capture_default_str();
  cmd->add_option("--brute-max-n", args->study.brute_max_n, "Largest N for brute force")->capture_default_str();
  cmd->add_option("--plan-budget", args->study.plan_budget_s,
                  "Stop timing plan when one run is predicted beyond this (s)")
      ->capture_default_str();
  cmd->add_option("--min-time", args->study.min_time_s, "Repeat each measurement until this much CPU time (s)")
      ->capture_default_str();
  cmd->callback([args] { RunScaling(*args); });
}

}  // namespace trigrasp::cli
