#pragma once
/// @file commands.hpp
/// Each subcommand of `trigrasp` registers itself on the application. A
/// command reports bad input by throwing trigrasp::InputError; main turns it
/// into one line on stderr and exit status 2 (an IoError, a file that cannot
/// be written: kIoErrorExitStatus, 4).

#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/sim_report/physics_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/progress.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

namespace trigrasp::cli {

void RegisterDemo(CLI::App& app);
void RegisterPlan(CLI::App& app);
void RegisterFcSpace(CLI::App& app);
void RegisterScaling(CLI::App& app);
void RegisterSimulate(CLI::App& app);
void RegisterValidate(CLI::App& app);
void RegisterJudge(CLI::App& app);
void RegisterCrossEngine(CLI::App& app);
void RegisterExperiment(CLI::App& app);
void RegisterTable(CLI::App& app);
void RegisterMerge(CLI::App& app);
void RegisterGenerateObjects(CLI::App& app);
void RegisterImportSilhouette(CLI::App& app);
void RegisterQuality(CLI::App& app);

/// Thrown by a command that ran but must exit with a non-zero status
/// (e.g. 1 when a regression check fails); main returns code.
struct ExitStatus {
  int code = 1;
};
/// Ends a long command that a signal of InterruptGuard (SIGINT, SIGTERM,
/// SIGHUP) stopped once it has written what was finished: prints
/// "trigrasp: interrupted: <what> (SIGTERM)" on stderr and exits with status
/// 128 + the signal (130, 143, 129: what a shell reports for a process that
/// signal ended). Every long command ends an interrupted run this way.
[[noreturn]] void ExitInterrupted(const std::string& what);
/// Runs a physics report that hands back files (judge, cross-engine): calls
/// @p run with the ReportControl of Ctrl-C and a progress bar per phase,
/// writes the report's files, prints its summary, and after Ctrl-C ends the
/// command naming @p partial_file, the report that says it is partial.
/// Returns the report.
template <class Run>
auto RunFileReport(Run&& run, const std::string& partial_file) {
  InterruptGuard guard;
  PhaseBars bars;
  const auto report = run(sim::BarReportControl(bars));
  bars.Finish();
  WriteFilesAtomic(report.files);
  std::fputs(report.summary.c_str(), stdout);
  if (report.interrupted) {
    ExitInterrupted("the report holds the trials that finished and says it is partial: " + partial_file);
  }
  return report;
}
/// Runs the regression gate on the experiment folder @p dir against the
/// baseline JSON @p baseline (experiment::CheckFolder; with @p spec, the
/// spec of the run, the baseline must fit it and the certified arcs are
/// re-checked): prints each move and the summary (also DIR/gate.md) on
/// stderr and throws ExitStatus{1} when there is one. Shared by experiment,
/// merge and table, so a merged folder is checked as an unsharded run.
void CheckExperimentFolder(const std::string& dir, const std::string& baseline,
                           const experiment::ExperimentSpec* spec = nullptr);

}  // namespace trigrasp::cli
