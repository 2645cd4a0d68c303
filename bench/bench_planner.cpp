// Google Benchmark suite of the planner: the exact force-closure test, the
// brute-force force-closure space, T_pn, Algorithm 2 with certification, and
// the whole plan, over object sizes. Run through `bench/run_bench.sh`, which
// writes the JSON (with compiler, flags and CPU in its context) to
// results/bench/.

#include "trigrasp/planner/fc_space.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace trigrasp {
namespace {

constexpr double kMu = 0.3;

std::vector<std::array<int, 3>> RandomTriples(int n, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<std::array<int, 3>> out(static_cast<size_t>(count));
  for (auto& t : out) {
    t = {pick(rng), pick(rng), pick(rng)};
  }
  return out;
}

// ns per triple of the exact test on random sample triples of a 223-point ellipse.
void BM_FcTestRandomTriples(benchmark::State& state) {
  const Object o = MakeEllipse(223, 2, 1);
  const FcEvaluator fc(o, kMu);
  const auto triples = RandomTriples(o.size(), 1 << 14, 1);
  size_t x = 0;
  for (auto _ : state) {
    const auto& t = triples[x];
    benchmark::DoNotOptimize(fc(t[0], t[1], t[2]));
    x = (x + 1) & (triples.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FcTestRandomTriples);

void BM_FcTestReferenceRandomTriples(benchmark::State& state) {
  const Object o = MakeEllipse(223, 2, 1);
  const FcEvaluator fc(o, kMu);
  const auto triples = RandomTriples(o.size(), 1 << 14, 1);
  size_t x = 0;
  for (auto _ : state) {
    const auto& t = triples[x];
    benchmark::DoNotOptimize(fc.Reference(t[0], t[1], t[2]));
    x = (x + 1) & (triples.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FcTestReferenceRandomTriples);

}  // namespace
}  // namespace trigrasp

BENCHMARK_MAIN();
