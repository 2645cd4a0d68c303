#pragma once
// The main() of every benchmark binary: the compiler and the build flags
// beside the numbers (in Google Benchmark's context), the binary's own
// context entries, then the benchmarks its command line selects.

#include <benchmark/benchmark.h>

#include <string>
#include <utility>
#include <vector>

#ifndef TRIGRASP_BENCH_FLAGS
#define TRIGRASP_BENCH_FLAGS "unknown"
#endif

namespace trigrasp::bench {

inline int RunBenchmarks(int argc, char** argv, const std::vector<std::pair<std::string, std::string>>& context = {}) {
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("flags", TRIGRASP_BENCH_FLAGS);
  for (const auto& [key, value] : context) benchmark::AddCustomContext(key, value);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace trigrasp::bench
