#pragma once
/// @file parallel.hpp
/// Runs independent trials on several threads. Trials are claimed in index
/// order; each writes only its own slot, so results do not depend on the
/// thread count.

#include <atomic>
#include <functional>
#include <vector>

namespace trigrasp::sim {

/// Progress and cancellation shared with the caller.
struct RunControl {
  const std::atomic<bool>* stop = nullptr;          ///< When set, no new trial starts.
  std::function<void(long long done, long long total)> progress;  ///< Called from one thread at a time.
};

/// Calls @p trial(i) for i in [0, count) on @p threads threads (0: all
/// hardware threads). Returns a flag per index: whether it ran (false only
/// when stopped). Rethrows the first exception a trial threw, after all
/// threads have joined.
std::vector<char> ParallelFor(long long count, int threads, const std::function<void(long long)>& trial,
                              const RunControl& control = {});

/// The thread count ParallelFor uses for @p threads (0 means all cores).
int ResolveThreads(int threads);

}  // namespace trigrasp::sim
