#pragma once
/// @file regression.hpp
/// The CI regression gate (docs/experiments.md, "The CI regression gate").
/// Every trial replays from its seed, so a run pairs with the baseline trial
/// by trial: the gate requires the same seeds, contacts and statuses, then
/// tests each row's paired outcomes in both directions (worse and lenient),
/// two-sided exact sign tests (SignTestPValue of analysis.hpp; on held, the
/// exact McNemar test): held, held directions, largest displacement and
/// rotation, per row and pooled per engine and over every row, and each
/// direction's held outcome (per direction, pooled per engine and magnitude
/// and over every row), Bonferroni
/// over all of them at the baseline's alpha (the pools - per engine, engine
/// and magnitude, arm, object and mu, all rows - are where a change adds up:
/// a row of 16 pairs alone cannot reach alpha / tests). The plans (regions,
/// certified arcs, best triples) are part of the baseline and must not
/// move, and every gated grasp's certified arcs are re-checked at random
/// contacts with the reference force-closure test (the one the planner does
/// not use).

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/spec.hpp"

#include <array>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// One trial as the gate compares it: a row of trials.csv.
struct GateTrial {
  int trial = 0;                ///< 1-based trial number in its cell.
  std::string seed;             ///< As printed.
  std::string status;           ///< "ok", "rejected" or "no_grasp".
  std::array<double, 3> s{};    ///< Contacts (status ok or rejected).
  bool held = false;            ///< Status ok: held.
  int held_directions = 0;      ///< Status ok: directions held.
  int directions = 0;           ///< Status ok: directions run.
  double max_displacement = 0;  ///< Status ok: largest displacement (object units).
  double max_rotation_deg = 0;  ///< Status ok: largest rotation (degrees).
  /// Status ok: each direction's outcome, 'H' held or 'x' not, in the
  /// protocol's order (trials.csv's held_by_direction); empty in a folder
  /// written before that column.
  std::string held_by_direction;
  /// Status ok, on a trial a sweep ran ([sweep]): each direction's breaking
  /// magnitude (relative to F, in the protocol's order) and the smallest;
  /// else empty and 0.
  std::vector<double> breaking_by_direction;
  double breaking = 0.0;
};

/// The trials of one cell of the matrix, in trial order.
struct GateRow {
  CellLabels labels;              ///< The cell, as printed in trials.csv.
  std::vector<GateTrial> trials;  ///< Its trials.
};

/// The rows of DIR/trials.csv (columns found by their header names).
/// Throws InputError "FILE:LINE: problem" for a malformed row.
std::vector<GateRow> ReadGateRows(const std::string& dir);

/// A baseline, read and checked whole (ReadGateBaseline).
struct GateBaseline {
  std::string source;         ///< Its path, for messages.
  double alpha = 0.01;        ///< Family-wise significance level, in (0, 0.5].
  std::string identity_text;  ///< JSON: GateIdentity of the spec it was written from.
  std::string plans_text;     ///< JSON: the planning.json of its run.
  std::vector<GateRow> rows;  ///< Every cell of its run (not empty, none empty).
};

/// Everything that decides a run's trials, as JSON text: the spec's name,
/// seed, trials, objects (file, samples, FNV-1a of the points), matrix,
/// engines and their versions, every protocol parameter and the planner
/// options. Objects the spec skipped are left out.
std::string GateIdentity(const ExperimentSpec& spec);

/// Reads and checks the baseline at @p path: a regular file of valid JSON
/// in the gate's format, alpha in (0, 0.5], rows not empty and each with
/// trials, written with no fault active. Throws InputError naming the file
/// and the problem.
GateBaseline ReadGateBaseline(const std::string& path);

/// Throws InputError unless @p baseline was written from @p spec: its
/// identity must be the spec's (GateIdentity), but for the objects the spec
/// skipped (their rows are then left out of the check). The message names
/// the first field that differs, with both values. Checked before any trial
/// runs.
void RequireBaselineFits(const GateBaseline& baseline, const ExperimentSpec& spec);

/// What a regression check must refuse before a baseline is written from
/// @p spec: a fault active, or objects skipped (the baseline would be
/// partial). Throws InputError saying which.
void RequireBaselineWritable(const ExperimentSpec& spec);

/// Writes the baseline of the finished run in @p dir (its trials.csv and
/// planning.json) of @p spec to @p path, atomically. Throws InputError when
/// RequireBaselineWritable does, or when a cell of the matrix has no rows.
void WriteGateBaseline(const ExperimentSpec& spec, const std::string& dir, const std::string& path,
                       double alpha = 0.01);

/// One row or measure that moved.
struct GateMove {
  std::string row;        ///< A row name, "pooled ..." or "plan ...".
  std::string measure;    ///< "held", "held_directions", "max_displacement", "pairing", "plan", "arcs", ...
  std::string baseline;   ///< Its value in the baseline.
  std::string now;        ///< Its value now.
  std::string effect;     ///< How many pairs moved which way, or what changed.
  double p = 0.0;         ///< Exact p-value (0 for a deterministic check).
  std::string direction;  ///< "worse", "lenient" or "changed".
};

/// What the gate found.
struct GateResult {
  std::vector<GateMove> moves;  ///< Everything significant; empty when the gate passes.
  /// When moves is not empty: the rows whose own test is below alpha (not
  /// adjusted), which show where a pooled move comes from.
  std::vector<GateMove> row_moves;
  std::vector<std::string> notes;  ///< Rows skipped and why, checks not made.
  std::string replay;              ///< `trigrasp simulate ...` of the most changed trial; empty when none.
  size_t rows = 0;                 ///< Rows compared.
  size_t trials = 0;               ///< Trials paired.
  size_t tests = 0;                ///< Statistical tests made.
  double alpha = 0.0;              ///< The baseline's alpha.
  size_t grasps_rechecked = 0;     ///< Gated grasps whose arcs were re-checked.
};

/// Compares the run in @p dir with @p baseline. With @p spec (the spec the
/// run came from) the certified arcs of every gated grasp are re-checked
/// and the replay line names the object file; without it the arcs are not
/// re-checked (a note says so). Rows of objects the spec skipped are left
/// out with a note.
GateResult RunGate(const GateBaseline& baseline, const std::string& dir, const ExperimentSpec* spec = nullptr);

/// The summary gate.md and stderr show: the verdict, every move (row,
/// measure, baseline, now, effect, p-value, direction), the notes and the
/// replay line.
std::string GateMarkdown(const GateResult& result, const std::string& baseline_source);

/// The regression check of an experiment folder.
struct FolderCheck {
  size_t rows = 0;                    ///< Rows compared.
  std::vector<std::string> failures;  ///< One line per move; empty when the check passes.
  GateResult result;                  ///< The whole result.
  std::string summary;                ///< GateMarkdown of it.
};

/// Reads the baseline (ReadGateBaseline; with @p spec also
/// RequireBaselineFits), runs the gate on @p dir and, when it fails, writes
/// the summary to DIR/gate.md (removed when it passes), the same for an
/// unsharded run and a merged folder.
FolderCheck CheckFolder(const std::string& dir, const std::string& baseline, const ExperimentSpec* spec = nullptr);

}  // namespace trigrasp::experiment
