#pragma once
/// @file judge_report.hpp
/// `trigrasp judge`'s report: the four checks of judge.hpp in one engine on
/// the judge's objects, rendered as judge.json (every trial) and judge.md
/// (the summary, the misjudged and marginal trials), plus the lines the
/// command prints.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim_report/physics_report.hpp"

#include <string>
#include <vector>

namespace trigrasp::sim {

/// The judge's seed, threads and counts as the judge and cross-engine
/// commands take them (counts as long long, so one beyond an int is named
/// rather than wrapped).
struct JudgeOptions {
  unsigned long long seed = 1;       ///< --seed
  int threads = 0;                   ///< --threads (0: all cores)
  long long triples = 100;           ///< --triples: (b) random triples per object
  long long threshold_triples = 25;  ///< --threshold-triples: (c) triples per object
  long long vertex_triples = 40;     ///< --vertex-triples: (d) vertex triples per object

  /// The JudgeConfig of these options. Throws InputError naming the option
  /// for a count outside [0, kMaxTriplesPerObject] or threads < 0.
  JudgeConfig Config() const;
};

/// The engine of judge's --engine @p text (ParseEngineList): one name.
/// Throws InputError for a list of more ("--engine A,B: judge checks one
/// engine; cross-engine --engine A,B compares them") and what
/// ParseEngineList throws.
std::string ParseJudgeEngine(const std::string& text);

/// A judge run and its rendering.
struct JudgeReport {
  std::vector<SimObject> objects;  ///< The objects judged: BuiltinJudgeObjects(), then the extra ones.
  DiscTorqueCheck disc;            ///< (a)
  RandomTriplesCheck random;       ///< (b)
  ThresholdCheck threshold;        ///< (c)
  RandomTriplesCheck vertex;       ///< (d)
  bool interrupted = false;        ///< A stop request cut the run short (the files say so).
  std::vector<ReportFile> files;   ///< OUT/judge.json, OUT/judge.md.
  std::string summary;             ///< One line per check, then "report: OUT/judge.md".
};

/// Runs the judge's checks (a)-(d) of @p config in @p engine on
/// BuiltinJudgeObjects() followed by @p extra_objects (an extra object whose
/// name is taken already is left out), one phase per check, and renders the
/// report for the folder @p out_dir. Throws InputError for an object
/// PrepareObject rejects or bad config.params.
JudgeReport RunJudgeReport(const Engine& engine, const std::vector<Object>& extra_objects, const JudgeConfig& config,
                           const std::string& out_dir, const ReportControl& control = {});

}  // namespace trigrasp::sim
