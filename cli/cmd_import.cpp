/// `trigrasp import-silhouette`: an object CSV from a silhouette PNG (a light
/// object on a dark background, such as the MPEG-7 CE-Shape-1 images, or a
/// dark one on a light background).

#include "commands.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/silhouette/silhouette.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct ImportArgs {
  std::string png_path;
  std::string out_path;
  SilhouetteOptions options;
};

void RunImport(const ImportArgs& args) {
  const ImportedSilhouette imported = ImportSilhouetteTrace(args.png_path, args.options);
  const Object& object = imported.object;
  WriteFileAtomic(args.out_path, FormatObjectCsv(object, SilhouetteCsvComment(imported, args.options, args.png_path)));
  if (args.out_path != "-") {
    std::cout << args.out_path << ": " << SilhouetteSummary(imported) << "\n";
  }
}

}  // namespace

void RegisterImportSilhouette(CLI::App& app) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd =
      app.add_subcommand("import-silhouette",
                         "object CSV from a silhouette PNG (the side that holds most of the border is the background)");
  cmd->add_option("--png", args->png_path, "silhouette image (PNG, at most 4096 x 4096 pixels)")->required();
  cmd->add_option("--points", args->options.points, "samples of the object (6 to 10^6)")->capture_default_str();
  cmd->add_option("--out", args->out_path, "object CSV to write ('-' = stdout)")->required();
  cmd->add_option("--threshold", args->options.threshold, "grey level 1..255 from which a pixel is light")
      ->capture_default_str();
  cmd->add_option("--sigma", args->options.sigma, "Gaussian blur in pixels before tracing (0 = none)")
      ->capture_default_str();
  cmd->add_flag("--invert", args->options.invert, "the object is the side that holds most of the image border");
  cmd->add_flag("--allow-border", args->options.allow_border,
                "trace an object that touches the image border (its outline there is the image's edge)");
  cmd->callback([args] { RunImport(*args); });
}

}  // namespace trigrasp::cli
