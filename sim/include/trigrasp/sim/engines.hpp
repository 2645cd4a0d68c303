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

/// The engines an --engine option names: one name or a comma list
/// ("box2d,bullet"), each compiled in and none twice, in the given order.
/// Throws InputError for an empty item, a repeated or unknown name, and for
/// the retired spellings "both" and "all", naming the list that replaces
/// them.
std::vector<std::string> ParseEngineList(const std::string& text);

/// The list as ParseEngineList reads it: names joined by commas.
std::string EngineListText(const std::vector<std::string>& names);

}  // namespace trigrasp::sim
