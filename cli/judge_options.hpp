#pragma once
/// @file judge_options.hpp
/// What `judge` and `cross-engine` read the same way: the judge's counts,
/// seed and threads become one sim::JudgeConfig, and the scenario objects
/// come from one folder listing, each named after its file.

#include "input.hpp"

#include "trigrasp/sim/judge.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace trigrasp::cli {

/// The .csv files directly in @p dir, sorted; none when it is not a folder.
inline std::vector<std::string> CsvFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".csv") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// The object in the CSV @p path (LoadObject), named ObjectFileLabel(@p path).
inline Object LoadNamedObject(const std::string& path) {
  Object o = LoadObject(path);
  o.name = ObjectFileLabel(path);
  return o;
}

/// The judge's settings from the options the two commands share. Throws
/// InputError for a count outside [0, kMaxTriplesPerObject] or threads < 0.
inline sim::JudgeConfig JudgeConfigFrom(unsigned long long seed, int threads, long long triples,
                                        long long threshold_triples, long long vertex_triples) {
  CheckCount("--triples", triples, 0, sim::kMaxTriplesPerObject);
  CheckCount("--threshold-triples", threshold_triples, 0, sim::kMaxTriplesPerObject);
  CheckCount("--vertex-triples", vertex_triples, 0, sim::kMaxTriplesPerObject);
  if (threads < 0) throw InputError("--threads " + std::to_string(threads) + " must be >= 0 (0: all cores)");
  sim::JudgeConfig config;
  config.seed = seed;
  config.threads = threads;
  config.triples_per_object = static_cast<int>(triples);
  config.threshold_triples_per_object = static_cast<int>(threshold_triples);
  config.vertex_triples_per_object = static_cast<int>(vertex_triples);
  return config;
}

}  // namespace trigrasp::cli
