#include "trigrasp/fault/fault.hpp"

#include "trigrasp/support/input_error.hpp"
#include "trigrasp/support/option_values.hpp"

#include <cstdlib>

namespace trigrasp::experiment {

std::string FaultName(Fault fault) {
  switch (fault) {
    case Fault::kNone: return "";
    case Fault::kBox2dFrictionLow: return "box2d_friction_low";
    case Fault::kBox2dTimeStep: return "box2d_time_step";
    case Fault::kBulletFingerRadius: return "bullet_finger_radius";
    case Fault::kBulletIterations: return "bullet_iterations";
    case Fault::kPreloadLow: return "preload_low";
    case Fault::kDampingLow: return "damping_low";
    case Fault::kStiffnessLow: return "stiffness_low";
    case Fault::kSettleHalf: return "settle_half";
    case Fault::kMagnitudeHigh: return "magnitude_high";
    case Fault::kTorqueDropped: return "torque_dropped";
    case Fault::kDirectionDropped: return "direction_dropped";
    case Fault::kConeWide: return "cone_wide";
    case Fault::kMarginIgnored: return "margin_ignored";
    case Fault::kRegionsWidened: return "regions_widened";
    case Fault::kNormalsRotated: return "normals_rotated";
    case Fault::kSeedShift: return "seed_shift";
    case Fault::kErrorDrawHalf: return "error_draw_half";
  }
  return "";
}

std::vector<Fault> AllFaults() {
  std::vector<Fault> all;
  for (int f = static_cast<int>(Fault::kBox2dFrictionLow); f <= static_cast<int>(Fault::kErrorDrawHalf); ++f)
    all.push_back(static_cast<Fault>(f));
  return all;
}

Fault ActiveFault() {
  const char* value = std::getenv("TRIGRASP_FAULT");
  if (value == nullptr || *value == '\0') return Fault::kNone;
  std::string known;
  for (Fault f : AllFaults()) {
    if (FaultName(f) == value) return f;
    if (!known.empty()) known += ", ";
    known += FaultName(f);
  }
  throw InputError("TRIGRASP_FAULT='" + std::string(value) + "' is not a fault; known: " + known);
}

double FaultScale(Fault fault, double factor) {
  if (!FaultActive(fault)) return 1.0;
  const char* value = std::getenv("TRIGRASP_FAULT_FACTOR");
  if (value == nullptr || *value == '\0') return factor;
  return ParsePositiveNumber("TRIGRASP_FAULT_FACTOR", value);
}

}  // namespace trigrasp::experiment
