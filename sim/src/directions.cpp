#include "trigrasp/sim/directions.hpp"

#include "trigrasp/planner/object.hpp"

#include <cmath>
#include <numbers>

namespace trigrasp::sim {

std::vector<Eigen::Vector3d> DisturbanceDirections(int count) {
  if (count < 26) {
    throw InputError("disturbance directions: need at least 26, got " + std::to_string(count));
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<size_t>(count));
  // Grouped by how many coordinates are non-zero: faces, edges, corners.
  for (int nonzero = 1; nonzero <= 3; ++nonzero) {
    for (int z = -1; z <= 1; ++z) {
      for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
          if ((x != 0) + (y != 0) + (z != 0) != nonzero) continue;
          out.push_back(Eigen::Vector3d(x, y, z).normalized());
        }
      }
    }
  }
  const int extra = count - 26;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < extra; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / extra;
    const double r = std::sqrt(1.0 - z * z);
    out.emplace_back(r * std::cos(golden * k), r * std::sin(golden * k), z);
  }
  return out;
}

}  // namespace trigrasp::sim
