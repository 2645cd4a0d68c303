// Google Benchmark suite of the planner: the exact force-closure test (ns
// per triple), the brute-force force-closure space, T_pn (indexed and the
// paper's scan), Algorithm 2 with certification (boxes and exhaustive), and
// the whole plan, over object sizes, beside brute force on the same objects.
// `bench/run_bench.sh` runs it and writes the JSON, with the compiler, the
// flags and the CPU in its context, to results/bench/.

#include "trigrasp/planner/fc_space.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/optimal_regions.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/region_oracle.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner/shapes.hpp"

#include "bench_main.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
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
    while (t[1] == t[0]) t[1] = pick(rng);
    while (t[2] == t[0] || t[2] == t[1]) t[2] = pick(rng);
  }
  return out;
}

// The committed 223-point irregular scenario object (scenarios/objects/).
const Object* Scenario223() {
  static const Object* object = []() -> const Object* {
    const std::string path = TRIGRASP_SOURCE_DIR "/scenarios/objects/blob223.csv";
    if (!std::filesystem::exists(path)) return nullptr;
    static const Object o = ReadObjectCsv(path);
    return &o;
  }();
  return object;
}

Object Ellipse(int n) { return MakeEllipse(n, 1, 2); }

// --- The exact force-closure test -----------------------------------------

template <bool kReference>
void FcTestOnRandomTriples(benchmark::State& state, const Object& o) {
  const FcEvaluator fc(o, kMu);
  const auto triples = RandomTriples(o.size(), 1 << 14, 1);
  size_t x = 0;
  for (auto _ : state) {
    const auto& t = triples[x];
    if constexpr (kReference) {
      benchmark::DoNotOptimize(fc.Reference(t[0], t[1], t[2]));
    } else {
      benchmark::DoNotOptimize(fc(t[0], t[1], t[2]));
    }
    x = (x + 1) & (triples.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("items = triples");
}

// The filtered test, random triples of a 223-point ellipse and of the scenario object.
void BM_FcTest_Ellipse223(benchmark::State& state) { FcTestOnRandomTriples<false>(state, MakeEllipse(223, 2, 1)); }
void BM_FcTestReference_Ellipse223(benchmark::State& state) {
  FcTestOnRandomTriples<true>(state, MakeEllipse(223, 2, 1));
}
void BM_FcTest_Blob223(benchmark::State& state) {
  if (Scenario223() == nullptr) return state.SkipWithError("scenarios/objects/blob223.csv missing");
  FcTestOnRandomTriples<false>(state, *Scenario223());
}
void BM_FcTestReference_Blob223(benchmark::State& state) {
  if (Scenario223() == nullptr) return state.SkipWithError("scenarios/objects/blob223.csv missing");
  FcTestOnRandomTriples<true>(state, *Scenario223());
}
BENCHMARK(BM_FcTest_Ellipse223);
BENCHMARK(BM_FcTestReference_Ellipse223);
BENCHMARK(BM_FcTest_Blob223);
BENCHMARK(BM_FcTestReference_Blob223);

// --- Brute force: every triple (ComputeFcSpace, one thread) ----------------

void BM_FcSpace_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ComputeFcSpace(o, kMu, 1).fc_triples);
  const double n = static_cast<double>(state.range(0));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n * (n - 1) * (n - 2) / 6));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_FcSpace_Ellipse)
    ->RangeMultiplier(2)
    ->Range(32, 256)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNCubed);

// --- T_pn ------------------------------------------------------------------

void BM_Partition_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  size_t cells = 0;
  for (auto _ : state) {
    const Partition p = ComputePartition(o, kMu);
    cells = p.cells.size();
    benchmark::DoNotOptimize(cells);
  }
  state.counters["cells"] = static_cast<double>(cells);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Partition_Ellipse)
    ->RangeMultiplier(4)
    ->Range(64, 1 << 18)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNLogN);

void BM_PartitionReference_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ComputePartitionReference(o, kMu).cells.size());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_PartitionReference_Ellipse)
    ->RangeMultiplier(4)
    ->Range(64, 4096)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNSquared);

// --- Algorithm 2 with certification ----------------------------------------

// FindIndependentRegions on a precomputed partition (growth + box certification).
void BM_Regions_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  const Partition p = ComputePartition(o, kMu);
  for (auto _ : state) benchmark::DoNotOptimize(FindIndependentRegions(o, kMu, p).size());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Regions_Ellipse)->RangeMultiplier(2)->Range(40, 640)->Unit(benchmark::kMillisecond)->Complexity();

// Certifying the planned grasps: boxes (arg 1 = 0) or exhaustive (arg 1 = 1).
void BM_Certify_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  const bool exhaustive = state.range(1) != 0;
  const auto grasps = FindIndependentRegions(o, kMu, ComputePartition(o, kMu));
  long long triples = 0, exact = 0;
  for (auto _ : state) {
    triples = exact = 0;
    for (IndependentRegions g : grasps) {
      benchmark::DoNotOptimize(exhaustive ? CertifyGrasp(o, kMu, g) : CertifyGraspByBoxes(o, kMu, g));
      triples += g.checked_triples;
      exact += g.exact_tests;
    }
  }
  state.counters["triples"] = static_cast<double>(triples);
  state.counters["exact_tests"] = static_cast<double>(exact);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Certify_Ellipse)->ArgsProduct({benchmark::CreateRange(40, 640, 2), {0, 1}})->Unit(benchmark::kMillisecond);

// --- The whole plan (T_pn + Algorithm 2 + certification) beside brute force --

void PlanObject(benchmark::State& state, const Object& o) {
  for (auto _ : state) {
    const Partition p = ComputePartition(o, kMu);
    benchmark::DoNotOptimize(FindIndependentRegions(o, kMu, p).size());
  }
}
void FcSpaceObject(benchmark::State& state, const Object& o) {
  for (auto _ : state) benchmark::DoNotOptimize(ComputeFcSpace(o, kMu, 1).fc_triples);
}

void BM_Plan_Ellipse40(benchmark::State& state) { PlanObject(state, MakeEllipse(40, 1, 3)); }
void BM_FcSpace_Ellipse40(benchmark::State& state) { FcSpaceObject(state, MakeEllipse(40, 1, 3)); }
void BM_Plan_Blob223(benchmark::State& state) {
  if (Scenario223() == nullptr) return state.SkipWithError("scenarios/objects/blob223.csv missing");
  PlanObject(state, *Scenario223());
}
void BM_FcSpace_Blob223(benchmark::State& state) {
  if (Scenario223() == nullptr) return state.SkipWithError("scenarios/objects/blob223.csv missing");
  FcSpaceObject(state, *Scenario223());
}
void BM_Plan_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  PlanObject(state, o);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Plan_Ellipse40)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FcSpace_Ellipse40)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Plan_Blob223)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FcSpace_Blob223)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Plan_Ellipse)->RangeMultiplier(2)->Range(40, 1280)->Unit(benchmark::kMillisecond)->Complexity();

// --- The optimal planner (the default) beside the brute-force optimum ------

// What `plan` runs by default: 3 grasps, regions and certified arcs; arg 1 =
// 0 leaves the arcs out (FindOptimalRegions alone, so above 512 points also
// without the coarse plan's seeds: a smaller grasp, a wider gap).
void BM_Optimal_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  const bool arcs = state.range(1) != 0;
  int min_region = 0, bound = 0;
  for (auto _ : state) {
    if (arcs) {
      const Plan plan = MakeRegionPlanner("optimal")->Run(o, kMu, PlannerOptions{});
      min_region = plan.grasps.empty() ? 0 : plan.grasps[0].min_region;
      bound = plan.upper_bound;
    } else {
      const OptimalRegions r = FindOptimalRegions(GraspPredicate(o, kMu));
      min_region = r.grasps.empty() ? 0 : r.grasps[0].min_region;
      bound = r.upper_bound;
    }
  }
  state.counters["min_region"] = min_region;
  state.counters["gap"] = bound - min_region;
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Optimal_Ellipse)
    ->ArgsProduct({{40, 100, 223, 400, 1000, 4000, 10000}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// The oracle: every triple by the exact test, then every box by prefix sums.
void BM_BruteForceOptimum_Ellipse(benchmark::State& state) {
  const Object o = Ellipse(static_cast<int>(state.range(0)));
  const GraspPredicate pred(o, kMu);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        BruteForceOptimalRegions(o.size(), [&](int i, int j, int k) { return pred(i, j, k); }).min_region);
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_BruteForceOptimum_Ellipse)
    ->Arg(40)
    ->Arg(100)
    ->Arg(223)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNCubed);

}  // namespace
}  // namespace trigrasp

int main(int argc, char** argv) { return trigrasp::bench::RunBenchmarks(argc, argv, {{"mu", "0.3"}}); }
