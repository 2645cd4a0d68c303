#pragma once
/// @file engines.hpp
/// The engines this build has, by name.

#include "trigrasp/sim/engine.hpp"

#include <memory>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// Names of the engines compiled in, the default ("box2d") first.
std::vector<std::string> AvailableEngines();

/// A new engine by name. Throws InputError naming the unknown engine and
/// listing the available ones.
std::unique_ptr<Engine> MakeEngine(const std::string& name);

}  // namespace trigrasp::sim
