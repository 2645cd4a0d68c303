#pragma once
/// @file fault.hpp
/// Deliberate faults, for the mutation test of the CI gate only
/// (tests/mutation_gate.sh): does the gate notice when an engine adapter,
/// the protocol, the planner's use or the experiment's seeding is subtly
/// wrong? A fault is chosen by the environment variable TRIGRASP_FAULT
/// (unset or empty: none), so no source is patched; each hook is one line
/// marked "(fault.hpp)" where the slip would be. The fault's name joins the
/// back end's name, hence every cell fingerprint: faulty cells are never
/// resumed as sound ones or mixed with them, and a baseline is never
/// written with one active. This header is the target trigrasp_fault,
/// below the adapters and the protocol that hold hooks.

#include <string>
#include <vector>

namespace trigrasp::experiment {

/// The faults. Each is small: the kind of slip a refactor could make.
enum class Fault : int {
  kNone = 0,
  // Engine adapters, each engine separately.
  kBox2dFrictionLow,    ///< "box2d_friction_low": the Box2D fixtures' friction 10% below mu (scalable).
  kBox2dTimeStep,       ///< "box2d_time_step": the Box2D world steps 10% longer than asked.
  kBulletFingerRadius,  ///< "bullet_finger_radius": the Bullet finger spheres 10% larger than asked.
  kBulletIterations,    ///< "bullet_iterations": the Bullet solver at half its iterations.
  // The trial protocol.
  kPreloadLow,        ///< "preload_low": every preload force 20% low, F unchanged (scalable).
  kDampingLow,        ///< "damping_low": the hold damper at half its damping ratio (scalable).
  kStiffnessLow,      ///< "stiffness_low": hold spring stiffness halved.
  kSettleHalf,        ///< "settle_half": settle time halved.
  kMagnitudeHigh,     ///< "magnitude_high": disturbance 20% stronger than asked (scalable).
  kTorqueDropped,     ///< "torque_dropped": the disturbance's torque component left out.
  kDirectionDropped,  ///< "direction_dropped": the last disturbance direction's run is ignored.
  // The planner, as the experiment calls it.
  kConeWide,        ///< "cone_wide": the planner's friction cones from 1.1 mu.
  kMarginIgnored,   ///< "margin_ignored": the planner ignores min_quality (plain force closure).
  kRegionsWidened,  ///< "regions_widened": every region arc one sample longer at each end.
  kNormalsRotated,  ///< "normals_rotated": the planner sees every inward normal turned by 0.02 rad.
  // The experiment.
  kSeedShift,      ///< "seed_shift": trial t of a cell seeded as trial t + 1.
  kErrorDrawHalf,  ///< "error_draw_half": the positioning error drawn from half its range.
};

/// The name used in TRIGRASP_FAULT ("" for kNone).
std::string FaultName(Fault fault);

/// Every fault but kNone, in declaration order.
std::vector<Fault> AllFaults();

/// The fault TRIGRASP_FAULT names. Throws InputError naming the value and
/// the known faults for an unknown name.
Fault ActiveFault();

/// Whether @p fault is the active one (ActiveFault() == fault): the test
/// each hook makes.
inline bool FaultActive(Fault fault) { return ActiveFault() == fault; }

/// The factor a scaling hook applies: 1 unless @p fault is active; then
/// @p factor, or the value of TRIGRASP_FAULT_FACTOR when set (how the
/// smallest change the gate detects is measured). Throws InputError for a
/// TRIGRASP_FAULT_FACTOR that is not a finite number > 0.
double FaultScale(Fault fault, double factor);

}  // namespace trigrasp::experiment
