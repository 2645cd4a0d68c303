/// `trigrasp generate-objects`: writes every committed scenario object from
/// its generator (planner/geometry/generators.cpp), so anyone can regenerate
/// scenarios/objects/ and check it is unchanged.

#include "commands.hpp"

#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct GenerateArgs {
  std::string out_dir = "scenarios/objects";
};

void RunGenerate(const GenerateArgs& args) {
  std::error_code ec;
  if (std::filesystem::exists(args.out_dir, ec) && !std::filesystem::is_directory(args.out_dir, ec)) {
    throw InputError(args.out_dir + ": exists and is not a directory");
  }
  for (const ScenarioObject& s : MakeScenarioObjects()) {
    const std::string path = (std::filesystem::path(args.out_dir) / s.file).string();
    WriteFileAtomic(path, FormatObjectCsv(s.object, s.comment));
    std::cout << path << ": " << s.object.size() << " points" << (s.concave ? ", concave" : ", convex") << "\n";
  }
}

}  // namespace

void RegisterGenerateObjects(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand("generate-objects", "regenerate the committed scenario objects");
  cmd->add_option("--out", args->out_dir, "output directory (default scenarios/objects)");
  cmd->callback([args] { RunGenerate(*args); });
}

}  // namespace trigrasp::cli
