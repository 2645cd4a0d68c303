#pragma once
/// @file cross_engine.hpp
/// The same trials judged by two engines (the cross-engine report): the judge's checks
/// (disc torque, random labelled triples, the friction threshold pair, the
/// vertex triples) and validate runs, each run in both engines, paired trial
/// by trial, with the agreement rate and every disagreement explained.

#include "trigrasp/engine_api/engine.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/validation.hpp"

#include <array>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// One trial in both engines. Pairing is by set, object and contact
/// positions (bitwise), so both engines saw the same contacts.
struct PairedTrial {
  std::string
      set;  ///< "random", "threshold_double", "threshold_half", "vertex", "validate_regions", "validate_baseline".
  std::string object;                     ///< Object name.
  std::string object_file;                ///< CSV to replay it from (set by the caller that wrote it).
  std::array<double, 3> s{};              ///< Contact positions (1-based).
  bool analytic_fc = false;               ///< Exact verdict at the contacts (first engine's geometry).
  std::string label;                      ///< Judge label (LabelName), "" for validate trials.
  double margin_deg = 0.0;                ///< atan(mu) - atan(mu*), degrees (labelled sets).
  double faceting_deg = 0.0;              ///< Local faceting, degrees (labelled sets).
  bool moved_out = false;                 ///< A finger was moved out of a concave corner (labelled sets).
  std::array<TrialVerdict, 2> verdict{};  ///< Per engine, in the order given.
  std::array<double, 2> mu{};             ///< Friction each engine simulated (the threshold set derives it per engine).
  bool agree = false;                     ///< verdict[0].held == verdict[1].held.
  std::string explanation;                ///< Why they differ (empty when they agree).
};

/// Agreement over a set of paired trials.
struct Agreement {
  long long trials = 0;           ///< Paired trials.
  long long agree = 0;            ///< Same verdict.
  double rate = 0.0;              ///< agree / trials.
  long long decidable = 0;        ///< Trials not labelled undecidable.
  long long decidable_agree = 0;  ///< Of those, same verdict.
  double decidable_rate = 0.0;    ///< decidable_agree / decidable.
};

Agreement ComputeAgreement(const std::vector<PairedTrial>& trials);

/// Pairs the labelled trials of two engines (same set name); trials present
/// in one engine only are counted in @p unpaired.
std::vector<PairedTrial> PairLabelled(const std::string& set, const std::vector<LabelledTrial>& first,
                                      const std::vector<LabelledTrial>& second, long long& unpaired);

/// Pairs the trials of two validate runs of one object at friction @p mu
/// (by arm and index, when the contacts are bitwise equal).
std::vector<PairedTrial> PairValidation(const std::string& object, double mu, const ValidationResult& first,
                                        const ValidationResult& second, long long& unpaired);

/// Fills PairedTrial::explanation for a disagreement from what the trial
/// records: a label near the friction threshold, a vertex contact, a finger
/// in a concave corner, a failure in a few directions only, a failure while
/// settling, a displacement near the threshold. @p names are the engines'
/// names, @p max_displacement_object the held threshold in object units.
std::string ExplainDisagreement(const PairedTrial& trial, const std::array<std::string, 2>& names,
                                double max_displacement_object);

/// The leading cause of a disagreement, from the same facts as
/// ExplainDisagreement (not from its prose), for the report's tally: the
/// judge label (undecidable, marginal force closure), then a finger in a
/// concave corner, a grasp lost while settling, a borderline disturbance
/// (three or fewer directions failed), else "other". "" when they agree.
std::string DisagreementCause(const PairedTrial& trial);

/// The judge's checks in one engine.
struct EngineJudge {
  std::string engine;         ///< Engine name.
  std::string version;        ///< Engine version.
  double polygon_skin = 0.0;  ///< Engine units.
  DiscTorqueCheck disc;       ///< (a)
  RandomTriplesCheck random;  ///< (b)
  ThresholdCheck threshold;   ///< (c)
  RandomTriplesCheck vertex;  ///< (d), every contact at a sample vertex.
};

/// The judge's trials of JudgeConfig, drawn by the judge's own draws
/// (DrawRandomWork for (b) and (d), DrawThresholdWork for (c): same seeds,
/// streams and order) but once, with one @p skin for the finger-spacing test and mu*, so both
/// engines simulate the same contacts at the same mu. With the larger skin
/// of the two engines (Box2D's) the lists are those of `trigrasp judge`
/// in Box2D.
std::vector<LabelledWork> DrawLabelledWork(const std::vector<SimObject>& objects, const JudgeConfig& config,
                                           double skin);

/// Both engines' judge checks on the same trials: (a) CheckDiscTorque in
/// each, (b)-(d) the @p work run in each (RunLabelledTrial, each engine with
/// its own skin), summarized with the judge's rules. Trials a stop request
/// left unfinished in either engine are dropped from both.
struct CrossJudge {
  std::array<EngineJudge, 2> judge;   ///< Per engine.
  std::vector<PairedTrial> labelled;  ///< Sets random, threshold_double, threshold_half.
  std::vector<PairedTrial> vertex;    ///< Set vertex.
};

CrossJudge RunCrossJudge(const std::array<const Engine*, 2>& engines, const std::vector<SimObject>& objects,
                         const JudgeConfig& config, const std::vector<LabelledWork>& work,
                         const RunControl& control = {});

}  // namespace trigrasp::sim
