/// `trigrasp quality`: how good the partial representation T_pn is, measured
/// against brute force on every scenario object (partition_quality_report.hpp).
/// Writes a Markdown table, JSON, and a CSV listing every wrongly marked pair.
/// Ctrl-C: the objects measured so far are written, marked partial, and the
/// command exits 130.

#include "commands.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/option_values.hpp"
#include "trigrasp/planner/partition_quality_report.hpp"
#include "trigrasp/planner/progress.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace trigrasp::cli {
namespace {

namespace fs = std::filesystem;

struct QualityArgs {
  std::string objects_dir = "scenarios/objects";
  std::string silhouettes_dir;
  int silhouette_points = 200;
  std::vector<std::string> mu_texts = {"0.3", "0.5"};
  std::string out_dir = "results/partition_quality";
  int threads = 2;
};

void RunQuality(const QualityArgs& args) {
  QualityStudy study;
  for (const auto& t : args.mu_texts) study.mus.push_back(ParsePositiveNumber("--mu", t));
  study.mu_texts = args.mu_texts;
  study.threads = args.threads;
  if (args.threads < 1) throw InputError("--threads must be >= 1, got " + std::to_string(args.threads));
  for (const fs::path p : FilesWithExtension(args.objects_dir, ".csv")) {
    study.inputs.push_back({p.stem().string(), "scenarios/objects/" + p.filename().string(), ReadObjectCsv(p.string())});
  }
  if (!args.silhouettes_dir.empty()) {
    study.silhouettes_dir = args.silhouettes_dir;
    study.silhouette_points = args.silhouette_points;
    SilhouetteOptions options;
    options.points = args.silhouette_points;
    for (const fs::path p : FilesWithExtension(args.silhouettes_dir, ".png")) {
      study.inputs.push_back({p.stem().string(),
                              "mpeg7/" + p.filename().string() + " (import-silhouette --points " +
                                  std::to_string(options.points) + ")",
                              ImportSilhouette(p.string(), options)});
    }
  }
  InterruptGuard guard;
  ProgressBar bar("quality");
  RunQualityStudy(study, BarStudyControl(bar, std::cout));
  bar.Finish();
  const QualityFiles files = RenderQualityStudy(study);
  const fs::path out(args.out_dir);
  WriteFilesAtomic({{(out / "quality.md").string(), files.md},
                    {(out / "quality.json").string(), files.json},
                    {(out / "wrong_pairs.csv").string(), files.csv}});
  std::cout << "wrote " << (out / "quality.md").string() << ", quality.json, wrong_pairs.csv\n";
  if (study.interrupted()) {
    std::cout.flush();
    ExitInterrupted(std::to_string(study.rows.size()) + " of " + std::to_string(study.total) +
                    " object and mu pairs measured, written to " + (out / "quality.md").string() +
                    " (marked partial), quality.json and wrong_pairs.csv");
  }
}

}  // namespace

void RegisterQuality(CLI::App& app) {
  auto args = std::make_shared<QualityArgs>();
  CLI::App* cmd = app.add_subcommand("quality", "soundness and completeness of T_pn against brute force");
  cmd->add_option("--objects", args->objects_dir, "directory of object CSVs (default scenarios/objects)");
  cmd->add_option("--silhouettes", args->silhouettes_dir, "also import every PNG of this directory");
  cmd->add_option("--points", args->silhouette_points, "samples per imported silhouette (default 200)");
  cmd->add_option("--mu", args->mu_texts, "friction coefficients (default 0.3 0.5)");
  cmd->add_option("--out", args->out_dir, "output directory (default results/partition_quality)");
  cmd->add_option("--threads", args->threads, "brute-force threads (default 2; results do not depend on it)");
  cmd->callback([args] { RunQuality(*args); });
}

}  // namespace trigrasp::cli
