#pragma once
/// @file runner.hpp
/// Running an experiment: the trials of every cell (of one shard), each
/// cell's rows written atomically to DIR/cells/ as soon as it finishes, so an
/// interrupted run resumes from the finished cells; then the report.

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/support/parallel.hpp"

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// One trial as the runner asks for it.
struct TrialRequest {
  int worker = 0;                           ///< Thread running it, 0..threads-1.
  int engine = 0;                           ///< Into spec.engines.
  const sim::SimObject* object = nullptr;   ///< The prepared object.
  double mu = 0.0;                          ///< Friction coefficient.
  std::array<double, 3> s{};                ///< 1-based boundary positions.
  double magnitude = 0.0;                   ///< Disturbance, relative to F.
  double friction_error = 0.0;              ///< The engine simulates mu (1 - friction_error).
  std::optional<sim::BreakingSweep> sweep;  ///< Set: also each direction's breaking magnitude ([sweep]).
};

/// What a trial gave. valid is false when the grasp could not be set up
/// (e.g. two fingers closer than a finger diameter); problem says why.
struct TrialOutcome {
  bool valid = true;                    ///< The trial ran.
  std::string problem;                  ///< Why not, when !valid (no commas).
  bool analytic_fc = false;             ///< Exact force closure at the simulated contacts.
  sim::TrialVerdict verdict;            ///< Simulation verdict (RunTrial's, as a fault left it).
  std::vector<bool> held_by_direction;  ///< Whether each direction's run held, in order (trials.csv).
  std::vector<double> breaking;         ///< With a sweep: each direction's breaking magnitude, in order; else empty.
  /// The simulated contacts (sim::GraspSetup::contacts, engine units) and
  /// their mu*, for the trial's metric columns; a back end without them
  /// leaves those columns empty.
  std::optional<Triple> contacts;
  double critical_mu = 0.0;
};

/// Runs trials. run must be safe to call concurrently for different
/// workers. engines describes each engine of the spec (name, version) for
/// the summary; name is recorded so results of different back ends are never
/// mixed on resume.
struct TrialBackend {
  std::string name;                                      ///< "protocol" or a test stand-in's name.
  std::vector<std::array<std::string, 2>> engines;       ///< {name, version} per spec engine.
  std::function<TrialOutcome(const TrialRequest&)> run;  ///< One trial.
};

/// The real back end: sim::PrepareGrasp and sim::RunTrial of the trial
/// protocol with spec.protocol (magnitude from the request) on a private
/// engine instance per worker. A grasp PrepareGrasp rejects is an invalid
/// trial, not an error.
TrialBackend MakeProtocolBackend(const ExperimentSpec& spec, int threads);

/// Options of RunExperiment.
struct RunOptions {
  std::string out_dir;   ///< Output folder.
  Shard shard;           ///< The slice to run.
  int threads = 1;       ///< Worker threads (results do not depend on it).
  bool restart = false;  ///< Ignore finished cells in out_dir and run everything.
  /// Replace the results of another spec in out_dir (otherwise refused):
  /// every file of the folder the run does not write is removed.
  bool force = false;
  bool quiet = false;  ///< No per-cell lines (warnings are still logged).
  /// stop: when set, no new trial starts; the cell in flight is dropped, the
  /// finished ones are assembled and rendered. progress: trials done of the
  /// trials this run has to simulate (resumed cells excluded).
  RunControl control;
  /// Receives every per-cell line and warning (no trailing newline); empty:
  /// they go to stderr.
  std::function<void(const std::string&)> log;
  /// Plans one object of the spec at one mu; empty: PlanObject. A seam for
  /// tests: a stand-in for changed planner code shows that exactly the cells
  /// whose plans it changes are run again.
  std::function<ObjectPlan(const ExperimentSpec& spec, int object, double mu)> plan_object;
};

/// What a run did.
struct RunStats {
  int cells = 0;              ///< Cells of the shard.
  int cells_resumed = 0;      ///< Of those, found finished and kept.
  int cells_from_trials = 0;  ///< Of the resumed, written back from the folder's trials.csv (no cell file).
  int cells_rerun = 0;        ///< Of the others, found damaged (truncated or altered) and run again.
  long long trials_run = 0;   ///< Trials simulated now, in cells that were written.
  bool interrupted = false;   ///< control.stop ended the run early.
  int cells_missing = 0;      ///< Cells of the shard without a finished file at the end.
  double seconds = 0.0;       ///< Wall time.
  Report report;              ///< The report written at the end (WriteReportFiles): the folder's tables as written.
};

/// What a cell file holds. A finished cell file is its fingerprint line, the
/// trials header, one row per trial and an end line
/// "# end rows=N fnv1a=H", H the FNV-1a-64 of every byte before it; a file
/// cut short or changed by one byte fails the check.
struct CellCheck {
  enum class Status {
    kAbsent,     ///< No file.
    kOtherSpec,  ///< A fingerprint of another spec, seed, engine build or back end.
    kDamaged,    ///< The right fingerprint, but truncated or altered (problem says how).
    kGood,       ///< Verified.
  };
  Status status = Status::kAbsent;  ///< The verdict.
  std::string rows;                 ///< kGood: the trial rows (no header, no end line).
  std::string problem;              ///< kDamaged: e.g. "truncated: 10 of 30 rows, no end line".
};

/// Reads and verifies the cell file at @p path against the fingerprint line
/// the cell must carry and its trial count.
CellCheck CheckCellFile(const std::string& path, const std::string& fingerprint_line, int trials);

/// The text of a finished cell file (see CellCheck) from its fingerprint
/// line and rows.
std::string FormatCellFile(const std::string& fingerprint_line, const std::string& rows);

/// Checks the folder first (before planning): that it and DIR/cells can be
/// written (IoError with the OS's reason) and that no file the run writes
/// has a name or path over the file system's limits (InputError naming the
/// label to shorten); removes the temporaries a killed run left
/// (RemoveOrphanTempFiles). Refuses (InputError naming both specs and the
/// fields that differ) a folder whose experiment.json is of another spec
/// (other experiment, spec file, seed, trials, objects, matrix, protocol,
/// planner or report settings), unless options.force. Then writes
/// DIR/experiment.json (every parameter and the engines) and
/// DIR/planning.json, runs the shard's unfinished cells into
/// DIR/cells/<CellId>.csv, then assembles DIR/trials.csv from the cells of
/// the matrix that are present and renders the report (WriteReport). A cell
/// file is kept only when its fingerprint (spec seed, trials, protocol,
/// planner options, engine version, object, back end, and what the cell's
/// contacts take from the plans: the certified arcs of a regions or centres
/// arm's grasp, the best triple of best_quality) matches, so a planner change
/// reruns the cells it affects. The folder's experiment.json and trials.csv
/// agree at every moment, whenever the run is killed: before a changed
/// experiment.json is written, trials.csv keeps only the rows of cells
/// whose fingerprints are the same under both (and the report is rendered
/// from them), so rows are never resumed or shown under a fingerprint they
/// were not run with; rows resumed from trials.csv must also carry the
/// seeds of the run. Throws IoError when the output folder cannot be
/// written. A trial whose engine state becomes NaN
/// or infinite (sim::NonFiniteStateError from the back end) has no verdict:
/// the run stops with a NonFiniteStateError naming the cell and the trial,
/// after writing trials.csv and the (partial) report of the cells finished
/// before it, as an interrupted run does; that cell is not written.
RunStats RunExperiment(const ExperimentSpec& spec, const TrialBackend& backend, const RunOptions& options);

/// RunExperiment on the protocol back end (MakeProtocolBackend with
/// options.threads) as the experiment and demo commands run it, for the
/// life of an InterruptGuard (which the caller keeps while it writes what
/// follows): Ctrl-C stops it as options.control.stop would, and a progress
/// bar labelled @p label follows it on a terminal, each log line printed on
/// stderr above the bar (options.control and options.log are replaced).
RunStats RunExperimentWithProgress(const ExperimentSpec& spec, RunOptions options, const std::string& label);

/// The line the experiment command ends with: "experiment NAME: shard
/// k/n, C cells (R resumed, D damaged and rerun), T trials run, S s on N
/// threads -> OUT".
std::string RunStatsLine(const ExperimentSpec& spec, const RunOptions& options, const RunStats& stats);

/// What an interrupted experiment leaves: "F of C cells of shard k/n
/// finished (R resumed, T trials run), written to OUT with a partial
/// trials.csv and report; rerun the same command to resume".
std::string InterruptedRunNote(const RunOptions& options, const RunStats& stats);

/// What a merge found.
struct MergeResult {
  int cells = 0;                      ///< Cells of the matrix.
  std::vector<std::string> missing;   ///< Ids of the cells no input holds (a --partial merge only).
  std::vector<std::string> warnings;  ///< Damaged cell files skipped (a --partial merge only).
};

/// Joins shard folders into @p out_dir: checks their experiment.json and
/// planning.json are identical, verifies and copies every cell file,
/// assembles and renders as RunExperiment does, so the result has the same
/// bytes as an unsharded run. Unless @p partial, refuses (InputError, before
/// writing anything) an incomplete or inconsistent set: a shard of the split
/// not given, a shard folder lacking some of its cells, a damaged cell file,
/// the same cell with different bytes in two folders, shards of different
/// splits; the message names the shards and cells. With @p partial, missing
/// and damaged cells are left out and the report says it is partial.
/// Throws InputError for a folder that is not an experiment output or
/// differs, even with @p partial, and for an experiment.json or
/// planning.json that is not valid JSON or lacks a field (the message names
/// the file). A cell file whose checksum holds but whose rows are malformed
/// counts as damaged. Nothing is written until every file the merged folder
/// will hold has been read and the report rendered.
MergeResult MergeExperiments(const std::vector<std::string>& dirs, const std::string& out_dir, bool partial = false);

/// Concatenates the verified cells of DIR (in the canonical order listed in
/// DIR/experiment.json) into DIR/trials.csv. Returns the ids of the cells
/// missing (absent, of another spec, or damaged).
std::vector<std::string> AssembleTrials(const std::string& dir);

/// Throws InputError "DIR: trials.csv disagrees with experiment.json in N
/// cells: ID (why); ..." when DIR/trials.csv holds rows experiment.json does
/// not account for: rows of a cell it does not list, a cell whose rows are
/// not its trials 1..T with the seeds of its seed (the rows of another
/// run), or whose rows differ from its verified cell file or sit beside a
/// cell file of another fingerprint. Cells without rows are not a
/// disagreement (the report says it is partial). `trigrasp table` checks
/// this before rendering.
void CheckFolderAgreement(const std::string& dir);

/// The shard a folder was written as ("shard.json", written by a run with
/// --shard k/n, n > 1); {1, 1} when the folder holds no marker.
Shard ReadShardMarker(const std::string& dir);

/// The warning `trigrasp table` gives for the folder @p dir whose report
/// (WriteReport's @p info) misses cells: "DIR is partial: M of C cells of
/// the matrix missing; the tables say so", for a shard's folder
/// (ReadShardMarker) naming the shard and that `trigrasp merge` joins the
/// shards. Empty when no cell is missing.
std::string PartialFolderWarning(const std::string& dir, const ReportInfo& info);

}  // namespace trigrasp::experiment
