#include "trigrasp/support/parallel.hpp"

#include "trigrasp/support/input_error.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

namespace trigrasp {

int ResolveThreads(int threads) {
  if (threads < 0) throw InputError("threads must be >= 0 (0: all cores), got " + std::to_string(threads));
  if (threads == 0) {
    const unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : static_cast<int>(hw);
  }
  return threads;
}

std::vector<char> ParallelFor(long long count, int threads, const std::function<void(long long, int)>& item,
                              const RunControl& control) {
  std::vector<char> ran(static_cast<size_t>(std::max(0LL, count)), 0);
  const int n = static_cast<int>(std::min<long long>(ResolveThreads(threads), std::max(1LL, count)));
  std::atomic<long long> next{0};
  std::atomic<long long> done{0};
  std::mutex mutex;  // Guards first_error and progress calls.
  std::exception_ptr first_error;
  std::atomic<bool> failed{false};
  auto worker = [&](int w) {
    for (;;) {
      if (failed.load() || (control.stop && control.stop->load())) return;
      const long long i = next.fetch_add(1);
      if (i >= count) return;
      try {
        item(i, w);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
        return;
      }
      ran[static_cast<size_t>(i)] = 1;
      const long long d = done.fetch_add(1) + 1;
      if (control.progress) {
        std::lock_guard<std::mutex> lock(mutex);
        control.progress(d, count);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return ran;
}

}  // namespace trigrasp
