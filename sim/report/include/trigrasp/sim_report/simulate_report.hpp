#pragma once
/// @file simulate_report.hpp
/// `trigrasp simulate`'s report: one grasp (RunTrial, optionally the
/// breaking magnitude of every direction) in one or more engines, with the
/// analytic verdict at the same contacts; rendered as JSON and the lines the
/// command prints.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim_report/physics_report.hpp"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::sim {

/// One engine's trial of the grasp.
struct SimulateRun {
  EngineInfo engine;  ///< The engine.
  GraspSetup grasp;   ///< PrepareGrasp with the engine's skin.
  TrialResult trial;  ///< RunTrial.
};

/// A simulate run in every engine and its rendering.
struct SimulateReport {
  SimObject object;               ///< The prepared object.
  std::vector<SimulateRun> runs;  ///< Per engine, in the order given.
  bool held = false;              ///< Held in every engine.
  bool agree = true;              ///< Every engine gave the first one's verdict.
  std::string json;               ///< One engine: its run; more: the verdicts and every run.
  std::string summary;            ///< What the command prints: each run, then (more engines) whether they agree.
  /// With a trace: each run's poses (CSV) and animation (SVG), RenderTrialTrace's
  /// files, under "ENGINE/" when there are several engines.
  std::vector<std::pair<std::string, std::string>> trace_files;
};

/// Parses --contacts "s1,s2,s3", three boundary positions (each as
/// ParseNumber reads it). Throws InputError for another number of fields
/// (a trailing comma is one more, empty field) and naming the bad position.
std::array<double, 3> ParseContacts(const std::string& text);

/// Simulates the grasp at positions @p s and friction @p mu in each of
/// @p engines with @p params; with @p sweep (its bisections) also finds
/// each direction's breaking magnitude (RunTrial's sweep); with @p trace also records every step of the trial
/// (TracingEngine) and renders it into trace_files. @p object_path is
/// recorded in the JSON. Throws InputError for no engine, and whatever
/// PrepareObject, PrepareGrasp and RunTrial throw.
SimulateReport RunSimulateReport(const std::vector<const Engine*>& engines, const Object& object,
                                 const std::string& object_path, const std::array<double, 3>& s, double mu,
                                 const ProtocolParams& params, std::optional<BreakingSweep> sweep, bool trace = false);

}  // namespace trigrasp::sim
