// Throughput of the Box2D trial protocol: one-second trials (0.5 s settle +
// 0.5 s hold against a disturbance, 240 Hz, world creation included) per
// second of one core, on ellipse40 and on the judge's irregular outlines; a
// whole grasp trial (27 runs of 1.5 s); and the preload search alone.
// Issue 3 aims at >= 1000 one-second trials per second per core. Write JSON
// with `bench_sim --benchmark_out=FILE` (compiler, flags, CPU in its context).

#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/preload.hpp"
#include "trigrasp/sim/protocol.hpp"

#include <benchmark/benchmark.h>

#include <array>

namespace trigrasp::sim {
namespace {

// 0: ellipse40, 1: star5 (120 samples, concave), 2: bean (96, concave).
SimObject BenchObject(int which) {
  return PrepareObject(which == 0 ? MakeEllipse(40, 1.0, 3.0) : BuiltinJudgeObjects()[static_cast<size_t>(which)]);
}

// A force-closure grasp of each object found by the planner's ranking is not
// needed here: any held grasp keeps every run to its full length.
std::array<double, 3> HeldContacts(const SimObject& o) {
  const double n = o.object.size();
  return {1.5, 1.5 + n / 3.0, 1.5 + 2.0 * n / 3.0};
}

void BM_OneSecondTrial(benchmark::State& state) {
  const auto engine = MakeEngine("box2d");
  const SimObject o = BenchObject(static_cast<int>(state.range(0)));
  ProtocolParams p;
  p.settle_time = 0.5;
  p.hold_time = 0.5;
  p.stop_early = false;
  const GraspSetup g = PrepareGrasp(o, HeldContacts(o), 0.8, p, engine->Info().polygon_skin);
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 1.0, 1.0).normalized();
  for (auto _ : state) benchmark::DoNotOptimize(RunDisturbance(*engine, o, g, d, p.magnitude, p).held);
  state.SetLabel(o.object.name + ", " + std::to_string(o.pieces.size()) + " pieces");
  state.counters["trials_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OneSecondTrial)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_GraspTrial(benchmark::State& state) {
  const auto engine = MakeEngine("box2d");
  const SimObject o = BenchObject(static_cast<int>(state.range(0)));
  const ProtocolParams p;
  const GraspSetup g = PrepareGrasp(o, HeldContacts(o), 0.8, p, engine->Info().polygon_skin);
  for (auto _ : state) benchmark::DoNotOptimize(RunTrial(*engine, o, g, p).held);
  state.SetLabel(o.object.name + ", 26 directions + undisturbed, 1.5 s each");
  state.counters["grasps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GraspTrial)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_Preload(benchmark::State& state) {
  const SimObject o = BenchObject(0);
  const ProtocolParams p;
  const GraspSetup g = PrepareGrasp(o, HeldContacts(o), 0.8, p, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(ComputePreload(g.contacts, 0.8, 1.0).min_margin);
}
BENCHMARK(BM_Preload)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace trigrasp::sim

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::AddCustomContext("trigrasp_flags", TRIGRASP_BENCH_FLAGS);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
