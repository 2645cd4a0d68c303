/// `trigrasp table DIR [--check BASELINE]`: re-renders the summary, tables
/// and plots of an experiment folder from its trials.csv, without running
/// anything; warns when the folder is partial (a shard, an interrupted run).

#include "commands.hpp"

#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/runner.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace trigrasp::cli {

void RegisterTable(CLI::App& app) {
  struct Args {
    std::string dir;
    std::string check;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("table", "Re-render an experiment's tables and plots from its CSV");
  cmd->add_option("dir", args->dir, "Experiment output folder")->required();
  cmd->add_option("--check", args->check, "Then compare held rates with this baseline JSON; exit 1 on a significant drop");
  cmd->callback([args]() {
    const experiment::ReportInfo info = experiment::WriteReport(args->dir);
    std::fprintf(stderr, "rendered %s: summary.csv, summary.json, table1/2 .md and .tex, thresholds.md, appendix.md, pairwise.md, analysis.json, plots/\n", args->dir.c_str());
    if (!info.missing.empty()) {
      const experiment::Shard shard = experiment::ReadShardMarker(args->dir);
      std::fprintf(stderr,
                   "trigrasp: warning: %s is partial: %zu of %d cells of the matrix missing%s; the tables say so\n",
                   args->dir.c_str(), info.missing.size(), info.cells_in_matrix,
                   shard.n > 1 ? (" (it is shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n) +
                                  ": merge the shards with trigrasp merge)")
                                     .c_str()
                               : "");
    }
    if (!args->check.empty()) CheckExperimentFolder(args->dir, args->check);
  });
}

}  // namespace trigrasp::cli
