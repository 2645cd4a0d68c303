// The scaling study (scaling_study.hpp) as a Google Benchmark fixture: each
// stage of `trigrasp scaling` (read, tpn, read+tpn, paper, optimal, plan,
// brute) on the study's ellipse and irregular object against N, with the
// complexity fitted by ->Complexity(). The stages are the library's
// RunScalingStage, the very functions `trigrasp scaling` times, so the two
// measure the same work; `trigrasp scaling` adds its own log-log fit, the
// planner budget and the scaling.md/.csv/.json/.svg rendering.
// Run: BENCH=bench_scaling bench/run_bench.sh

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner_report/scaling_study.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include "bench_main.hpp"

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>
#include <string>

namespace trigrasp {
namespace {

constexpr double kMu = 0.3;

// One object of the study at N = range(0), written as CSV for the stages
// that read it.
class ScalingFixture : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State& state) override {
    object_ = MakeScalingObject(name_, static_cast<int>(state.range(0)));
    csv_ = (std::filesystem::temp_directory_path() / ("trigrasp-bench-scaling-" + std::to_string(::getpid()) + ".csv"))
               .string();
    WriteFileAtomic(csv_, FormatObjectCsv(object_));
  }
  void TearDown(const benchmark::State&) override {
    std::error_code ec;
    std::filesystem::remove(csv_, ec);
  }

 protected:
  explicit ScalingFixture(std::string name) : name_(std::move(name)) {}
  void Time(benchmark::State& state, const std::string& stage) {
    std::string note;
    for (auto _ : state) {
      note = RunScalingStage(stage, object_, csv_, kMu);
      benchmark::DoNotOptimize(note);
    }
    state.SetLabel(note);
    state.SetComplexityN(state.range(0));
  }

 private:
  std::string name_;
  Object object_;
  std::string csv_;
};

class Ellipse : public ScalingFixture {
 public:
  Ellipse() : ScalingFixture("ellipse") {}
};
class Irregular : public ScalingFixture {
 public:
  Irregular() : ScalingFixture("irregular") {}
};

// How a stage is timed, as the study does (StageSeconds): by the CPU of the
// calling thread, or by the wall clock for a stage on every core.
void CpuClock(benchmark::internal::Benchmark*) {}
void WallClock(benchmark::internal::Benchmark* b) { b->UseRealTime(); }
auto ClockOf(const std::string& stage) { return StageUsesEveryCore(stage) ? WallClock : CpuClock; }

// A stage on both objects over [40, max_n], sizes multiplied by mult.
#define TRIGRASP_SCALING_STAGE(Name, stage, mult, max_n)                                \
  BENCHMARK_DEFINE_F(Ellipse, Name)(benchmark::State & state) { Time(state, stage); }   \
  BENCHMARK_DEFINE_F(Irregular, Name)(benchmark::State & state) { Time(state, stage); } \
  BENCHMARK_REGISTER_F(Ellipse, Name)                                                   \
      ->RangeMultiplier(mult)                                                           \
      ->Range(40, max_n)                                                                \
      ->Unit(benchmark::kMillisecond)                                                   \
      ->Apply(ClockOf(stage))                                                           \
      ->Complexity();                                                                   \
  BENCHMARK_REGISTER_F(Irregular, Name)                                                 \
      ->RangeMultiplier(mult)                                                           \
      ->Range(40, max_n)                                                                \
      ->Unit(benchmark::kMillisecond)                                                   \
      ->Apply(ClockOf(stage))                                                           \
      ->Complexity()

TRIGRASP_SCALING_STAGE(Read, "read", 4, 1 << 18);
TRIGRASP_SCALING_STAGE(Tpn, "tpn", 4, 1 << 18);
TRIGRASP_SCALING_STAGE(ReadTpn, "read+tpn", 4, 1 << 18);
TRIGRASP_SCALING_STAGE(Paper, "paper", 2, 640);
TRIGRASP_SCALING_STAGE(Optimal, "optimal", 2, 1280);
TRIGRASP_SCALING_STAGE(Plan, "plan", 2, 1280);
TRIGRASP_SCALING_STAGE(Brute, "brute", 2, 320);

}  // namespace
}  // namespace trigrasp

int main(int argc, char** argv) { return trigrasp::bench::RunBenchmarks(argc, argv, {{"mu", "0.3"}}); }
