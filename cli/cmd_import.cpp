/// `trigrasp import-silhouette`: an object CSV from a silhouette PNG (white
/// object on black, such as the MPEG-7 CE-Shape-1 images).

#include "commands.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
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
    std::cout << args.out_path << ": " << object.size() << " points from " << imported.trace.pixels << " pixels, area "
              << std::abs(SignedArea(object.points)) << " px^2, perimeter " << Perimeter(object.points) << " px\n";
  }
}

}  // namespace

void RegisterImportSilhouette(CLI::App& app) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand("import-silhouette", "object CSV from a silhouette PNG (light object on dark)");
  cmd->add_option("--png", args->png_path, "silhouette image (PNG, at most 4096 x 4096 pixels)")->required();
  cmd->add_option("--points", args->options.points, "samples of the object (6 to 10^6, default 200)");
  cmd->add_option("--out", args->out_path, "object CSV to write ('-' = stdout)")->required();
  cmd->add_option("--threshold", args->options.threshold, "grey level 1..255 from which a pixel is object (128)");
  cmd->add_option("--sigma", args->options.sigma, "Gaussian blur in pixels before tracing (1.0; 0 = none)");
  cmd->callback([args] { RunImport(*args); });
}

}  // namespace trigrasp::cli
