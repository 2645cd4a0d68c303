#include "sim_output.hpp"

#include "trigrasp/planner/object.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>
#include <vector>

namespace trigrasp::cli {

SimJson EngineJson(const sim::EngineInfo& e) {
  SimJson j;
  j["name"] = e.name;
  j["version"] = e.version;
  j["planar_native"] = e.planar_native;
  j["polygon_skin"] = e.polygon_skin;
  return j;
}

SimJson ProtocolJson(const sim::ProtocolParams& p, const sim::EngineInfo& engine) {
  SimJson j;
  j["units"] = "engine: object scaled to diameter 2, density 1 (mass = area), seconds";
  sim::ForEachProtocolField(p, [&](const char* name, const auto& value) { j[name] = value; });
  j["finger_offset"] = p.finger_radius + engine.polygon_skin;
  return j;
}

SimJson SimObjectJson(const sim::SimObject& o, const std::string& file) {
  SimJson j;
  j["name"] = o.object.name;
  if (!file.empty()) j["file"] = file;
  j["samples"] = o.object.size();
  j["length_scale"] = o.length_scale;
  j["diameter"] = o.diameter / o.length_scale;
  j["radius_of_gyration"] = o.radius_of_gyration / o.length_scale;
  j["pieces"] = o.pieces.size();
  j["dropped_pieces"] = o.dropped_pieces;
  j["merged_vertices"] = o.merged_vertices;
  return j;
}

double ParseNumber(const std::string& option, const std::string& text) {
  std::string t = text;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
    throw InputError(option + " '" + text + "' is not a number");
  }
  if (!std::isfinite(v)) throw InputError(option + " '" + text + "' is not finite");
  return v;
}

std::array<double, 3> ParseContacts(const std::string& text) {
  // Split on every comma ourselves: std::getline would drop a trailing empty
  // field and accept "12.5,27,34,".
  std::vector<std::string> fields(1);
  for (const char c : text) {
    if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (fields.size() != 3) throw InputError("--contacts '" + text + "': need exactly three positions s1,s2,s3");
  std::array<double, 3> s{};
  for (size_t k = 0; k < 3; ++k) s[k] = ParseNumber("--contacts position " + std::to_string(k + 1), fields[k]);
  return s;
}

std::string DumpSimJson(const SimJson& j) { return j.dump(2) + "\n"; }

}  // namespace trigrasp::cli
