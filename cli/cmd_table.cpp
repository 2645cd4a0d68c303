/// `trigrasp table DIR [--check BASELINE]`: re-renders the summary, tables
/// and plots of an experiment folder from its trials.csv, without running
/// anything; warns when the folder is partial (a shard, an interrupted run).

#include "commands.hpp"

#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/support/folder_lock.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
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
  cmd->add_option("--check", args->check,
                  "Then run the regression gate against this baseline JSON (arcs not re-checked: no spec); exit 1 when "
                  "a row or measure moves");
  cmd->callback([args]() {
    const FolderLock lock(args->dir);
    experiment::CheckFolderAgreement(args->dir);
    const experiment::ReportInfo info = experiment::WriteReport(args->dir);
    std::error_code ec;
    const bool metrics = std::filesystem::is_regular_file(std::filesystem::path(args->dir) / "metrics.md", ec);
    std::fprintf(stderr,
                 "rendered %s: summary.csv, summary.json, table1/2 .md and .tex, thresholds.md, appendix.md, "
                 "pairwise.md, analysis.json, %splots/, README.md\n",
                 args->dir.c_str(), metrics ? "metrics.md, " : "");
    const std::string partial = experiment::PartialFolderWarning(args->dir, info);
    if (!partial.empty()) std::fprintf(stderr, "trigrasp: warning: %s\n", partial.c_str());
    if (!args->check.empty()) CheckExperimentFolder(args->dir, args->check);
  });
}

}  // namespace trigrasp::cli
