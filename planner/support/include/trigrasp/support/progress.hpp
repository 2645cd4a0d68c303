#pragma once
/// @file progress.hpp
/// Manners of long runs (the commands' studies, experiments and reports): a
/// progress bar on stderr (only when it is a terminal) and a Ctrl-C that
/// stops cleanly so the finished work can still be written. The controls
/// the runners take (RunControl, StudyControl in parallel.hpp) are made here
/// from a bar.

#include "trigrasp/support/parallel.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

namespace trigrasp {

/// While alive, SIGINT (Ctrl-C), SIGTERM (kill, timeout, a cancelled or
/// timed-out Slurm job) and SIGHUP (the terminal closed) set stop() instead
/// of killing the process, and signal() says which came; a second one of
/// them kills it as usual. Restores the previous handlers on destruction.
class InterruptGuard {
 public:
  /// The signals that stop a long run cleanly.
  static constexpr std::array<int, 3> kSignals{SIGINT, SIGTERM, SIGHUP};
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /// The flag the signal handler sets.
  static const std::atomic<bool>& stop();
  /// Whether one of kSignals arrived.
  static bool interrupted() { return stop().load(); }
  /// The signal that arrived first (0: none), e.g. SIGTERM.
  static int signal();
  /// "SIGINT", "SIGTERM", "SIGHUP" ("signal N" for another).
  static std::string SignalName(int signal);

 private:
  std::array<void (*)(int), kSignals.size()> previous_{};
};

/// A one-line progress bar with the time left, redrawn at most ten times a
/// second; silent when stderr is not a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  /// @p done of @p total items of about equal cost.
  void Update(long long done, long long total) {
    Update(done, total, static_cast<double>(done), static_cast<double>(total));
  }
  /// The same for items of unequal cost: the bar and the time left follow
  /// the share of the work done, @p work_done of @p work_total.
  void Update(long long done, long long total, double work_done, double work_total);
  /// Clears the line.
  void Finish();

 private:
  std::string label_;
  bool enabled_ = false;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

/// One progress bar per phase of a run made of phases (the physics
/// reports: the judge's checks, each engine's validate run), labelled with
/// the phase.
class PhaseBars {
 public:
  /// A phase starts: the previous bar is cleared and one labelled @p label begins.
  void Phase(const std::string& label);
  /// @p done of @p total items of the current phase (nothing before the first phase).
  void Update(long long done, long long total);
  /// Clears the current bar.
  void Finish();

 private:
  std::unique_ptr<ProgressBar> bar_;
};

/// The controls of a long run, for the life of an InterruptGuard and of
/// @p bar: Ctrl-C stops it, @p bar follows its progress, and (BarLog,
/// BarStudyControl) each log line is printed on @p out after the bar is
/// cleared.
RunControl BarRunControl(ProgressBar& bar);
std::function<void(const std::string&)> BarLog(ProgressBar& bar, std::ostream& out);
StudyControl BarStudyControl(ProgressBar& bar, std::ostream& out);

}  // namespace trigrasp
