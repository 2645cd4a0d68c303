#pragma once
/// @file scaling_study.hpp
/// The scaling study: reading an object file, T_pn, the paper's plan, the
/// optimal plan on one thread and as `plan` runs it by default (every
/// core), and the brute-force optimum,
/// timed against N on an ellipse and on an irregular concave object, with the
/// exponent of each stage fitted on log-log and rendered as
/// scaling.md/.csv/.json/.svg. `trigrasp scaling` runs RunScalingStudy;
/// bench/bench_scaling.cpp times the same stages (RunScalingStage) as a
/// Google Benchmark fixture with ->Complexity().

#include "trigrasp/planner/object.hpp"
#include "trigrasp/support/parallel.hpp"

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp {

/// The objects of the study, in order: "ellipse", "irregular".
const std::vector<std::string>& ScalingObjects();
/// The stages, in order: "read", "tpn", "read+tpn", "paper", "optimal",
/// "plan", "brute". "plan" is "optimal" on every core (threads = 0), timed by
/// the wall clock; the others run on the calling thread, timed by its CPU.
const std::vector<std::string>& ScalingStages();
/// The sizes 40, 100, 223, 400, 1000, ..., 10^6 up to @p max_n.
std::vector<int> ScalingSizes(int max_n);

/// The object @p name of the study at @p n samples: MakeEllipse(n, 1, 2)
/// (exact normals) or MakeIrregular(n). Throws InputError for another name.
Object MakeScalingObject(const std::string& name, int n);

/// Runs @p stage once on @p object (whose CSV, FormatObjectCsv, is at
/// @p csv_path for the stages that read it) at @p mu and returns a note of
/// what it found (e.g. "12 runs, 78 cells"). Throws InputError for an
/// unknown stage.
std::string RunScalingStage(const std::string& stage, const Object& object, const std::string& csv_path, double mu);

/// One timed stage at one size: the fastest of the repeats.
struct ScalingTiming {
  std::string object;
  std::string stage;
  int n = 0;
  double cpu_s = 0.0;   ///< CPU time of the calling thread ("plan": of every thread).
  double wall_s = 0.0;  ///< Wall time of the same run.
  int repeats = 0;
  std::string note;  ///< RunScalingStage's note.
};

/// Whether @p stage runs on every core ("plan"), and so is timed by the
/// wall clock; every other stage runs on the calling thread.
bool StageUsesEveryCore(const std::string& stage);

/// The time the study reports, fits and plots for @p t: wall_s for a stage
/// on every core (StageUsesEveryCore), cpu_s for every other stage.
double StageSeconds(const ScalingTiming& t);

/// Least-squares slope of log t against log N over the points of one
/// (object, stage) above 50 us (below that the timer and the cache
/// dominate); exponent NaN with fewer than two points.
struct ScalingFit {
  double exponent = std::numeric_limits<double>::quiet_NaN();
  int points = 0;
  int n_min = 0, n_max = 0;
};
ScalingFit FitScalingExponent(const std::vector<ScalingTiming>& all, const std::string& object,
                              const std::string& stage);

/// What the study measures.
struct ScalingOptions {
  double mu = 0.3;
  int max_n = 1'000'000;        ///< Largest N, >= 40.
  int brute_max_n = 400;        ///< Largest N for the brute-force optimum.
  double plan_budget_s = 20.0;  ///< paper/optimal stop at the first N predicted beyond this (s).
  double min_time_s = 0.2;      ///< Repeat a measurement until this much CPU time is spent.
  std::string scratch_csv;      ///< Where the object CSV of the read stages goes (removed after).
};

/// The timings of a study; interrupted when some sizes were not measured.
struct ScalingResult {
  std::vector<ScalingTiming> timings;
  long long sizes_done = 0;
  long long sizes_total = 0;
  bool interrupted() const { return sizes_done < sizes_total; }
};

/// Runs the study: control.log gets "scaling: ellipse N = 40" per size and
/// a line when a planner stops; progress is by size, weighted by N. Throws InputError for mu not finite and > 0 or
/// max_n < 40.
ScalingResult RunScalingStudy(const ScalingOptions& options, const StudyControl& control = {});

/// The four files of a study, as written to the output folder.
struct ScalingFiles {
  std::string md, csv, json, svg;
  /// The four files in the folder @p dir, as WriteFilesAtomic takes them:
  /// scaling.csv, scaling.json, scaling.md and scaling.svg.
  std::vector<std::pair<std::string, std::string>> InFolder(const std::string& dir) const;
};
/// Renders @p result; @p out_dir is named in the regenerate line.
ScalingFiles RenderScalingStudy(const ScalingResult& result, const ScalingOptions& options, const std::string& out_dir);

/// What an interrupted study leaves, the line `trigrasp scaling` ends with:
/// "D of T sizes measured, written to OUT/scaling.md (marked partial),
/// scaling.csv, scaling.json and scaling.svg".
std::string InterruptedScalingNote(const ScalingResult& result, const std::string& out_dir);

/// The CPU model and logical CPU count ("... (2 logical CPUs)").
std::string CpuModel();

}  // namespace trigrasp
