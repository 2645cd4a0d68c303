#include "trigrasp/sim_engines/engines.hpp"

#include <algorithm>

#include "trigrasp/planner/object.hpp"

#include "trigrasp/sim_box2d/box2d_engine.hpp"
#if defined(TRIGRASP_WITH_BULLET)
#include "trigrasp/sim_bullet/bullet_engine.hpp"
#endif
#if defined(TRIGRASP_WITH_MUJOCO)
#include "trigrasp/sim_mujoco/mujoco_engine.hpp"
#endif

namespace trigrasp::sim {
namespace {

struct Entry {
  const char* name;
  std::unique_ptr<Engine> (*make)();
};

// Box2D, the default engine, first and always; one #if block per optional adapter.
const std::vector<Entry>& Registry() {
  static const std::vector<Entry> entries = {
    {"box2d", []() -> std::unique_ptr<Engine> { return std::make_unique<Box2dEngine>(); }},
#if defined(TRIGRASP_WITH_BULLET)
    {"bullet", []() -> std::unique_ptr<Engine> { return MakeBulletEngine(); }},
#endif
#if defined(TRIGRASP_WITH_MUJOCO)
    {"mujoco", []() -> std::unique_ptr<Engine> { return MakeMujocoEngine(); }},
#endif
  };
  return entries;
}

}  // namespace

std::vector<std::string> AvailableEngines() {
  std::vector<std::string> names;
  for (const auto& e : Registry()) names.emplace_back(e.name);
  return names;
}

std::vector<double> EngineSkins() {
  // A build's engines and their skins never change: made once.
  static const std::vector<double> skins = [] {
    // Each skin once: engines that share a skin (Bullet's margin and
    // MuJoCo's) put the same condition on a finger's rest, and the aim rule
    // (AimRuleText, part of an experiment cell's fingerprint) names it once.
    std::vector<double> all;
    for (const auto& e : Registry()) {
      const double skin = e.make()->Info().polygon_skin;
      if (std::find(all.begin(), all.end(), skin) == all.end()) all.push_back(skin);
    }
    return all;
  }();
  return skins;
}

std::unique_ptr<Engine> MakeEngine(const std::string& name) {
  for (const auto& e : Registry()) {
    if (name == e.name) return e.make();
  }
  std::string list;
  for (const auto& e : Registry()) list += (list.empty() ? "" : ", ") + std::string(e.name);
  throw InputError("unknown engine '" + name + "' (available: " + (list.empty() ? "none" : list) + ")");
}

std::vector<std::string> ParseEngineList(const std::string& text) {
  const std::string every = EngineListText(AvailableEngines());
  if (text == "both" || text == "all") {
    throw InputError("--engine " + text + " is now spelled as a list: --engine " + every);
  }
  std::vector<std::string> names;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = text.find(',', begin);
    const std::string name = text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (name.empty()) throw InputError("--engine '" + text + "': empty engine name (a list is box2d,bullet)");
    MakeEngine(name);  // throws naming the unknown engine and the available ones
    for (const auto& n : names) {
      if (n == name) throw InputError("--engine '" + text + "': " + name + " named twice");
    }
    names.push_back(name);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return names;
}

std::string EngineListText(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

}  // namespace trigrasp::sim
