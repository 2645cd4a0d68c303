/// `trigrasp merge DIR... --out DIR [--partial] [--check BASELINE]`: joins
/// the folders of a sharded experiment into the same bytes as an unsharded
/// run; an incomplete or inconsistent set is refused unless --partial.

#include "commands.hpp"

#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/support/folder_lock.hpp"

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
    bool partial = false;
    std::string check;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("merge", "Join the output folders of experiment shards");
  cmd->add_option("dirs", args->dirs, "Shard output folders")->required();
  cmd->add_option("--out", args->out, "Merged output folder")->required();
  cmd->add_flag("--partial", args->partial,
                "Merge even when shards or cells are missing or damaged; every table then says it is partial");
  cmd->add_option("--check", args->check,
                  "Then run the regression gate against this baseline JSON (arcs not re-checked: no spec); exit 1 when "
                  "a row or measure moves");
  cmd->callback([args]() {
    const FolderLock lock(args->out);
    const experiment::MergeResult r = experiment::MergeExperiments(args->dirs, args->out, args->partial);
    for (const auto& w : r.warnings) std::fprintf(stderr, "trigrasp: warning: %s; left out\n", w.c_str());
    std::fprintf(stderr, "merged %zu folders into %s", args->dirs.size(), args->out.c_str());
    if (!r.missing.empty())
      std::fprintf(stderr, "; PARTIAL: %zu of %d cells of the matrix missing", r.missing.size(), r.cells);
    std::fprintf(stderr, "\n");
    if (!args->check.empty()) CheckExperimentFolder(args->out, args->check);
  });
}

}  // namespace trigrasp::cli
