#include "trigrasp/sim/engines.hpp"

#include "trigrasp/planner/object.hpp"

#if defined(TRIGRASP_WITH_BOX2D)
#include "trigrasp/sim/box2d_engine.hpp"
#endif
#if defined(TRIGRASP_WITH_BULLET)
#include "trigrasp/sim/bullet_engine.hpp"
#endif

namespace trigrasp::sim {
namespace {

struct Entry {
  const char* name;
  std::unique_ptr<Engine> (*make)();
};

// One #if block per adapter; the first entry is the default engine.
const std::vector<Entry>& Registry() {
  static const std::vector<Entry> entries = {
#if defined(TRIGRASP_WITH_BOX2D)
      {"box2d", []() -> std::unique_ptr<Engine> { return std::make_unique<Box2dEngine>(); }},
#endif
#if defined(TRIGRASP_WITH_BULLET)
      {"bullet", []() -> std::unique_ptr<Engine> { return MakeBulletEngine(); }},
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

std::unique_ptr<Engine> MakeEngine(const std::string& name) {
  for (const auto& e : Registry()) {
    if (name == e.name) return e.make();
  }
  std::string list;
  for (const auto& e : Registry()) list += (list.empty() ? "" : ", ") + std::string(e.name);
  throw InputError("unknown engine '" + name + "' (available: " + (list.empty() ? "none" : list) + ")");
}

}  // namespace trigrasp::sim
