#include "trigrasp/planner/fc_space.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/support/parallel.hpp"

#include <algorithm>
#include <chrono>

namespace trigrasp {

FcSpace ComputeFcSpace(const Object& object, double mu, int threads) {
  if (threads < 1) throw InputError("threads must be >= 1, got " + std::to_string(threads));
  const auto start = std::chrono::steady_clock::now();
  const FcEvaluator fc(object, mu);
  const int n = object.size();
  FcSpace space;
  space.n = n;
  space.mu = mu;
  const size_t nn = static_cast<size_t>(n) * static_cast<size_t>(n);
  // Each worker keeps its own counts over the rows it claims; integer sums
  // make the result independent of the thread count.
  const int workers = std::min(threads, std::max(1, n));
  std::vector<std::vector<std::int32_t>> counts(static_cast<size_t>(workers), std::vector<std::int32_t>(nn, 0));
  std::vector<std::int64_t> fc_total(static_cast<size_t>(workers), 0);
  ParallelFor(n, workers, [&](long long row, int worker) {
    auto& c = counts[static_cast<size_t>(worker)];
    const int i = static_cast<int>(row);
    std::int64_t total = 0;
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        if (!fc(i, j, k)) continue;
        ++total;
        ++c[static_cast<size_t>(i) * n + j];
        ++c[static_cast<size_t>(i) * n + k];
        ++c[static_cast<size_t>(j) * n + k];
      }
    }
    fc_total[static_cast<size_t>(worker)] += total;
  });
  space.pair_thirds.assign(nn, 0);
  for (int t = 0; t < workers; ++t) {
    space.fc_triples += fc_total[static_cast<size_t>(t)];
    for (size_t x = 0; x < nn; ++x) space.pair_thirds[x] += counts[static_cast<size_t>(t)][x];
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const auto v = space.pair_thirds[static_cast<size_t>(i) * n + j];
      space.pair_thirds[static_cast<size_t>(j) * n + i] = v;
      ++space.pairs;
      if (v > 0) ++space.pairs_admitting;
    }
  }
  const std::int64_t n64 = n;
  space.triples = n64 * (n64 - 1) * (n64 - 2) / 6;
  space.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return space;
}

}  // namespace trigrasp
