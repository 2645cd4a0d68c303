#pragma once
/// @file report_output.hpp
/// What the physics commands (simulate, validate, judge, cross-engine) do
/// around their one report call: make the engines of an --engine list and
/// show the report's phases as progress bars (the files it returns are
/// written with WriteFilesAtomic).

#include "progress.hpp"

#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/report.hpp"

#include <atomic>
#include <memory>
#include <string>
#include <vector>

namespace trigrasp::cli {

/// The engines of a list (sim::ParseEngineList), made once.
class EngineSet {
 public:
  explicit EngineSet(const std::vector<std::string>& names) {
    for (const auto& name : names) {
      engines_.push_back(sim::MakeEngine(name));
      pointers_.push_back(engines_.back().get());
    }
  }
  /// In the list's order; valid while this set lives.
  const std::vector<const sim::Engine*>& Pointers() const { return pointers_; }

 private:
  std::vector<std::unique_ptr<sim::Engine>> engines_;
  std::vector<const sim::Engine*> pointers_;
};

/// One progress bar per phase of a report run, labelled with the phase.
class PhaseBars {
 public:
  /// The control a report run takes: its phases and progress drawn here,
  /// @p stop its cancellation flag.
  sim::ReportControl Control(const std::atomic<bool>* stop) {
    sim::ReportControl c;
    c.stop = stop;
    c.phase = [this](const std::string& label) {
      Finish();
      bar_ = std::make_unique<ProgressBar>(label);
    };
    c.progress = [this](long long done, long long total) {
      if (bar_) bar_->Update(done, total);
    };
    return c;
  }
  /// Clears the current bar.
  void Finish() {
    if (bar_) bar_->Finish();
    bar_.reset();
  }

 private:
  std::unique_ptr<ProgressBar> bar_;
};

}  // namespace trigrasp::cli
