#pragma once
/// @file directions.hpp
/// The disturbance wrench directions, in normalised wrench coordinates
/// (fx, fy, tau / rho) with rho the object's radius of gyration.

#include <Eigen/Core>

#include <vector>

namespace trigrasp::sim {

/// The fixed set: the 26 directions from the centre of a cube to the centres
/// of its faces (the 6 axis directions, pure torques +-tau included), edges
/// (12) and corners (8), normalised, in that order; for count > 26 the rest
/// are points of a Fibonacci sphere. Throws InputError for count < 26.
std::vector<Eigen::Vector3d> DisturbanceDirections(int count = 26);

}  // namespace trigrasp::sim
