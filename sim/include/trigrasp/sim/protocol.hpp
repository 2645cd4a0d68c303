#pragma once
/// @file protocol.hpp
/// What one grasp trial is, written once above the engine interface
/// (docs/protocol.md explains and justifies every choice):
///  1. Contacts are boundary positions s (1-based, fractional along edges);
///     LocateContact gives the point and the normal the engine sees there,
///     and the analytic verdict IsForceClosure uses the same geometry.
///  2. Preload: ComputePreload; each finger's approach axis is its preload
///     force direction; the disc starts touching the face (radius + skin off).
///  3. Settle: each finger pushes with its constant preload force. Simulated
///     once per grasp; every run continues from its end state.
///  4. Hold: each finger becomes a stiff spring-damper along its axis about
///     its settled position (on top of the preload force), while a constant
///     disturbance wrench acts on the object. Each run holds in a world of its
///     own built at the settled state (solver caches start empty there).
///  5. A direction is held when the object's displacement and rotation from
///     its initial pose stay under the thresholds for the whole run (settle
///     and hold) and every finger touches the object at the end. One run per
///     direction, plus one undisturbed run; a grasp is held when all are held.

#include "trigrasp/engine_api/engine.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/preload.hpp"

#include <Eigen/Core>

#include <array>
#include <optional>
#include <vector>

namespace trigrasp::sim {

/// Every parameter of the protocol. Lengths, masses and times in engine
/// units (the object is scaled to GeometryOptions::diameter, density 1).
struct ProtocolParams {
  double finger_radius = 0.02;        ///< Disc radius (1% of the engine diameter 2).
  double finger_mass_ratio = 0.5;     ///< Finger mass / object mass (docs/protocol.md: why not 0.05).
  double grip_per_mass = 10.0;        ///< F = grip_per_mass * object mass (largest preload force).
  double time_step = 1.0 / 240.0;     ///< Fixed step (s).
  int velocity_iterations = 8;        ///< Solver velocity iterations.
  int position_iterations = 3;        ///< Solver position iterations.
  double settle_time = 0.5;           ///< Constant-force squeeze before the disturbance (s).
  double hold_time = 1.0;             ///< Disturbance duration (s).
  double stiffness_per_grip = 300.0;  ///< Hold spring k = stiffness_per_grip * F per engine unit.
  double damping_ratio = 0.7;         ///< Hold damper, relative to critical for the finger mass.
  double magnitude = 0.05;            ///< Disturbance |(fx, fy, tau/rho)| relative to F.
  double max_displacement = 0.02;     ///< Held threshold on the object's displacement (engine units).
  double max_rotation_deg = 2.0;      ///< Held threshold on the object's rotation (degrees).
  int directions = 26;                ///< Disturbance directions (DisturbanceDirections).
  bool undisturbed_run = true;        ///< Also run once with no disturbance (must be held too).
  bool stop_early = true;             ///< End a run once a threshold is crossed (it cannot be held).
};

/// The one table of ProtocolParams fields: calls @p visit(name, field) for
/// every field, in declaration order (field a double&, int& or bool&, const
/// when @p p is). The experiment TOML reader and the JSON writers of the
/// commands and the experiment iterate it, so a field added here is read
/// and recorded everywhere.
template <typename Params, typename Visit>
void ForEachProtocolField(Params& p, Visit&& visit) {
  visit("finger_radius", p.finger_radius);
  visit("finger_mass_ratio", p.finger_mass_ratio);
  visit("grip_per_mass", p.grip_per_mass);
  visit("time_step", p.time_step);
  visit("velocity_iterations", p.velocity_iterations);
  visit("position_iterations", p.position_iterations);
  visit("settle_time", p.settle_time);
  visit("hold_time", p.hold_time);
  visit("stiffness_per_grip", p.stiffness_per_grip);
  visit("damping_ratio", p.damping_ratio);
  visit("magnitude", p.magnitude);
  visit("max_displacement", p.max_displacement);
  visit("max_rotation_deg", p.max_rotation_deg);
  visit("directions", p.directions);
  visit("undisturbed_run", p.undisturbed_run);
  visit("stop_early", p.stop_early);
}

/// Upper bounds CheckParams enforces, so that no parameter can overflow the
/// engines' float state, run a phase for more steps than an int counts, or
/// allocate without bound (docs/protocol.md, "Bounds").
inline constexpr double kMaxMagnitude = 1000.0;      ///< Disturbance magnitude, relative to F.
inline constexpr double kMaxPhaseTime = 60.0;        ///< Settle or hold time (s).
inline constexpr long long kMaxPhaseSteps = 100000;  ///< Steps of the settle or of the hold phase.
inline constexpr int kMaxDirections = 1000;          ///< Disturbance directions.
inline constexpr int kMaxSolverIterations = 1000;    ///< Velocity or position iterations.
inline constexpr double kMaxFingerRadius = 0.5;      ///< Finger disc radius (engine units; the object is 2 across).
inline constexpr double kMaxParameter = 1e6;         ///< Any other positive protocol parameter.

/// The planner's minimum Ferrari-Canny quality Q (grasp_quality.hpp) that a
/// disturbance of @p magnitude (relative to F) calls for:
/// kQualityPerMagnitude * magnitude, the rule measured in docs/protocol.md
/// ("Margin and disturbance magnitude"). The default of `validate
/// --min-quality`, of `demo`'s optimal plans and of an experiment spec
/// without `[planner] min_quality`. Throws InputError for a magnitude that is
/// negative or not finite.
inline constexpr double kQualityPerMagnitude = 0.4;
double QualityForMagnitude(double magnitude);

/// Throws InputError naming the first parameter that makes no sense or
/// exceeds its bound above (the bound is in the message).
void CheckParams(const ProtocolParams& params);

/// Thrown when an engine's body state becomes NaN or infinite during a run:
/// the trial has no verdict. An InputError, so the CLI reports it in one line
/// with exit status 2, like any other input the protocol cannot judge.
class NonFiniteStateError : public InputError {
 public:
  using InputError::InputError;
};

/// A grasp ready to simulate. Invariant: scene.fingers[i].axis_world ==
/// preload.direction[i]; contacts[i] is ToContact(geometry[i]);
/// scene.mu == LoweredFriction(mu, friction_error) (force_closure.hpp).
struct GraspSetup {
  std::array<ContactGeometry, 3> geometry{};  ///< Where the fingers touch.
  Triple contacts{};                          ///< The same, as analytic contacts (engine units).
  double mu = 0.0;                            ///< Planned friction coefficient (the preload's).
  double friction_error = 0.0;                ///< The engines simulate mu (1 - friction_error) (scene.mu).
  bool analytic_fc = false;                   ///< IsForceClosure(contacts, scene.mu): at the simulated friction.
  double critical_mu = 0.0;                   ///< CriticalFriction(contacts).
  double local_faceting = 0.0;                ///< Largest local faceting of the three contacts (rad).
  Preload preload;                            ///< Forces of the squeeze.
  double grip_force = 0.0;                    ///< F (engine units).
  PlanarScene scene;                          ///< The scene every run of this grasp starts from.
};

/// Locates the contacts, computes the analytic verdict and the preload, and
/// builds the scene. With @p friction_error the contacts are more slippery
/// than planned: the preload is still computed at the planned @p mu (the
/// controller knows no better), while the engines simulate, and the analytic
/// verdict judges, mu (1 - friction_error) (LoweredFriction). Throws InputError
/// for a position outside [1, N+1), two contacts closer than a finger
/// diameter plus skin, or bad mu / friction_error / params.
GraspSetup PrepareGrasp(const SimObject& object, const std::array<double, 3>& s, double mu,
                        const ProtocolParams& params, double polygon_skin, double friction_error = 0.0);

/// Outcome of one run: the settle and the hold in one direction.
struct RunOutcome {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< Normalised wrench direction (0 when undisturbed).
  double magnitude = 0.0;                               ///< Relative to F.
  bool held = false;                                    ///< Under both thresholds, all fingers touching at the end.
  bool contact_kept = false;                            ///< Every finger touches the object at the end.
  double max_displacement = 0.0;                        ///< Largest displacement from the initial pose (engine units).
  double max_rotation = 0.0;                            ///< Largest |rotation| from the initial pose (rad).
  int steps = 0;                                        ///< Steps of the run, the settle's included.
};

/// Runs one run from a fresh world: settle, then hold against the wrench
/// magnitude * F * (d.x, d.y, d.z * rho) in a world built at the settled
/// state (the run RunTrial gives for that direction, to the bit). Throws
/// NonFiniteStateError when the object's or a finger's state stops being
/// finite.
RunOutcome RunDisturbance(const Engine& engine, const SimObject& object, const GraspSetup& grasp,
                          const Eigen::Vector3d& direction, double magnitude, const ProtocolParams& params);

/// The verdict of a trial: the one record of what a trial decided. Every
/// trial record (the judge's LabelledTrial, validate's ValidationTrial, an
/// experiment's TrialOutcome, a cross-engine PairedTrial per engine) embeds
/// it, filled once from RunTrial's TrialResult, whose base it is.
/// Invariant: held_directions <= directions; held implies undisturbed_held.
struct TrialVerdict {
  bool held = false;              ///< Every run held.
  int directions = 0;             ///< Disturbance directions run.
  int held_directions = 0;        ///< Of those, held.
  bool undisturbed_held = true;   ///< The undisturbed run held (true when not run).
  double max_displacement = 0.0;  ///< Over all runs, object units.
  double max_rotation_deg = 0.0;  ///< Over all runs, degrees.

  bool operator==(const TrialVerdict&) const = default;
};

/// Result of a trial (one grasp, every direction): its verdict (the base,
/// what a record keeps: `record.verdict = result`) plus the cost and every run.
struct TrialResult : TrialVerdict {
  long long steps = 0;           ///< Steps simulated: the settle once, plus every run's hold (and the sweep's).
  std::vector<RunOutcome> runs;  ///< Undisturbed first (when run), then the directions in order.
  /// With a sweep: each direction's breaking magnitude (relative to F, in
  /// the order of the runs; FindBreakingMagnitude's value); else empty.
  std::vector<double> breaking;
};

/// Bisections of a breaking-magnitude sweep unless asked otherwise
/// (`simulate --sweep`, an experiment's [sweep]).
inline constexpr int kDefaultBisections = 10;

/// A breaking-magnitude sweep: its bisections (a type of its own, so that
/// no bool or count passes for a sweep).
struct BreakingSweep {
  int bisections = kDefaultBisections;  ///< Halvings of the bracket after the doubling.
};

/// Settles once, then runs every direction (and the undisturbed run) from
/// the settled state. With @p sweep, also finds each direction's
/// breaking magnitude from that settle, as FindBreakingMagnitude does with
/// its bisections (to the bit), starting from the direction's run at
/// params.magnitude (so it costs that run less).
TrialResult RunTrial(const Engine& engine, const SimObject& object, const GraspSetup& grasp,
                     const ProtocolParams& params, std::optional<BreakingSweep> sweep = std::nullopt);

/// The largest magnitude (relative to F) held in @p direction: doubling from
/// params.magnitude, then @p bisections halvings of the bracket, every run
/// from one settle. 0 when even the undisturbed grasp is not held; capped at
/// 2^10 * params.magnitude.
double FindBreakingMagnitude(const Engine& engine, const SimObject& object, const GraspSetup& grasp,
                             const Eigen::Vector3d& direction, const ProtocolParams& params,
                             int bisections = kDefaultBisections);

}  // namespace trigrasp::sim
