/// `trigrasp merge DIR... --out DIR`: joins the folders of a sharded
/// experiment into the same bytes as an unsharded run.

#include "commands.hpp"

#include "trigrasp/experiment/runner.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace trigrasp::cli {

void RegisterMerge(CLI::App& app) {
  struct Args {
    std::vector<std::string> dirs;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("merge", "Join the output folders of experiment shards");
  cmd->add_option("dirs", args->dirs, "Shard output folders")->required();
  cmd->add_option("--out", args->out, "Merged output folder")->required();
  cmd->callback([args]() {
    const int missing = experiment::MergeExperiments(args->dirs, args->out);
    std::fprintf(stderr, "merged %zu folders into %s", args->dirs.size(), args->out.c_str());
    if (missing > 0) std::fprintf(stderr, "; %d cells of the matrix are still missing", missing);
    std::fprintf(stderr, "\n");
  });
}

}  // namespace trigrasp::cli
