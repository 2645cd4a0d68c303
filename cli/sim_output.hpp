#pragma once
/// @file sim_output.hpp
/// What the physics commands (simulate, validate, judge) print in common:
/// every protocol parameter, the engine, the prepared object; and the
/// parsing of their numeric options with messages that name the value.

#include "trigrasp/sim/engine.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/protocol.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <string>

namespace trigrasp::cli {

using SimJson = nlohmann::ordered_json;

/// Every ProtocolParams field, with units, plus the engine's skin.
SimJson ProtocolJson(const sim::ProtocolParams& params, const sim::EngineInfo& engine);
/// Engine name, version, planarity and skin.
SimJson EngineJson(const sim::EngineInfo& engine);
/// Object name, samples, scale and decomposition.
SimJson SimObjectJson(const sim::SimObject& object, const std::string& file);

/// Parses "s1,s2,s3"; throws InputError naming the bad field.
std::array<double, 3> ParseContacts(const std::string& text);
/// Parses a finite number; throws InputError naming @p option.
double ParseNumber(const std::string& option, const std::string& text);

/// The JSON text: two-space indent, a final newline.
std::string DumpSimJson(const SimJson& j);

}  // namespace trigrasp::cli
