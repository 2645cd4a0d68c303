#pragma once
/// @file validate_report.hpp
/// `trigrasp validate`'s report: one plan, RunValidation in one engine, or
/// in several with the trials of every two paired (PairValidation) and every
/// disagreement explained; rendered as JSON, one CSV row per trial and the lines the
/// command prints.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/validation.hpp"
#include "trigrasp/sim_cross/cross_engine.hpp"
#include "trigrasp/sim_report/physics_report.hpp"

#include <optional>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// Settings of a validate report besides the run's (ValidationConfig).
struct ValidateOptions {
  std::string object_path;            ///< The object's file, recorded in the JSON and the replay lines.
  std::string method = "optimal";     ///< Planner (MakeRegionPlanner).
  std::optional<double> min_quality;  ///< Plan's minimum quality; none: QualityForMagnitude(params.magnitude).
};

/// A validate run in one or two engines and its rendering.
struct ValidateReport {
  std::vector<EngineInfo> engines;        ///< In the order given.
  Plan plan;                              ///< The plan every engine validated.
  std::vector<ValidationResult> results;  ///< Per engine.
  std::vector<PairedTrial> paired;        ///< Two engines: the trials paired by arm and index.
  Agreement agreement;                    ///< Two engines: of paired.
  long long unpaired = 0;                 ///< Two engines: trials not paired.
  bool interrupted = false;               ///< Some engine's run stopped before every trial ran.
  long long finished_trials = 0;          ///< Trials per arm that finished in the run a stop cut short.
  std::string json;                       ///< The JSON text (one engine: its run; two: the pairing and both runs).
  std::string csv;                        ///< One row per trial (two engines: with an engine column).
  std::string summary;                    ///< What the command prints: each run, then the pairing.
};

/// The settings of a validate run from its options: @p config (trials, seed
/// and threads as given) with mu read from @p mu_text ("--mu",
/// ParsePositiveNumber) and the protocol's magnitude from @p magnitude_text
/// (WithMagnitudeOption; empty: the default), checked in this order: --mu,
/// --trials (1 to kMaxTrials), --threads, the protocol. Throws InputError
/// naming the option and the value.
ValidationConfig ValidationConfigFromOptions(ValidationConfig config, const std::string& mu_text,
                                             const std::string& magnitude_text);

/// Plans @p object with options.method at config.mu (three grasps, so that
/// one with certified arcs remains), then runs RunValidation in each of
/// @p engines (one phase each, "validate (NAME)"); with more, pairs every
/// two (the first pair's trials and agreement are kept in paired,
/// agreement and unpaired; the JSON of three or more has one entry per pair
/// under "pairs"). Throws InputError for no engine, and whatever
/// PrepareObject, the planner or RunValidation throw.
ValidateReport RunValidateReport(const std::vector<const Engine*>& engines, const Object& object,
                                 const ValidationConfig& config, const ValidateOptions& options,
                                 const ReportControl& control = {});

/// What a validate run that a stop cut short left: "F of T trials per arm
/// finished, written to A and B with "interrupted": true" naming the files
/// of @p outputs written (neither empty nor "-", standard output), or "F of
/// T trials per arm finished (summary above)" when there is none. @p trials
/// is the trials per arm asked for.
std::string InterruptedValidateNote(const ValidateReport& report, long long trials,
                                    const std::vector<std::string>& outputs);

}  // namespace trigrasp::sim
