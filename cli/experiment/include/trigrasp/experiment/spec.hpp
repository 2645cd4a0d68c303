#pragma once
/// @file spec.hpp
/// An experiment spec: the commented TOML file a user edits
/// (scenarios/experiments/*.toml, docs/experiments.md describes every key),
/// read and checked whole before any trial runs.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/protocol.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// The grasp methods compared by an experiment.
enum class Method : int {
  kRegions = 0,      ///< Contacts uniform by arc length inside the planner's I, J, K.
  kCentres = 1,      ///< The arc-length centres of I, J, K plus the positioning error.
  kBestQuality = 2,  ///< The Ferrari-Canny best sample triple plus the positioning error.
  kRandomFc = 3,     ///< A fresh random force-closure sample triple per trial plus the error.
};

/// "regions", "centres", "best_quality", "random_fc".
std::string MethodName(Method m);

/// One arm of the matrix: a method and, for kRegions and kCentres, the
/// planner whose grasp it draws from. Its name is the method's label in every
/// output: "regions" and "centres" use the spec's [planner] method (so specs
/// with one planner keep their labels), "paper_regions", "optimal_centres",
/// ... name their planner, and "optimal_fm0.1_regions" a planner with a
/// friction margin (PlannerLabel). Invariant: planner is empty exactly for
/// kBestQuality and kRandomFc.
struct Arm {
  Method method = Method::kRegions;  ///< Where the fingers go.
  std::string planner;               ///< A PlannerLabel for regions and centres, else empty.
  std::string name;                  ///< As written in the spec's matrix.methods.
};

/// A planner the arms draw from: a RegionPlannerNames name and the friction
/// margin D it plans with (PlannerOptions::friction_margin, mu (1 - D)).
struct SpecPlanner {
  std::string name = "optimal";  ///< "optimal" or "paper".
  double friction_margin = 0.0;  ///< D in [0, 1).
};

/// The planner's label in every output: its name, with "_fm" and D
/// ("%.6g") after it when D > 0: "optimal", "optimal_fm0.1".
std::string PlannerLabel(const SpecPlanner& planner);

/// The planner a PlannerLabel names. Throws InputError for a text that is
/// not one.
SpecPlanner ParsePlannerLabel(const std::string& label);

/// One published result of the paper (Section IV), shown beside ours in
/// Table I. Text fields are printed as given.
struct PublishedGrasp {
  std::string cell_i;  ///< e.g. "[12..18]".
  std::string cell_j;  ///< e.g. "[4..10]".
  std::string I;       ///< e.g. "[12, 18]".
  std::string J;       ///< e.g. "[4, 10]".
  std::string K;       ///< e.g. "[31]".
  int shortest = 0;    ///< Samples in the shortest region.
};

/// One object of the matrix: a CSV file, or a silhouette PNG imported at
/// silhouette_points samples (ImportSilhouette, as the tests import them).
struct SpecObject {
  std::string name;                       ///< Label used in every output (unique in the spec).
  std::string file;                       ///< Path as written in the spec (the CSV or the PNG).
  std::string path;                       ///< Resolved path (relative to the spec file's folder).
  int silhouette_points = 0;              ///< A PNG silhouette imported at this many samples; 0 for a CSV.
  bool allow_border = false;              ///< A PNG silhouette that may touch the image border.
  Object object;                          ///< The object read from path.
  std::string paper_label;                ///< e.g. "Example 1" (empty: none).
  std::vector<PublishedGrasp> published;  ///< The paper's numbers, if any.
  /// Whether the paper's numbers are of this very object. Table I shows them
  /// beside our rows only then; otherwise in a note under the table.
  bool paper_same_object = true;
};

/// A whole spec. Invariants (checked by ParseSpec): every list non-empty and
/// free of duplicates, mu in (0, 100), position errors in [0, 0.5), friction
/// errors in [0, 1), magnitudes in [0, 1000), trials >= 1, engine names
/// known to MakeEngine, protocol valid.
/// [sweep]: each direction's breaking magnitude (`simulate --sweep`'s
/// bisection, sim::RunTrial's sweep) of the first trials of every cell,
/// written to trials.csv (breaking_magnitude, breaking_by_direction).
struct SweepSpec {
  int bisections = sim::kDefaultBisections;  ///< Halvings of the bracket after the doubling from the cell's magnitude.
  int trials = 0;  ///< The first this many trials of each cell (all of them: the spec's trials).
};

struct ExperimentSpec {
  std::string source;               ///< Spec file path, for messages.
  std::string name;                 ///< Experiment name (default: the file stem).
  std::uint64_t seed = 1;           ///< Run seed.
  int trials = 10;                  ///< Trials per cell.
  std::vector<SpecObject> objects;  ///< Objects, spec order.
  /// Objects marked `optional` whose silhouette dataset folder is absent:
  /// left out of the matrix (name, file and path set, no points); the
  /// commands say so, and a regression check skips their baseline rows.
  std::vector<SpecObject> skipped_objects;
  std::vector<double> mu;    ///< Friction coefficients.
  std::vector<Arm> methods;  ///< Arms, spec order; no two with the same method and planner.
  /// Positioning errors, for every method: each contact (aimed as the method
  /// says) is then moved by an arc length drawn uniformly from [-e P, e P],
  /// P the perimeter (so e is a fraction of it).
  std::vector<double> position_error;
  /// Friction errors delta in [0, 1), for every method: the engines simulate
  /// mu (1 - delta) while the planner (and the preload) keep the planned mu.
  /// {0} without the key.
  std::vector<double> friction_error{0.0};
  std::vector<double> magnitude;     ///< Disturbance magnitudes, relative to the grip F.
  std::vector<std::string> engines;  ///< Engine names.
  sim::ProtocolParams protocol;      ///< Every protocol parameter but magnitude.
  std::string planner = "optimal";   ///< Planner of the "regions" and "centres" arms (RegionPlannerNames).
  double min_quality = 0.0;          ///< Planner: minimum Ferrari-Canny quality of every triple (0: force closure);
                                     ///< without the key, sim::QualityForMagnitude(the largest magnitude).
  int max_grasps = 3;                ///< Planner: grasps listed in Table I.
  int max_cells = 8;                 ///< Planner: cells Algorithm 2 is applied to.
  int random_fc_draws = 100000;      ///< Draws before random_fc gives up on a trial.
  double plot_magnitude = 0.0;       ///< Magnitude of the held-vs-error plots (default: first).
  double plot_error = 0.0;           ///< Error of the held-vs-magnitude plots (default: first).
  /// Time the planner of every object and mu for Table I (timing.json). Off
  /// by default: wall times differ from run to run, every other output does not.
  bool planning_time = false;
  /// Breaking magnitudes of the first sweep->trials trials of each cell;
  /// none without [sweep].
  std::optional<SweepSpec> sweep;
};

/// The planners the spec's arms draw from (PlannerLabel), [planner] method
/// first (it is always planned: Table I shows it), then the others in arm
/// order.
std::vector<std::string> SpecPlanners(const ExperimentSpec& spec);

/// Reads and checks a spec. Throws InputError "FILE:LINE: problem" naming
/// the key for a TOML syntax error, an unknown key, a value of the wrong
/// type or out of range, a missing required key, an empty or duplicated
/// list, an unknown method or engine, the same arm twice ("regions" beside
/// "paper_regions" when [planner] method is "paper"), and an object file that
/// is missing or invalid (ReadObjectCsv's or ImportSilhouette's message
/// follows; a silhouette whose dataset folder is absent says so).
ExperimentSpec ReadSpec(const std::string& path);

/// The same from text; @p source names it and relative object files are
/// resolved against @p base_dir.
ExperimentSpec ParseSpec(const std::string& text, const std::string& source, const std::string& base_dir);

}  // namespace trigrasp::experiment
