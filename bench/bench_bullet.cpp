// Throughput of the engines under the trial protocol: one-second trials
// (0.5 s settle + 0.5 s hold against a disturbance, 240 Hz, world creation
// included) per second of one core, for every compiled engine, on discs of
// growing side count and on the judge's concave outlines. Bullet is the
// subject (the aim: >= 300 trials/s/core); Box2D runs beside it under
// the same protocol for comparison. Write the JSON with
//   bench_bullet --benchmark_out=results/cross_engine/bench_bullet.json
// (compiler, flags and CPU go in its context).

#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include "bench_main.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <string>

namespace trigrasp::sim {
namespace {

ProtocolParams OneSecond() {
  ProtocolParams p;
  p.settle_time = 0.5;
  p.hold_time = 0.5;
  p.stop_early = false;  // every trial simulates the full second
  return p;
}

// Fingers at 120 degrees on a disc: a grasp that holds, so no run ends early.
void RunDisc(benchmark::State& state, const std::string& engine_name) {
  const int sides = static_cast<int>(state.range(0));
  const auto engine = MakeEngine(engine_name);
  const SimObject disc = PrepareObject(MakeDisc(sides, 1.0));
  const ProtocolParams params = OneSecond();
  const double third = sides / 3.0;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + third, 1.5 + 2 * third}, 0.5, params, engine->Info().polygon_skin);
  const Eigen::Vector3d direction(0.6, 0.0, 0.8);
  long long steps = 0;
  for (auto _ : state) {
    const RunOutcome o = RunDisturbance(*engine, disc, g, direction, params.magnitude, params);
    steps += o.steps;
    benchmark::DoNotOptimize(o.held);
  }
  state.SetItemsProcessed(state.iterations());  // items = one-second trials
  state.counters["us_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["pieces"] = static_cast<double>(disc.pieces.size());
  state.SetComplexityN(sides);
}

// Random triples on the judge's concave outlines (held or not, always the
// full second): the mix a judge or validate run sees.
void RunConcave(benchmark::State& state, const std::string& engine_name) {
  const auto engine = MakeEngine(engine_name);
  const ProtocolParams params = OneSecond();
  const auto objects = BuiltinJudgeObjects();
  const SimObject object = PrepareObject(objects[static_cast<size_t>(state.range(0))]);
  const auto triples = SampleTriples(object, 16, 7, params, engine->Info().polygon_skin);
  std::vector<GraspSetup> grasps;
  grasps.reserve(triples.size());
  for (const auto& s : triples) grasps.push_back(PrepareGrasp(object, s, 0.5, params, engine->Info().polygon_skin));
  const Eigen::Vector3d direction(0.0, 0.6, 0.8);
  size_t k = 0;
  for (auto _ : state) {
    const RunOutcome o = RunDisturbance(*engine, object, grasps[k], direction, params.magnitude, params);
    benchmark::DoNotOptimize(o.held);
    k = (k + 1) % grasps.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(object.object.name + ", " + std::to_string(object.pieces.size()) + " pieces");
}

void RegisterAll() {
  for (const std::string& name : AvailableEngines()) {
    benchmark::RegisterBenchmark(("BM_DiscTrial/" + name).c_str(), RunDisc, name)
        ->RangeMultiplier(4)
        ->Range(16, 256)
        ->Unit(benchmark::kMillisecond)
        ->Complexity();
    benchmark::RegisterBenchmark(("BM_ConcaveTrial/" + name).c_str(), RunConcave, name)
        ->DenseRange(0, static_cast<int>(BuiltinJudgeObjects().size()) - 1)
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace
}  // namespace trigrasp::sim

int main(int argc, char** argv) {
  trigrasp::sim::RegisterAll();
  return trigrasp::bench::RunBenchmarks(
      argc, argv, {{"engines", trigrasp::sim::EngineListText(trigrasp::sim::AvailableEngines())}});
}
