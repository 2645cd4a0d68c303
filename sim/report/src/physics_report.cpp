#include "trigrasp/sim_report/physics_report.hpp"

#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <utility>

namespace trigrasp::sim {

ReportJson EngineJson(const EngineInfo& e) {
  ReportJson j;
  j["name"] = e.name;
  j["version"] = e.version;
  j["planar_native"] = e.planar_native;
  j["polygon_skin"] = e.polygon_skin;
  if (!e.contact_model.empty()) j["contact_model"] = e.contact_model;
  return j;
}

ReportJson VerdictJson(const TrialVerdict& v) {
  return {{"held", v.held},
          {"undisturbed_held", v.undisturbed_held},
          {"held_directions", v.held_directions},
          {"directions", v.directions},
          {"max_displacement", v.max_displacement}};
}

ReportJson ProtocolFieldsJson(const ProtocolParams& p, bool with_magnitude) {
  ReportJson j;
  ForEachProtocolField(p, [&](const std::string& name, const auto& value) {
    if (with_magnitude || name != "magnitude") j[name] = value;
  });
  j["units"] = "engine units: the object is scaled to diameter 2, density 1; displacement threshold in engine units";
  return j;
}

ReportJson ProtocolJson(const ProtocolParams& p, const EngineInfo& engine) {
  ReportJson j = ProtocolFieldsJson(p, true);
  j["finger_offset"] = p.finger_radius + engine.polygon_skin;
  return j;
}

ReportJson JudgeConfigJson(const JudgeConfig& config) {
  ReportJson jc;
  jc["mu"] = config.mu;
  jc["triples_per_object"] = config.triples_per_object;
  jc["clear_margin_deg"] = config.clear_margin_deg;
  jc["threshold_triples_per_object"] = config.threshold_triples_per_object;
  jc["threshold_mu_range"] = {config.threshold_mu_min, config.threshold_mu_max};
  jc["vertex_triples_per_object"] = config.vertex_triples_per_object;
  jc["disc_sides"] = config.disc_sides;
  jc["disc_mu"] = config.disc_mu;
  jc["required_rate"] = config.required_rate;
  return jc;
}

ReportJson SimObjectJson(const SimObject& o, const std::string& file) {
  ReportJson j;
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

ProtocolParams WithMagnitudeOption(ProtocolParams params, const std::string& magnitude_text) {
  if (!magnitude_text.empty()) params.magnitude = ParsePositiveNumber("--magnitude", magnitude_text);
  CheckParams(params);
  return params;
}

std::string DumpReportJson(const ReportJson& j) { return j.dump(2) + "\n"; }

std::string WilsonText(long long k, long long n) {
  const auto [lo, hi] = WilsonInterval(k, n);
  return Printf("[%.3f, %.3f]", lo, hi);
}

std::string CountRateText(long long k, long long n, double rate) {
  return std::to_string(k) + "/" + std::to_string(n) + " = " + Fixed(rate, 3) + " " + WilsonText(k, n);
}

TextTable ReportTable(std::vector<std::string> header, std::string align) {
  TextTable t;
  t.header = std::move(header);
  t.align = std::move(align);
  t.rule = TextTable::Rule::kCompact;
  return t;
}

RunControl ReportControl::Phase(const std::string& name) const {
  if (phase) phase(name);
  RunControl c;
  c.stop = stop;
  c.progress = progress;
  return c;
}

ReportControl BarReportControl(PhaseBars& bars) {
  ReportControl c;
  c.stop = &InterruptGuard::stop();
  c.phase = [&bars](const std::string& label) { bars.Phase(label); };
  c.progress = [&bars](long long done, long long total) { bars.Update(done, total); };
  return c;
}

}  // namespace trigrasp::sim
