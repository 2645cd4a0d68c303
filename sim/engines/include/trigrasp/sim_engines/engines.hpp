#pragma once
/// @file engines.hpp
/// The engines this build has, by name.

#include "trigrasp/engine_api/engine.hpp"

#include <memory>
#include <string>
#include <vector>

namespace trigrasp::sim {

/// Names of the engines compiled in, the default ("box2d") first.
std::vector<std::string> AvailableEngines();

/// The polygon skins (EngineInfo::polygon_skin) of the engines compiled in,
/// each distinct skin once, in AvailableEngines' order of first appearance:
/// where a region finger must rest on its aim (FingerRest), so that one
/// seed draws the same contacts in every engine.
std::vector<double> EngineSkins();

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

/// The engines of a list (ParseEngineList), each made once with MakeEngine.
class EngineSet {
 public:
  explicit EngineSet(const std::vector<std::string>& names) {
    for (const auto& name : names) {
      engines_.push_back(MakeEngine(name));
      pointers_.push_back(engines_.back().get());
    }
  }
  /// In the list's order; valid while this set lives.
  const std::vector<const Engine*>& Pointers() const { return pointers_; }

 private:
  std::vector<std::unique_ptr<Engine>> engines_;
  std::vector<const Engine*> pointers_;
};

}  // namespace trigrasp::sim
