#include "trigrasp/experiment/fault.hpp"

#include "trigrasp/planner/object.hpp"

#include <cstdlib>

namespace trigrasp::experiment {

std::string FaultName(Fault fault) {
  switch (fault) {
    case Fault::kNone: return "";
    case Fault::kFrictionLow: return "friction_low";
    case Fault::kPreloadLow: return "preload_low";
    case Fault::kDirectionDropped: return "direction_dropped";
    case Fault::kRegionsWidened: return "regions_widened";
    case Fault::kFingerMassHalf: return "finger_mass_half";
    case Fault::kSettleHalf: return "settle_half";
    case Fault::kMagnitudeHigh: return "magnitude_high";
    case Fault::kStiffnessLow: return "stiffness_low";
  }
  return "";
}

std::vector<Fault> AllFaults() {
  std::vector<Fault> all;
  for (int f = static_cast<int>(Fault::kFrictionLow); f <= static_cast<int>(Fault::kStiffnessLow); ++f)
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

}  // namespace trigrasp::experiment
