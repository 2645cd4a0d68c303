/// `trigrasp import-silhouette`: an object CSV from a silhouette PNG (white
/// object on black, such as the MPEG-7 CE-Shape-1 images).

#include "commands.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace trigrasp::cli {
namespace {

struct ImportArgs {
  std::string png_path;
  std::string out_path;
  SilhouetteOptions options;
};

void RunImport(const ImportArgs& args) {
  // Options first, then the image is decoded and traced once.
  CheckSilhouetteOptions(args.options, args.png_path);
  const Silhouette s = TraceSilhouette(ReadPng(args.png_path), args.options, args.png_path);
  const Object object =
      SilhouetteObject(s, args.options, std::filesystem::path(args.png_path).stem().string(), args.png_path);
  std::ostringstream comment;
  comment << "Imported from the silhouette " << std::filesystem::path(args.png_path).filename().string()
          << " by trigrasp import-silhouette --points " << args.options.points << " --threshold "
          << args.options.threshold << " --sigma " << args.options.sigma << ".\n"
          << "Largest 8-connected component (" << s.components << " found), holes filled (" << s.holes_filled
          << " pixels), " << s.pixels << " pixels;\n"
          << "outer boundary by marching squares at level 0.5 after a Gaussian blur, resampled uniformly by arc "
             "length.\n"
          << "Units are pixels, y flipped to grow upward. Normals estimated from the samples (perpendicular to the "
             "central-difference chord).";
  WriteFileAtomic(args.out_path, FormatObjectCsv(object, comment.str()));
  if (args.out_path != "-") {
    std::cout << args.out_path << ": " << object.size() << " points from " << s.pixels << " pixels, area "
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
