#pragma once
/// @file fault.hpp
/// Deliberate protocol and planner faults, for the mutation test of the CI
/// gate only (tests/mutation_gate.sh): does the held-rate gate notice when
/// the simulation or the planner is subtly wrong? A fault is chosen by the
/// environment variable TRIGRASP_FAULT (unset or empty: none), so no source
/// is patched. The fault's name joins the back end's name, hence every cell
/// fingerprint: faulty cells are never resumed as sound ones or mixed with
/// them.

#include <string>
#include <vector>

namespace trigrasp::experiment {

/// The faults. Each is small: the kind of slip a refactor could make.
enum class Fault : int {
  kNone = 0,
  kFrictionLow,       ///< "friction_low": the engine's friction 10% below the planned mu.
  kPreloadLow,        ///< "preload_low": every preload force 20% low (F, hence the disturbance, unchanged).
  kDirectionDropped,  ///< "direction_dropped": the last disturbance direction's run is ignored.
  kRegionsWidened,    ///< "regions_widened": every region arc one sample longer at each end.
  kFingerMassHalf,    ///< "finger_mass_half": finger mass halved.
  kSettleHalf,        ///< "settle_half": settle time halved.
  kMagnitudeHigh,     ///< "magnitude_high": disturbance 20% stronger than asked.
  kStiffnessLow,      ///< "stiffness_low": hold spring stiffness halved.
};

/// The name used in TRIGRASP_FAULT ("" for kNone).
std::string FaultName(Fault fault);

/// Every fault but kNone, in declaration order.
std::vector<Fault> AllFaults();

/// The fault TRIGRASP_FAULT names. Throws InputError naming the value and
/// the known faults for an unknown name.
Fault ActiveFault();

}  // namespace trigrasp::experiment
