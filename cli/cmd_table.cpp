/// `trigrasp table DIR`: re-renders the summary, tables and plots of an
/// experiment folder from its trials.csv, without running anything.

#include "commands.hpp"

#include "trigrasp/experiment/report.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace trigrasp::cli {

void RegisterTable(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("table", "Re-render an experiment's tables and plots from its CSV");
  cmd->add_option("dir", *dir, "Experiment output folder")->required();
  cmd->callback([dir]() {
    experiment::WriteReport(*dir);
    std::fprintf(stderr, "rendered %s: summary.csv, summary.json, table1/2 .md and .tex, plots/\n", dir->c_str());
  });
}

}  // namespace trigrasp::cli
