// Throughput of the trial protocol in every compiled engine, on ellipse40 and
// on the judge's irregular outlines (star5, 120 samples, and bean, 96, both
// concave), with a grasp that holds so no run ends early:
//  - BM_OneSecondTrial: one run from a fresh world, 0.5 s squeeze + 0.5 s
//    hold against a disturbance at 240 Hz, world creation included, per
//    second of one core (the target: >= 1000 Box2D, >= 300 Bullet, >= 500
//    MuJoCo and at least Bullet's);
//  - BM_GraspTrial: a whole grasp trial as judge, validate and experiment run
//    it (the squeeze once, then the undisturbed run and 26 directions, each a
//    1 s hold from the squeezed state); trial_s_per_s counts each run as the
//    1.5 s of motion its verdict covers (squeeze + hold);
//  - BM_CreateWorld: building one world of the scene;
//  - BM_Preload: the preload search alone.
// Write JSON with `bench_sim --benchmark_out=FILE --benchmark_out_format=json`
// (compiler, flags and CPU in its context).

#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/preload.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include "bench_main.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <string>

namespace trigrasp::sim {
namespace {

// 0: ellipse40, 1: star5 (33 pieces), 2: bean (25 pieces).
SimObject BenchObject(int which) {
  return PrepareObject(which == 0 ? MakeEllipse(40, 1.0, 3.0) : BuiltinJudgeObjects()[static_cast<size_t>(which)]);
}

// Contacts a third of the samples apart: a grasp of each object that holds
// in every direction, so every run lasts its full length.
std::array<double, 3> HeldContacts(const SimObject& o) {
  const double n = o.object.size();
  return {1.5, 1.5 + n / 3.0, 1.5 + 2.0 * n / 3.0};
}

void OneSecondTrial(benchmark::State& state, const std::string& engine_name) {
  const auto engine = MakeEngine(engine_name);
  const SimObject o = BenchObject(static_cast<int>(state.range(0)));
  ProtocolParams p;
  p.settle_time = 0.5;
  p.hold_time = 0.5;
  p.stop_early = false;
  const GraspSetup g = PrepareGrasp(o, HeldContacts(o), 0.8, p, engine->Info().polygon_skin);
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 1.0, 1.0).normalized();
  for (auto _ : state) benchmark::DoNotOptimize(RunDisturbance(*engine, o, g, d, p.magnitude, p).held);
  state.SetLabel(o.object.name + ", " + std::to_string(o.pieces.size()) + " pieces");
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void GraspTrial(benchmark::State& state, const std::string& engine_name) {
  const auto engine = MakeEngine(engine_name);
  const SimObject o = BenchObject(static_cast<int>(state.range(0)));
  const ProtocolParams p;
  const GraspSetup g = PrepareGrasp(o, HeldContacts(o), 0.8, p, engine->Info().polygon_skin);
  long long runs = 0;
  for (auto _ : state) {
    const TrialResult r = RunTrial(*engine, o, g, p);
    runs += static_cast<long long>(r.runs.size());
    benchmark::DoNotOptimize(r.held);
  }
  state.SetLabel(o.object.name + ", 26 directions + undisturbed");
  state.counters["grasps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["trial_s_per_s"] =
      benchmark::Counter(static_cast<double>(runs) * (p.settle_time + p.hold_time), benchmark::Counter::kIsRate);
}

void CreateWorld(benchmark::State& state, const std::string& engine_name) {
  const auto engine = MakeEngine(engine_name);
  const SimObject o = BenchObject(static_cast<int>(state.range(0)));
  const GraspSetup g = PrepareGrasp(o, HeldContacts(o), 0.8, ProtocolParams{}, engine->Info().polygon_skin);
  for (auto _ : state) benchmark::DoNotOptimize(engine->CreateWorld(g.scene));
  state.SetLabel(o.object.name + ", " + std::to_string(o.pieces.size()) + " pieces");
}

void BM_Preload(benchmark::State& state) {
  const SimObject o = BenchObject(0);
  const ProtocolParams p;
  const GraspSetup g = PrepareGrasp(o, HeldContacts(o), 0.8, p, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(ComputePreload(g.contacts, 0.8, 1.0).min_margin);
}
BENCHMARK(BM_Preload)->Unit(benchmark::kMicrosecond);

void RegisterAll() {
  for (const std::string& name : AvailableEngines()) {
    benchmark::RegisterBenchmark(("BM_OneSecondTrial/" + name).c_str(), OneSecondTrial, name)
        ->DenseRange(0, 2)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_GraspTrial/" + name).c_str(), GraspTrial, name)
        ->DenseRange(0, 2)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_CreateWorld/" + name).c_str(), CreateWorld, name)
        ->DenseRange(0, 2)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace
}  // namespace trigrasp::sim

int main(int argc, char** argv) {
  trigrasp::sim::RegisterAll();
  return trigrasp::bench::RunBenchmarks(argc, argv);
}
