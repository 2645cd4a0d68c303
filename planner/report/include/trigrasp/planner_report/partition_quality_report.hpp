#pragma once
/// @file partition_quality_report.hpp
/// The partition-quality study of `trigrasp quality`: MeasurePartitionQuality
/// on every object and mu, rendered as quality.md, quality.json and
/// wrong_pairs.csv (every pair T_pn marks that admits no third contact).

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/partition_quality.hpp"
#include "trigrasp/support/parallel.hpp"

#include <string>
#include <utility>
#include <vector>

namespace trigrasp {

/// One object of the study.
struct QualityInput {
  std::string label;   ///< Name in every output.
  std::string source;  ///< Where it came from, no machine path (e.g. "scenarios/objects/blob223.csv").
  Object object;
};

/// One object and mu measured.
struct QualityMeasurement {
  size_t input = 0;  ///< Index into QualityStudy::inputs.
  double mu = 0.0;
  int reflex_vertices = 0;  ///< CountReflexVertices of the object.
  PartitionQuality quality;
  /// Every pair wrongly marked by its own C or by its cell's C, once, in (i, j) order.
  std::vector<PairVerdict> wrong;
};

/// A study: its inputs, the measurements made (object-major, mu in the
/// given order) and how many were asked for.
struct QualityStudy {
  std::vector<QualityInput> inputs;
  std::vector<double> mus;                          ///< Friction coefficients, each > 0.
  std::vector<std::string> mu_texts{"0.3", "0.5"};  ///< The same as given on the command line (named in the outputs).
  int threads = 2;  ///< Brute-force workers, 0: every core (ResolveThreads); the results do not depend on it.
  std::string objects_dir = "scenarios/objects";  ///< The object CSVs ReadQualityInputs reads.
  std::string silhouettes_dir;                    ///< Empty: no silhouettes are imported.
  int silhouette_points = 200;                    ///< Samples of each imported silhouette's outline.
  std::vector<QualityMeasurement> rows;
  long long total = 0;  ///< Object and mu pairs asked for.
  bool interrupted() const { return static_cast<long long>(rows.size()) < total; }
};

/// Measures every input at every mu of study.mus into study.rows, in order; stops before the next pair once
/// control.stop is set. control.log gets QualityRowLine per pair; progress is weighted by N^3 (brute force dominates).
/// Throws InputError for threads < 0 (and what MeasurePartitionQuality throws);
/// threads 0 is replaced by the number of cores.
void RunQualityStudy(QualityStudy& study, const StudyControl& control = {});

/// "blob223 mu=0.3: soundness 100.00 %, completeness 98.12 %, 0 wrong pairs".
std::string QualityRowLine(const QualityStudy& study, const QualityMeasurement& row);

/// The study's inputs from the object CSVs directly in the folder @p dir
/// (FilesWithExtension), in name order: each labelled by its file's stem,
/// its source "scenarios/objects/FILE" (no machine path). Throws InputError
/// for a folder that is missing or holds no .csv file, and what
/// ReadObjectCsv throws.
std::vector<QualityInput> QualityObjectInputs(const std::string& dir);

/// Fills study.mus from study.mu_texts (each a number > 0) and study.inputs
/// from study.objects_dir (QualityObjectInputs) and, when
/// study.silhouettes_dir is set, from every PNG in it, imported at
/// study.silhouette_points samples (border contact allowed: the MPEG-7
/// silhouettes are tight crops). Throws InputError naming a bad value or file
/// (study.threads < 0 first, before any file is read).
void ReadQualityInputs(QualityStudy& study);

/// What an interrupted study leaves, the line `trigrasp quality` ends with:
/// "R of T object and mu pairs measured, written to OUT/quality.md (marked
/// partial), quality.json and wrong_pairs.csv".
std::string InterruptedQualityNote(const QualityStudy& study, const std::string& out_dir);

/// The three files of a study.
struct QualityFiles {
  std::string md, json, csv;
  /// quality.md, quality.json and wrong_pairs.csv in the folder @p dir, as
  /// WriteFilesAtomic takes them.
  std::vector<std::pair<std::string, std::string>> InFolder(const std::string& dir) const;
};
QualityFiles RenderQualityStudy(const QualityStudy& study);

}  // namespace trigrasp
