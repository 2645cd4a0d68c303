#pragma once
/// @file judge.hpp
/// Checks that the simulation judges grasps correctly (the physics judge):
/// (a) the breaking torque of a disc against theory, (b) random triples
/// labelled by the exact test, (c) the friction threshold at 2 mu* and mu*/2,
/// (d) grasps too close to their critical friction for a faceted polygon to
/// decide, counted apart. Fast subsets run as tests; `trigrasp judge` runs
/// the full checks and writes the report.

#include "trigrasp/engine_api/engine.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/support/parallel.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// (a) A disc of radius 1 (object units), fingers at 120 degrees in the
/// middle of edges, pure torques +tau and -tau swept to their breaking
/// magnitude. Predicted: 3 mu F R with R the distance from the centre to the
/// contact point (the face plus the engine skin).
struct DiscTorqueCheck {
  int sides = 128;                          ///< Polygon sides.
  double mu = 0.5;                          ///< Friction.
  double grip_force = 0.0;                  ///< F (engine units).
  double contact_radius = 0.0;              ///< R (engine units).
  double predicted_torque = 0.0;            ///< 3 mu F R.
  std::array<double, 2> breaking_torque{};  ///< Measured for +tau and -tau.
  std::array<double, 2> ratio{};            ///< breaking / predicted.
  double tolerance = 0.10;                  ///< Allowed |ratio - 1|.
  bool pass = false;                        ///< Both ratios within tolerance.
};

DiscTorqueCheck CheckDiscTorque(const Engine& engine, int sides, double mu, const ProtocolParams& params,
                                int bisections = 10);

/// How a trial is labelled by the exact test (Section II-C) at the
/// simulated contacts: margin = atan(mu) - atan(mu*) (mu* the critical
/// friction), faceting = the largest local faceting of the contacts.
enum class Label : int {
  kClearFc = 0,      ///< Force closure, margin >= clear margin.
  kMarginalFc = 1,   ///< Force closure, faceting <= margin < clear margin.
  kNotFc = 2,        ///< Not force closure, -margin >= faceting.
  kUndecidable = 3,  ///< |margin| < faceting: the vertex normal decides (check d).
};
const char* LabelName(Label label);

/// One labelled simulated grasp.
struct LabelledTrial {
  std::string object;                ///< Object name.
  std::array<double, 3> s{};         ///< Contact positions (1-based).
  double mu = 0.0;                   ///< Friction simulated.
  bool analytic_fc = false;          ///< Exact verdict at the simulated contacts.
  double critical_mu = 0.0;          ///< mu* (inf when none).
  double margin_deg = 0.0;           ///< atan(mu) - atan(mu*), degrees.
  double faceting_deg = 0.0;         ///< Local faceting, degrees.
  Label label = Label::kNotFc;       ///< From the three numbers above.
  bool preload_equilibrium = false;  ///< The preload found an equilibrium.
  double preload_margin = 0.0;       ///< Its smallest force margin / F.
  bool moved_out = false;            ///< Some finger was moved out of a concave corner.
  TrialVerdict verdict;              ///< Simulation verdict (RunTrial's).
};

/// Labels and simulates one grasp.
LabelledTrial RunLabelledTrial(const Engine& engine, const SimObject& object, const std::array<double, 3>& s, double mu,
                               const ProtocolParams& params, double clear_margin_deg);

/// Contact triples drawn uniformly by arc length (each contact
/// independently), rejecting triples whose fingers would be closer than
/// three finger diameters. With @p at_samples each position is rounded down
/// to its sample (a polygon vertex). Deterministic in @p seed, and the same
/// on every standard library (UnitDraw).
std::vector<std::array<double, 3>> SampleTriples(const SimObject& object, int count, std::uint64_t seed,
                                                 const ProtocolParams& params, double skin, bool at_samples = false);

/// The objects the judge uses when given none: the paper's ellipse
/// MakeEllipse(40, 1, 3) and two concave outlines (a five-armed star of 120
/// samples and a bean of 96), each with normals estimated from the samples.
std::vector<Object> BuiltinJudgeObjects();

/// Held / not held per label.
struct Confusion {
  std::array<long long, 4> held{};    ///< Indexed by Label.
  std::array<long long, 4> failed{};  ///< Indexed by Label.
  void Add(const LabelledTrial& t);
  /// Held trials labelled @p l.
  long long Held(Label l) const { return held[static_cast<std::size_t>(l)]; }
  /// Failed trials labelled @p l.
  long long Failed(Label l) const { return failed[static_cast<std::size_t>(l)]; }
  /// Trials labelled @p l.
  long long Total(Label l) const { return Held(l) + Failed(l); }
};

/// Upper bound on each of JudgeConfig's per-object triple counts ((b), (c)
/// and (d)), which `judge` and `cross-engine` check before any work: every
/// labelled trial is kept in memory (and, by cross-engine, once per engine),
/// so the bound keeps the lists of a few dozen objects within a few GB.
/// (c) draws at most 3200 candidate triples per object whatever its count.
inline constexpr int kMaxTriplesPerObject = 100000;

/// Settings of the full judge run.
struct JudgeConfig {
  std::uint64_t seed = 1;                 ///< Run seed; every sample derives from it.
  int threads = 0;                        ///< 0: all cores.
  ProtocolParams params;                  ///< The protocol judged.
  double mu = 0.5;                        ///< Friction of (b).
  int triples_per_object = 150;           ///< (b) random triples per object, in [0, kMaxTriplesPerObject].
  double clear_margin_deg = 5.0;          ///< (b) friction-angle margin called clear.
  int threshold_triples_per_object = 40;  ///< (c) triples per object.
  double threshold_mu_min = 0.1;          ///< (c) range of mu* drawn.
  double threshold_mu_max = 1.0;          ///< (c) range of mu* drawn.
  int vertex_triples_per_object = 60;     ///< (d) random triples with every contact at a sample vertex.
  int disc_sides = 128;                   ///< (a) polygon sides.
  double disc_mu = 0.5;                   ///< (a) friction.
  double required_rate = 0.95;            ///< (b), (c) pass threshold.
};

/// (b) Random triples at config.mu over @p objects.
struct RandomTriplesCheck {
  std::vector<LabelledTrial> trials;  ///< In object order, then sample order.
  Confusion confusion;                ///< Counts.
  double held_rate_clear_fc = 0.0;    ///< Held among clear-margin force closure.
  double failed_rate_not_fc = 0.0;    ///< Failed among not force closure.
  bool pass = false;                  ///< Both rates >= required_rate.
};

/// With @p at_samples, vertex_triples_per_object triples with every contact
/// at a sample vertex (check d: where the normal is ambiguous).
RandomTriplesCheck CheckRandomTriples(const Engine& engine, const std::vector<SimObject>& objects,
                                      const JudgeConfig& config, const RunControl& control = {},
                                      bool at_samples = false);

/// (c) Triples with mu* in [threshold_mu_min, threshold_mu_max], simulated at
/// 2 mu* and at mu* / 2.
struct ThresholdCheck {
  std::vector<LabelledTrial> at_double;  ///< At 2 mu*.
  std::vector<LabelledTrial> at_half;    ///< At mu* / 2, same order.
  long long decided_double = 0;          ///< Decidable at 2 mu*.
  long long held_double = 0;             ///< Of those, held.
  long long decided_half = 0;            ///< Decidable at mu* / 2.
  long long failed_half = 0;             ///< Of those, failed.
  long long undecidable = 0;             ///< Trials left out (either friction).
  double held_rate_double = 0.0;         ///< held_double / decided_double.
  double failed_rate_half = 0.0;         ///< failed_half / decided_half.
  bool pass = false;                     ///< Both >= required_rate.
};

ThresholdCheck CheckFrictionThreshold(const Engine& engine, const std::vector<SimObject>& objects,
                                      const JudgeConfig& config, const RunControl& control = {});

// The judge's pipeline, one step a function, so that cross-engine composes
// the same draw, the same trial and the same rules: Draw*Work gives the
// trials, RunLabelledTrial runs each, Summarize* scores them.

/// One labelled trial of the judge: its set, object, contacts and friction.
struct LabelledWork {
  std::string set;            ///< "random", "threshold_double", "threshold_half" or "vertex".
  std::size_t object = 0;     ///< Index into the objects.
  std::array<double, 3> s{};  ///< Contact positions (1-based).
  double mu = 0.0;            ///< Friction.
};

/// (b) "random" (or, with @p at_samples, (d) "vertex") trials: per object
/// triples_per_object (vertex_triples_per_object) triples at config.mu from
/// the run seed's stream of that set, @p skin for the finger-spacing test.
std::vector<LabelledWork> DrawRandomWork(const std::vector<SimObject>& objects, const JudgeConfig& config, double skin,
                                         bool at_samples);

/// (c) pairs: per object threshold_triples_per_object triples with mu* in
/// [threshold_mu_min, threshold_mu_max] (mu* with @p skin), each as a
/// "threshold_double" trial at 2 mu* followed by a "threshold_half" at mu*/2.
std::vector<LabelledWork> DrawThresholdWork(const std::vector<SimObject>& objects, const JudgeConfig& config,
                                            double skin);

/// The scores of (b)/(d) from c.trials: the confusion, both rates, pass.
void SummarizeRandomTriples(RandomTriplesCheck& c, const JudgeConfig& config);

/// The scores of (c) from c.at_double and c.at_half (pairs in the same
/// order): decided, held and failed counts, undecidable pairs, rates, pass.
void SummarizeThreshold(ThresholdCheck& c, const JudgeConfig& config);

}  // namespace trigrasp::sim
