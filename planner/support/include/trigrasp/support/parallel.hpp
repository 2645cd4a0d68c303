#pragma once
/// @file parallel.hpp
/// The one thread pool: runs independent work items on several threads,
/// each call told which worker runs it. Items are claimed in index order;
/// each writes only its own slot (or its worker's scratch, summed in a fixed
/// order afterwards), so results do not depend on the thread count.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace trigrasp {

/// Progress and cancellation shared with the caller.
struct RunControl {
  const std::atomic<bool>* stop = nullptr;                        ///< When set, no new item starts.
  std::function<void(long long done, long long total)> progress;  ///< Called from one thread at a time.
};

/// Progress, log lines and cancellation of a study whose items differ in
/// cost (the scaling and partition-quality studies): the progress follows
/// the work, and each line of log is one finished step to show.
struct StudyControl {
  const std::atomic<bool>* stop = nullptr;  ///< When set, no new item starts.
  /// Items done of total, and the work done of the total (in the study's unit).
  std::function<void(long long done, long long total, double work_done, double work_total)> progress;
  std::function<void(const std::string& line)> log;  ///< One line, no newline.
};

/// Calls @p item(i, worker) for i in [0, count) on min(ResolveThreads(@p
/// threads), count) workers; worker ids run from 0 to that number - 1, worker
/// 0 is the calling thread, and one worker runs one item at a time (so
/// per-worker state such as an engine needs no lock). Returns a flag per
/// index: whether it ran (false only when stopped or after a failure).
/// Rethrows the first exception an item threw, after all workers have
/// joined; no new item starts once one has thrown.
/// @throws InputError when @p threads < 0.
std::vector<char> ParallelFor(long long count, int threads, const std::function<void(long long i, int worker)>& item,
                              const RunControl& control = {});

/// The number of workers @p threads asks for: itself when > 0, every
/// hardware thread when 0 (at least 1).
/// @throws InputError when @p threads < 0.
int ResolveThreads(int threads);

}  // namespace trigrasp
