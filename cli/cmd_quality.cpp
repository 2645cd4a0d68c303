/// `trigrasp quality`: how good the partial representation T_pn is, measured
/// against brute force on every scenario object (partition_quality_report.hpp).
/// Writes a Markdown table, JSON, and a CSV listing every wrongly marked pair.
/// Ctrl-C: the objects measured so far are written, marked partial, and the
/// command exits 130.

#include "commands.hpp"

#include "trigrasp/planner_report/partition_quality_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/progress.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::cli {
namespace {

namespace fs = std::filesystem;

struct QualityArgs {
  std::string out_dir = "results/partition_quality";
  QualityStudy study;           // every option of the study, defaults in QualityStudy
  std::string retired_objects;  // the old --objects DIR
};

void RunQuality(const QualityArgs& args) {
  if (!args.retired_objects.empty()) {
    throw InputError("quality: --objects DIR is now spelled --objects-dir DIR (--objects takes files in judge)");
  }
  QualityStudy study = args.study;
  ReadQualityInputs(study);
  InterruptGuard guard;
  ProgressBar bar("quality");
  RunQualityStudy(study, BarStudyControl(bar, std::cout));
  bar.Finish();
  WriteFilesAtomic(RenderQualityStudy(study).InFolder(args.out_dir));
  const fs::path out(args.out_dir);
  std::cout << "wrote " << (out / "quality.md").string() << ", quality.json, wrong_pairs.csv\n";
  if (study.interrupted()) {
    std::cout.flush();
    ExitInterrupted(InterruptedQualityNote(study, args.out_dir));
  }
}

}  // namespace

void RegisterQuality(CLI::App& app) {
  auto args = std::make_shared<QualityArgs>();
  CLI::App* cmd = app.add_subcommand("quality", "soundness and completeness of T_pn against brute force");
  cmd->add_option("--objects-dir", args->study.objects_dir, "directory of object CSVs")->capture_default_str();
  cmd->add_option("--objects", args->retired_objects, "Retired: use --objects-dir DIR")->group("");
  cmd->add_option("--silhouettes", args->study.silhouettes_dir, "also import every PNG of this directory");
  cmd->add_option("--points", args->study.silhouette_points, "samples per imported silhouette")->capture_default_str();
  cmd->add_option("--mu", args->study.mu_texts, "friction coefficients")->capture_default_str();
  cmd->add_option("--out", args->out_dir, "output directory")->capture_default_str();
  cmd->add_option("--threads", args->study.threads, "brute-force threads (0: all cores; results do not depend on it)")
      ->capture_default_str();
  cmd->callback([args] { RunQuality(*args); });
}

}  // namespace trigrasp::cli
