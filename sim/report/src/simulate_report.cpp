#include "trigrasp/sim_report/simulate_report.hpp"

#include "trigrasp/sim/directions.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/trial_trace.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace trigrasp::sim {
namespace {

ReportJson RunJson(const SimObject& object, const SimulateRun& run, const std::string& object_path, double mu,
                   const ProtocolParams& params, const std::vector<Eigen::Vector3d>& dirs) {
  const double deg = 180.0 / std::numbers::pi;
  const double L = object.length_scale;
  const GraspSetup& grasp = run.grasp;
  const TrialResult& r = run.trial;
  // The verdict's keys as every report writes them, then the grasp's.
  ReportJson j = VerdictJson(r);
  j["analytic_fc"] = grasp.analytic_fc;
  j["critical_mu"] = std::isfinite(grasp.critical_mu) ? ReportJson(grasp.critical_mu) : ReportJson(nullptr);
  j["max_rotation_deg"] = r.max_rotation_deg;
  j["mu"] = mu;
  j["engine"] = EngineJson(run.engine);
  j["object"] = SimObjectJson(object, object_path);
  ReportJson contacts = ReportJson::array();
  for (const auto& g : grasp.geometry) {
    const Eigen::Vector2d p = g.p_engine / L + object.origin_object;
    contacts.push_back({{"s", g.s},
                        {"point", {p.x(), p.y()}},
                        {"normal_angle", std::atan2(g.normal_engine.y(), g.normal_engine.x())},
                        {"local_faceting_deg", g.local_faceting * deg},
                        {"moved_out_of_corner", g.moved_out}});
  }
  j["contacts"] = contacts;
  ReportJson preload;
  preload["equilibrium"] = grasp.preload.equilibrium;
  preload["min_margin"] = grasp.preload.min_margin;
  ReportJson forces = ReportJson::array();
  for (size_t i = 0; i < 3; ++i) {
    const auto& d = grasp.preload.direction[i];
    forces.push_back(
        {{"direction", {d.x(), d.y()}}, {"magnitude_over_grip", grasp.preload.magnitude[i] / grasp.grip_force}});
  }
  preload["forces"] = forces;
  preload["grip_force_engine"] = grasp.grip_force;
  j["preload"] = preload;
  j["protocol"] = ProtocolJson(params, run.engine);
  ReportJson per = ReportJson::array();
  const size_t first = params.undisturbed_run ? 1 : 0;
  for (size_t k = 0; k < dirs.size(); ++k) {
    const auto& o = r.runs[first + k];
    ReportJson e;
    e["direction"] = {dirs[k].x(), dirs[k].y(), dirs[k].z()};
    e["held"] = o.held;
    e["contact_kept"] = o.contact_kept;
    e["max_displacement"] = o.max_displacement / L;
    e["max_rotation_deg"] = o.max_rotation * deg;
    if (!run.trial.breaking.empty()) e["breaking_magnitude"] = run.trial.breaking[k];
    per.push_back(e);
  }
  j["per_direction"] = per;
  return j;
}

std::string RunSummary(const SimObject& object, const SimulateRun& run, const std::array<double, 3>& s, double mu,
                       const ProtocolParams& params, const std::vector<Eigen::Vector3d>& dirs, bool sweep) {
  const GraspSetup& grasp = run.grasp;
  const TrialResult& r = run.trial;
  std::string out = Printf("%s, mu %g, contacts %g,%g,%g (engine %s %s)\n", object.object.name.c_str(), mu, s[0], s[1],
                           s[2], run.engine.name.c_str(), run.engine.version.c_str());
  out += Printf("analytic: %s (mu* %.6g); preload %s, smallest force margin %.4f F\n",
                grasp.analytic_fc ? "force closure" : "not force closure", grasp.critical_mu,
                grasp.preload.equilibrium ? "in equilibrium" : "along the normals (no equilibrium)",
                grasp.preload.min_margin);
  const double limit = params.max_displacement / object.length_scale;  // object units
  out += Printf(
      "simulation: %s, %d/%d directions held at %g F%s; max displacement %.4g object units, max rotation "
      "%.3g deg\n",
      r.held ? "HELD" : "NOT HELD", r.held_directions, r.directions, params.magnitude,
      r.undisturbed_held ? "" : " (fails undisturbed)", r.max_displacement, r.max_rotation_deg);
  out += Printf(
      "held: displacement <= %.4g object units (%g engine units; one engine unit is %.4g object units), "
      "rotation <= %g deg, every finger touching; object units are the object file's (pixels for a "
      "silhouette)\n",
      limit, params.max_displacement, 1.0 / object.length_scale, params.max_rotation_deg);
  // Each failed run by name, with its margin to each threshold (limit - value:
  // negative is past it). Runs that failed exactly as the undisturbed one
  // (the grasp lost in the settle, before any disturbance) share its line.
  const size_t first = params.undisturbed_run ? 1 : 0;
  const auto margins = [&](const RunOutcome& o) {
    const double d = o.max_displacement / object.length_scale, rot = o.max_rotation * 180.0 / std::numbers::pi;
    return Printf("displacement %.4g object units (margin %+.4g), rotation %.3g deg (margin %+.3g)%s", d, limit - d,
                  rot, params.max_rotation_deg - rot, o.contact_kept ? "" : ", a finger lost contact");
  };
  const bool settle_lost = first == 1 && !r.runs.empty() && !r.runs[0].held;
  int as_undisturbed = 0;
  for (size_t k = 0; k < r.runs.size(); ++k) {
    const RunOutcome& o = r.runs[k];
    if (o.held) continue;
    if (k < first) {
      out += "  failed undisturbed: " + margins(o) + "\n";
      continue;
    }
    if (settle_lost && margins(o) == margins(r.runs[0])) {
      ++as_undisturbed;
      continue;
    }
    const Eigen::Vector3d& d = dirs[k - first];
    out +=
        Printf("  failed direction %zu (%.3f, %.3f, %.3f): ", k - first + 1, d.x(), d.y(), d.z()) + margins(o) + "\n";
  }
  if (as_undisturbed > 0) {
    out += Printf("  failed %d direction%s exactly as the undisturbed run: the grasp was lost before the disturbance\n",
                  as_undisturbed, as_undisturbed == 1 ? "" : "s");
  }
  if (sweep) {
    out += Printf("%-28s %-5s %s\n", "direction (fx, fy, tau/rho)", "held", "breaking magnitude / F");
    for (size_t k = 0; k < dirs.size(); ++k) {
      out += Printf("(%6.3f, %6.3f, %6.3f)        %-5s %.4g\n", dirs[k].x(), dirs[k].y(), dirs[k].z(),
                    r.runs[first + k].held ? "yes" : "no", r.breaking[k]);
    }
  }
  return out;
}

}  // namespace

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

SimulateReport RunSimulateReport(const std::vector<const Engine*>& engines, const Object& object,
                                 const std::string& object_path, const std::array<double, 3>& s, double mu,
                                 const ProtocolParams& params, std::optional<BreakingSweep> sweep, bool trace) {
  if (engines.empty()) throw InputError("simulate: no engine");
  SimulateReport report;
  report.object = PrepareObject(object);
  const auto dirs = DisturbanceDirections(params.directions);
  std::vector<ReportJson> runs;
  for (const Engine* engine : engines) {
    SimulateRun run;
    run.engine = engine->Info();
    run.grasp = PrepareGrasp(report.object, s, mu, params, run.engine.polygon_skin);
    if (trace) {
      const TracingEngine traced(*engine);
      run.trial = RunTrial(traced, report.object, run.grasp, params, sweep);
      for (auto& file : RenderTrialTrace(report.object, run.grasp, params, run.trial, traced.worlds(), run.engine.name,
                                         engines.size() > 1 ? run.engine.name + "/" : "")) {
        report.trace_files.push_back(std::move(file));
      }
    } else {
      run.trial = RunTrial(*engine, report.object, run.grasp, params, sweep);
    }
    runs.push_back(RunJson(report.object, run, object_path, mu, params, dirs));
    report.summary += RunSummary(report.object, run, s, mu, params, dirs, sweep.has_value());
    report.runs.push_back(std::move(run));
  }
  report.held = true;
  for (const auto& run : report.runs) {
    report.held = report.held && run.trial.held;
    report.agree = report.agree && run.trial.held == report.runs[0].trial.held;
  }
  if (engines.size() == 1) {
    report.json = DumpReportJson(runs[0]);
    return report;
  }
  ReportJson held_by_engine;
  std::vector<std::string> names;
  std::string verdicts;
  for (const auto& run : report.runs) {
    const std::string& name = run.engine.name;
    held_by_engine[name] = run.trial.held;
    verdicts += (names.empty() ? "" : ", ") + name + (run.trial.held ? " held" : " not held");
    names.push_back(name);
  }
  ReportJson j;
  j["engine"] = EngineListText(names);
  j["held"] = report.held;
  j["agree"] = report.agree;
  j["held_by_engine"] = held_by_engine;
  j["analytic_fc"] = report.runs[0].grasp.analytic_fc;
  j["runs"] = runs;
  report.json = DumpReportJson(j);
  report.summary += Printf("engines %s: %s\n", report.agree ? "agree" : "DISAGREE", verdicts.c_str());
  return report;
}

}  // namespace trigrasp::sim
