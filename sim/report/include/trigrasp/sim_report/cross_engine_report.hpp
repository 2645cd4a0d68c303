#pragma once
/// @file cross_engine_report.hpp
/// `trigrasp cross-engine`'s report for one pair of engines: the judge's
/// trials drawn once and run in both (RunCrossJudge), one validate run per
/// object and engine (paired with PairValidation), every disagreement
/// explained (ExplainDisagreement) and tallied by its cause
/// (DisagreementCause); rendered as report.json, report.md, trials.csv and
/// the judge's objects as CSV, plus the lines the command prints.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim_cross/cross_engine.hpp"
#include "trigrasp/sim_report/physics_report.hpp"

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// The engines cross-engine compares when given none.
inline constexpr const char* kDefaultCrossEngines = "box2d,bullet";

/// Settings of a cross-engine report besides the judge's (JudgeConfig).
struct CrossEngineOptions {
  std::string out_dir;              ///< Folder the command was given (named in the report).
  std::string write_dir;            ///< Folder this pair's files go to (out_dir, or out_dir/A_B for a longer list).
  std::string engine_list;          ///< The --engine list, named in the report unless kDefaultCrossEngines.
  long long validate_trials = 100;  ///< Validate trials per arm and object (0: no validate runs).
  double validate_mu = 0.5;         ///< Friction of the validate runs.
  std::string method = "optimal";   ///< Planner of the validate runs (MakeRegionPlanner).
  /// Skin of the judge trials' draw (finger spacing and mu*); 0: the larger
  /// of the pair's. Every pair of a longer list draws with the largest skin
  /// of the list, so all pairs run the same trials (CompareEngineList).
  double draw_skin = 0.0;
};

/// Throws InputError for options.validate_trials outside [0, kMaxTrials]
/// ("--validate-trials N must be at least 0") or options.validate_mu not
/// finite and > 0 ("--validate-mu X must be finite and > 0").
void CheckCrossEngineOptions(const CrossEngineOptions& options);

/// One pair of engines of a cross-engine --engine list and the folder its
/// report is written to.
struct CrossEnginePair {
  std::array<std::string, 2> engines;  ///< In list order.
  std::string dir;                     ///< CrossEngineOptions::write_dir of this pair.
};

/// The pairs @p engine_list (ParseEngineList) compares: two engines write
/// to @p out_dir, a longer list has every pair in list order, each in
/// out_dir/A_B. Throws InputError for fewer than two engines.
std::vector<CrossEnginePair> CrossEnginePairs(const std::string& engine_list, const std::string& out_dir);

/// An object of the report and the CSV it replays from.
struct ReportObject {
  Object object;     ///< Named.
  std::string file;  ///< Where it is read from (or written to, for the judge's objects).
};

/// A cross-engine run of one pair and its rendering.
struct CrossEngineReport {
  std::array<EngineInfo, 2> engines{};  ///< In the order given.
  std::vector<SimObject> objects;       ///< The judge's objects, then the scenario objects.
  CrossJudge judge;                     ///< Both engines' judge checks and the labelled pairs.
  std::vector<PairedTrial> validate;    ///< Validate pairs of every object with a grasp in both engines.
  std::vector<std::string> no_grasp;    ///< Objects without a verified grasp (validate runs asked for).
  long long unpaired = 0;               ///< Validate trials one engine ran and the other did not (or drew differently).
  Agreement labelled_agreement;         ///< Of judge.labelled.
  Agreement vertex_agreement;           ///< Of judge.vertex.
  Agreement validate_agreement;         ///< Of validate.
  std::map<std::string, int> causes;    ///< Disagreements by DisagreementCause.
  bool interrupted = false;             ///< A stop request cut the run short (the files say so).
  std::vector<ReportFile> files;        ///< The judge's objects/NAME.csv, report.json, report.md, trials.csv.
  std::string summary;                  ///< The agreement, each engine's checks, "report: DIR/report.md".
};

/// How the engines of a list of three or more agree on the trials their
/// pairs share (every pair drawn with one skin: CrossEngineOptions::
/// draw_skin), one row per set of trials.
struct EngineListRow {
  std::string trials;                  ///< "labelled", "vertex" or "validate".
  long long complete = 0;              ///< Trials every engine of the list ran (found in its pairs).
  long long all_agree = 0;             ///< Of those, the same verdict in every engine.
  std::vector<long long> odd_one_out;  ///< Per engine (list order): trials where it alone differs.
  long long split = 0;                 ///< Neither all agree nor one alone differs (four or more engines).
};

/// The comparison of a whole engine list and its files (agreement.md,
/// agreement.json in the list's folder).
struct EngineListAgreement {
  std::vector<std::string> engines;  ///< In list order.
  std::vector<EngineListRow> rows;   ///< labelled, vertex, validate.
  std::vector<ReportFile> files;     ///< agreement.md, agreement.json.
  std::string summary;               ///< One line per row.
};

/// Joins the @p pairs' reports of the list @p engines (CrossEnginePairs'
/// order) trial by trial (set, object and contacts, bitwise): every trial
/// all engines ran, whether they all agree and which engine is the odd one
/// out. Throws std::invalid_argument when a pair names an engine not in
/// the list.
EngineListAgreement CompareEngineList(const std::vector<std::string>& engines,
                                      const std::vector<CrossEngineReport>& pairs, const std::string& out_dir,
                                      const std::string& command);

/// The `trigrasp cross-engine` command of @p config and @p options, as the
/// reports name it.
std::string CrossEngineCommand(const JudgeConfig& config, const CrossEngineOptions& options);

/// The `trigrasp simulate` command that replays @p trial in both engines,
/// at the friction engine @p engine simulated.
std::string ReplayCommand(const PairedTrial& trial, int engine, const std::array<std::string, 2>& names);

/// Runs and renders the report of @p engines on BuiltinJudgeObjects() (their
/// files are written under write_dir/objects/) followed by @p scenario
/// objects (a name the judge uses already gets the prefix "scenario_"): the
/// judge's trials of @p config drawn with the larger skin of the two
/// engines, then options.validate_trials per arm of each object at
/// options.validate_mu, planned once by options.method. One phase per
/// engine's validate run of each object. Throws InputError for an object
/// PrepareObject rejects, bad options (CheckCrossEngineOptions) or bad config.
CrossEngineReport RunCrossEngineReport(const std::array<const Engine*, 2>& engines,
                                       const std::vector<ReportObject>& scenario, const JudgeConfig& config,
                                       const CrossEngineOptions& options, const ReportControl& control = {});

/// Runs one pair's report: calls @p run with the control it shows progress
/// through, writes the files of the report @p run returns and hands it back
/// (the command's part: progress, writing, interruption).
using CrossEnginePairRunner = std::function<CrossEngineReport(
    const CrossEnginePair& pair, const std::function<CrossEngineReport(const ReportControl&)>& run)>;

/// The whole comparison of options.engine_list (`trigrasp cross-engine`): the
/// options checked (CrossEnginePairs, CheckCrossEngineOptions), then every
/// pair's RunCrossEngineReport through @p run_pair, each into its
/// CrossEnginePair::dir. A list of more than two engines draws every pair's
/// judge trials with the largest skin of the list and returns the list's
/// agreement (CompareEngineList), whose files and summary the caller writes;
/// two engines return none.
std::optional<EngineListAgreement> RunCrossEngineList(const std::vector<ReportObject>& scenario,
                                                      const JudgeConfig& config, CrossEngineOptions options,
                                                      const CrossEnginePairRunner& run_pair);

}  // namespace trigrasp::sim
