#include "trigrasp/support/progress.hpp"

#include <unistd.h>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ostream>
#include <string>
#include <utility>

namespace trigrasp {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free signal number");

extern "C" void OnInterrupt(int signal) {
  g_signal.store(signal);
  g_stop.store(true);
  // A second signal of any of them ends the process.
  for (int s : InterruptGuard::kSignals) std::signal(s, SIG_DFL);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_stop.store(false);
  g_signal.store(0);
  for (size_t i = 0; i < kSignals.size(); ++i) previous_[i] = std::signal(kSignals[i], OnInterrupt);
}

InterruptGuard::~InterruptGuard() {
  for (size_t i = 0; i < kSignals.size(); ++i)
    std::signal(kSignals[i], previous_[i] == SIG_ERR ? SIG_DFL : previous_[i]);
}

const std::atomic<bool>& InterruptGuard::stop() { return g_stop; }

int InterruptGuard::signal() { return g_signal.load(); }

std::string InterruptGuard::SignalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal);
  }
}

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Update(long long done, long long total, double work_done, double work_total) {
  if (!enabled_ || total <= 0 || !(work_total > 0)) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  drawn_ = true;
  constexpr int kWidth = 30;
  const double share = std::clamp(work_done / work_total, 0.0, 1.0);
  const int filled = static_cast<int>(kWidth * share);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = share > 0 ? elapsed * (1.0 - share) / share : 0.0;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(kWidth - filled), '.');
  std::fprintf(stderr, "\r%s [%s] %lld/%lld  %.0fs left ", label_.c_str(), bar.c_str(), done, total, eta);
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
  }
}

void PhaseBars::Phase(const std::string& label) {
  Finish();
  bar_ = std::make_unique<ProgressBar>(label);
}

void PhaseBars::Update(long long done, long long total) {
  if (bar_) bar_->Update(done, total);
}

void PhaseBars::Finish() {
  if (bar_) bar_->Finish();
  bar_.reset();
}

RunControl BarRunControl(ProgressBar& bar) {
  RunControl control;
  control.stop = &InterruptGuard::stop();
  control.progress = [&bar](long long done, long long total) { bar.Update(done, total); };
  return control;
}

std::function<void(const std::string&)> BarLog(ProgressBar& bar, std::ostream& out) {
  return [&bar, &out](const std::string& line) {
    bar.Finish();
    out << line << "\n";
  };
}

StudyControl BarStudyControl(ProgressBar& bar, std::ostream& out) {
  StudyControl control;
  control.stop = &InterruptGuard::stop();
  control.progress = [&bar](long long done, long long total, double work_done, double work_total) {
    bar.Update(done, total, work_done, work_total);
  };
  control.log = BarLog(bar, out);
  return control;
}

}  // namespace trigrasp
