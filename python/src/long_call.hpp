#pragma once
/// @file long_call.hpp
/// How the module runs a library call that takes long: on a thread of its
/// own with the GIL released, while the calling thread waits and, every
/// 50 ms, takes the GIL to hand the progress to the Python callback and to
/// look for a signal (PyErr_CheckSignals: Ctrl-C raises KeyboardInterrupt in
/// the main thread). A pending Python exception (KeyboardInterrupt, or one
/// the callback raised) sets the stop flag the library's runs watch (no new
/// trial starts; what finished is kept, as the CLI's Ctrl-C does), waits for
/// the call to return and is raised.

#include "trigrasp/sim_report/physics_report.hpp"

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

namespace trigrasp::python {

/// The progress of a long call, written by the library's threads and read
/// by the calling one.
class CallState {
 public:
  /// The control the library call is given: its stop flag, phase and progress.
  sim::ReportControl Control() {
    sim::ReportControl control;
    control.stop = &stop_;
    control.phase = [this](const std::string& phase) {
      const std::lock_guard<std::mutex> lock(mutex_);
      phase_ = phase;
      done_ = 0;
      total_ = 0;
      fresh_ = true;
    };
    control.progress = [this](long long done, long long total) {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_ = done;
      total_ = total;
      fresh_ = true;
    };
    return control;
  }
  /// Sets the phase shown before the call announces one (calls without phases).
  void SetPhase(std::string phase) {
    const std::lock_guard<std::mutex> lock(mutex_);
    phase_ = std::move(phase);
    fresh_ = true;
  }
  /// Asks the call to stop.
  void Stop() { stop_ = true; }
  /// Marks the call finished and wakes the waiting thread.
  void Finish() {
    const std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
    wake_.notify_all();
  }
  /// Waits up to @p timeout for the call to finish; whether it has.
  bool WaitFinished(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, timeout, [this] { return finished_; });
    return finished_;
  }
  /// Calls @p callback(phase, done, total) when the progress changed since the
  /// last call (with the GIL held).
  void Deliver(const pybind11::object& callback) {
    std::string phase;
    long long done = 0, total = 0;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!fresh_) return;
      fresh_ = false;
      phase = phase_;
      done = done_;
      total = total_;
    }
    if (!callback.is_none()) callback(phase, done, total);
  }

 private:
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool finished_ = false;
  bool fresh_ = false;
  std::string phase_;
  long long done_ = 0;
  long long total_ = 0;
};

/// Runs @p body(control) as the file comment says, @p progress (None or a
/// callable (phase, done, total)) told of its progress under the phase name
/// @p phase until the call announces its own. Returns what @p body returned;
/// rethrows what it threw, or the pending Python exception (which wins: a
/// KeyboardInterrupt is raised even though the library returned normally
/// with a partial result).
template <class Body>
auto RunLongCall(const pybind11::object& progress, const std::string& phase, Body&& body)
    -> decltype(body(std::declval<const sim::ReportControl&>())) {
  using Result = decltype(body(std::declval<const sim::ReportControl&>()));
  CallState state;
  state.SetPhase(phase);
  const sim::ReportControl control = state.Control();
  std::optional<Result> result;
  std::exception_ptr error;    // What the library call threw.
  std::exception_ptr pending;  // A Python exception (or a callback's failure) while waiting.
  std::thread worker;
  {
    pybind11::gil_scoped_release release;
    worker = std::thread([&] {
      try {
        result.emplace(body(control));
      } catch (...) {
        error = std::current_exception();
      }
      state.Finish();
    });
  }
  const auto deliver = [&] {
    try {
      state.Deliver(progress);
      if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
    } catch (...) {
      pending = std::current_exception();
      state.Stop();
    }
  };
  for (bool finished = false; !finished;) {
    {
      pybind11::gil_scoped_release release;
      finished = state.WaitFinished(std::chrono::milliseconds(50));
    }
    if (!pending) deliver();
  }
  {
    pybind11::gil_scoped_release release;
    worker.join();
  }
  if (pending) std::rethrow_exception(pending);
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace trigrasp::python
