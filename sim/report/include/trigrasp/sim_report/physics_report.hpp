#pragma once
/// @file physics_report.hpp
/// What the physics reports (judge_report.hpp, cross_engine_report.hpp,
/// validate_report.hpp, simulate_report.hpp) share: the JSON of every
/// protocol parameter, of the judge's settings, of the engine and of a
/// prepared object; the files a report hands back to be written; and the
/// progress of a run in phases.

#include "trigrasp/engine_api/engine.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/support/parallel.hpp"
#include "trigrasp/support/progress.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::sim {

/// The JSON of the reports: keys in insertion order.
using ReportJson = nlohmann::ordered_json;

/// Every ProtocolParams field (ForEachProtocolField), in its order, then
/// "units", the one text of their units. Without the magnitude when
/// @p with_magnitude is false: an experiment records it as an axis of its
/// matrix (experiment.json, and the cells' fingerprints, hash these bytes).
ReportJson ProtocolFieldsJson(const ProtocolParams& params, bool with_magnitude);
/// ProtocolFieldsJson with the magnitude, plus the finger offset the
/// engine's skin gives: the protocol of the physics reports.
ReportJson ProtocolJson(const ProtocolParams& params, const EngineInfo& engine);
/// Every JudgeConfig setting of the judge's checks (a) to (d) but the
/// protocol (ProtocolJson), the seed and the thread count: the "config" of
/// judge.json and of the cross-engine report, whose judge runs the same checks.
ReportJson JudgeConfigJson(const JudgeConfig& config);
/// Engine name, version, planarity and skin.
ReportJson EngineJson(const EngineInfo& engine);
/// Object name, @p file when not empty, samples, scale (object units) and decomposition.
ReportJson SimObjectJson(const SimObject& object, const std::string& file);
/// A trial's verdict as the judge, cross-engine and simulate reports write
/// it: held, undisturbed_held, held_directions, directions, max_displacement.
ReportJson VerdictJson(const TrialVerdict& verdict);
/// The protocol of the simulate and validate commands: @p params with the
/// --magnitude option's text, when not empty, as the magnitude
/// (ParsePositiveNumber), then checked (CheckParams). Throws InputError
/// naming the option or the parameter.
ProtocolParams WithMagnitudeOption(ProtocolParams params, const std::string& magnitude_text);
/// The JSON text of every report file: two-space indent, a final newline.
std::string DumpReportJson(const ReportJson& j);

/// "[lo, hi]", the Wilson 95% interval of @p k of @p n with three decimals.
std::string WilsonText(long long k, long long n);
/// "k/n = rate [lo, hi]": @p k of @p n, @p rate with three decimals and
/// the Wilson interval (WilsonText), as the reports' tables write a rate.
std::string CountRateText(long long k, long long n, double rate);

/// A table of the physics reports (MarkdownTable): @p header, one alignment
/// letter a column (@p align, TextTable::align) and the rule spelled
/// "|---|---:|", as their committed files have it.
TextTable ReportTable(std::vector<std::string> header, std::string align);

/// One file of a report: (path, contents), as WriteFilesAtomic
/// (atomic_file.hpp) writes them.
using ReportFile = std::pair<std::string, std::string>;

/// Progress and cancellation of a report run made of phases (the judge's
/// checks, each engine's validate run, ...).
struct ReportControl {
  const std::atomic<bool>* stop = nullptr;  ///< When set, no new trial starts; the report says it is partial.
  std::function<void(const std::string& phase)> phase;            ///< A phase starts (the previous one has ended).
  std::function<void(long long done, long long total)> progress;  ///< Trials of the current phase.

  /// Whether stop was requested.
  bool Stopped() const { return stop != nullptr && stop->load(); }
  /// Announces @p name and returns the RunControl of its trials.
  RunControl Phase(const std::string& name) const;
};

/// The control of a report run for the life of an InterruptGuard and of
/// @p bars: Ctrl-C stops it and each phase is drawn as its own bar.
ReportControl BarReportControl(PhaseBars& bars);

}  // namespace trigrasp::sim
