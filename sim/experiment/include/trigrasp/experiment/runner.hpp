#pragma once
/// @file runner.hpp
/// Running an experiment: the trials of every cell (of one shard), each
/// cell's rows written atomically to DIR/cells/ as soon as it finishes, so an
/// interrupted run resumes from the finished cells; then the report.

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/sim/geometry.hpp"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// One trial as the runner asks for it.
struct TrialRequest {
  int worker = 0;                         ///< Thread running it, 0..threads-1.
  int engine = 0;                         ///< Into spec.engines.
  const sim::SimObject* object = nullptr; ///< The prepared object.
  double mu = 0.0;                        ///< Friction coefficient.
  std::array<double, 3> s{};              ///< 1-based boundary positions.
  double magnitude = 0.0;                 ///< Disturbance, relative to F.
};

/// What a trial gave. valid is false when the grasp could not be set up
/// (e.g. two fingers closer than a finger diameter); problem says why.
struct TrialOutcome {
  bool valid = true;              ///< The trial ran.
  std::string problem;            ///< Why not, when !valid (no commas).
  bool analytic_fc = false;       ///< Exact force closure at the simulated contacts.
  bool held = false;              ///< Every direction held.
  int directions = 0;             ///< Directions run.
  int held_directions = 0;        ///< Of those, held.
  double max_displacement = 0.0;  ///< Object units.
  double max_rotation_deg = 0.0;  ///< Degrees.
};

/// Runs trials. run must be safe to call concurrently for different
/// workers. engines describes each engine of the spec (name, version) for
/// the summary; name is recorded so results of different back ends are never
/// mixed on resume.
struct TrialBackend {
  std::string name;                                   ///< "protocol" or a test stand-in's name.
  std::vector<std::array<std::string, 2>> engines;    ///< {name, version} per spec engine.
  std::function<TrialOutcome(const TrialRequest&)> run;  ///< One trial.
};

/// The real back end: sim::PrepareGrasp and sim::RunTrial of the trial
/// protocol with spec.protocol (magnitude from the request) on a private
/// engine instance per worker. A grasp PrepareGrasp rejects is an invalid
/// trial, not an error.
TrialBackend MakeProtocolBackend(const ExperimentSpec& spec, int threads);

/// Options of RunExperiment.
struct RunOptions {
  std::string out_dir;    ///< Output folder.
  Shard shard;            ///< The slice to run.
  int threads = 1;        ///< Worker threads (results do not depend on it).
  bool restart = false;   ///< Ignore finished cells in out_dir and run everything.
  bool quiet = false;     ///< No progress lines on stderr.
};

/// What a run did.
struct RunStats {
  int cells = 0;          ///< Cells of the shard.
  int cells_resumed = 0;  ///< Of those, found finished and kept.
  long long trials_run = 0;  ///< Trials simulated now.
  double seconds = 0.0;   ///< Wall time.
};

/// Writes DIR/experiment.json (every parameter and the engines) and
/// DIR/planning.json, runs the shard's unfinished cells into
/// DIR/cells/<CellId>.csv, then assembles DIR/trials.csv from the cells of
/// the matrix that are present and renders the report (WriteReport). A cell
/// file is kept only when its fingerprint (spec seed, trials, protocol,
/// engine version, object, back end) matches. Throws InputError when the
/// output folder cannot be written.
RunStats RunExperiment(const ExperimentSpec& spec, const TrialBackend& backend, const RunOptions& options);

/// Joins shard folders into @p out_dir: checks their experiment.json and
/// planning.json are identical, copies every cell file, assembles and renders
/// as RunExperiment does, so the result has the same bytes as an unsharded
/// run. Returns the number of matrix cells missing from all inputs. Throws
/// InputError for a folder that is not an experiment output or differs.
int MergeExperiments(const std::vector<std::string>& dirs, const std::string& out_dir);

/// Concatenates the present cells of DIR (in the canonical order listed in
/// DIR/experiment.json) into DIR/trials.csv. Returns the number missing.
int AssembleTrials(const std::string& dir);

}  // namespace trigrasp::experiment
