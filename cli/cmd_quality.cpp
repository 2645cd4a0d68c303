/// `trigrasp quality`: how good the partial representation T_pn is, measured
/// against brute force on every scenario object (partition_quality_report.hpp).
/// Writes a Markdown table, JSON, and a CSV listing every wrongly marked pair.
/// Ctrl-C: the objects measured so far are written, marked partial, and the
/// command exits 130.

#include "commands.hpp"

#include "trigrasp/planner_report/partition_quality_report.hpp"
#include "trigrasp/silhouette/silhouette.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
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
  std::string objects_dir = "scenarios/objects";
  std::string out_dir = "results/partition_quality";
  // --silhouettes, --points, --mu (as text), --threads, defaults set in
  // RegisterQuality; mus and inputs are read from them.
  QualityStudy study;
};

void RunQuality(const QualityArgs& args) {
  QualityStudy study = args.study;
  for (const auto& t : study.mu_texts) study.mus.push_back(ParsePositiveNumber("--mu", t));
  if (study.threads < 1) throw InputError("--threads must be >= 1, got " + std::to_string(study.threads));
  study.inputs = QualityObjectInputs(args.objects_dir);
  if (!study.silhouettes_dir.empty()) {
    SilhouetteOptions options;
    options.points = study.silhouette_points;
    options.allow_border = true;  // the MPEG-7 silhouettes are tight crops, some touching the border
    for (const fs::path p : FilesWithExtension(study.silhouettes_dir, ".png")) {
      ImportedSilhouette imported = ImportSilhouetteTrace(p.string(), options);
      study.inputs.push_back({p.stem().string(),
                              "mpeg7/" + p.filename().string() + " (import-silhouette --points " +
                                  std::to_string(options.points) +
                                  (imported.trace.border_contact > 0 ? " --allow-border" : "") + ")",
                              std::move(imported.object)});
    }
  }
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
  args->study.mu_texts = {"0.3", "0.5"};
  args->study.threads = 2;
  args->study.silhouette_points = 200;
  CLI::App* cmd = app.add_subcommand("quality", "soundness and completeness of T_pn against brute force");
  cmd->add_option("--objects", args->objects_dir, "directory of object CSVs (default scenarios/objects)");
  cmd->add_option("--silhouettes", args->study.silhouettes_dir, "also import every PNG of this directory");
  cmd->add_option("--points", args->study.silhouette_points, "samples per imported silhouette (default 200)");
  cmd->add_option("--mu", args->study.mu_texts, "friction coefficients (default 0.3 0.5)");
  cmd->add_option("--out", args->out_dir, "output directory (default results/partition_quality)");
  cmd->add_option("--threads", args->study.threads, "brute-force threads (default 2; results do not depend on it)");
  cmd->callback([args] { RunQuality(*args); });
}

}  // namespace trigrasp::cli
