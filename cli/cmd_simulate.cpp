/// `trigrasp simulate`: one grasp in the physics engine, every disturbance
/// direction, with the analytic verdict at the same contacts.

#include "commands.hpp"
#include "input.hpp"
#include "sim_output.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/sim/directions.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/protocol.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

namespace trigrasp::cli {
namespace {

struct SimulateArgs {
  std::string object_path;
  std::string mu_text;
  std::string contacts_text;
  std::string json_path;
  std::string magnitude_text;
  std::string engine = "box2d";
  int directions = 26;
  bool sweep = false;
};

// One engine's run; writes --json only when @p write_json.
SimJson SimulateIn(const SimulateArgs& a, const std::string& engine_name, bool write_json) {
  const double mu = ParseMu(a.mu_text);
  const auto s = ParseContacts(a.contacts_text);
  sim::ProtocolParams params;
  params.directions = a.directions;
  if (!a.magnitude_text.empty()) {
    params.magnitude = ParseNumber("--magnitude", a.magnitude_text);
    if (!(params.magnitude > 0)) throw InputError("--magnitude '" + a.magnitude_text + "' must be greater than 0");
  }
  sim::CheckParams(params);
  const auto engine = sim::MakeEngine(engine_name);
  const sim::EngineInfo info = engine->Info();
  const sim::SimObject object = sim::PrepareObject(LoadObject(a.object_path));
  const sim::GraspSetup grasp = sim::PrepareGrasp(object, s, mu, params, info.polygon_skin);
  const sim::TrialResult r = sim::RunTrial(*engine, object, grasp, params);
  const auto dirs = sim::DisturbanceDirections(params.directions);
  std::vector<double> breaking;
  if (a.sweep) {
    for (const auto& d : dirs) breaking.push_back(sim::FindBreakingMagnitude(*engine, object, grasp, d, params));
  }

  const double deg = 180.0 / std::numbers::pi;
  const double L = object.length_scale;
  SimJson j;
  j["held"] = r.held;
  j["directions"] = r.directions;
  j["held_directions"] = r.held_directions;
  j["undisturbed_held"] = r.undisturbed_held;
  j["analytic_fc"] = grasp.analytic_fc;
  j["critical_mu"] = std::isfinite(grasp.critical_mu) ? SimJson(grasp.critical_mu) : SimJson(nullptr);
  j["max_displacement"] = r.max_displacement;
  j["max_rotation_deg"] = r.max_rotation_deg;
  j["mu"] = mu;
  j["engine"] = EngineJson(info);
  j["object"] = SimObjectJson(object, a.object_path);
  SimJson contacts = SimJson::array();
  for (const auto& g : grasp.geometry) {
    const Eigen::Vector2d p = g.p_engine / L + object.origin_object;
    contacts.push_back({{"s", g.s},
                        {"point", {p.x(), p.y()}},
                        {"normal_angle", std::atan2(g.normal_engine.y(), g.normal_engine.x())},
                        {"local_faceting_deg", g.local_faceting * deg},
                        {"moved_out_of_corner", g.moved_out}});
  }
  j["contacts"] = contacts;
  SimJson preload;
  preload["equilibrium"] = grasp.preload.equilibrium;
  preload["min_margin"] = grasp.preload.min_margin;
  SimJson forces = SimJson::array();
  for (int i = 0; i < 3; ++i) {
    const auto& d = grasp.preload.direction[static_cast<size_t>(i)];
    forces.push_back({{"direction", {d.x(), d.y()}}, {"magnitude_over_grip", grasp.preload.magnitude[static_cast<size_t>(i)] / grasp.grip_force}});
  }
  preload["forces"] = forces;
  preload["grip_force_engine"] = grasp.grip_force;
  j["preload"] = preload;
  j["protocol"] = ProtocolJson(params, info);
  SimJson per = SimJson::array();
  const size_t first = params.undisturbed_run ? 1 : 0;
  for (size_t k = 0; k < dirs.size(); ++k) {
    const auto& o = r.runs[first + k];
    SimJson e;
    e["direction"] = {dirs[k].x(), dirs[k].y(), dirs[k].z()};
    e["held"] = o.held;
    e["contact_kept"] = o.contact_kept;
    e["max_displacement"] = o.max_displacement / L;
    e["max_rotation_deg"] = o.max_rotation * deg;
    if (a.sweep) e["breaking_magnitude"] = breaking[k];
    per.push_back(e);
  }
  j["per_direction"] = per;

  if (write_json && !a.json_path.empty()) WriteFileAtomic(a.json_path, DumpSimJson(j));
  if (a.json_path != "-") {
    std::printf("%s, mu %g, contacts %g,%g,%g (engine %s %s)\n", object.object.name.c_str(), mu, s[0], s[1], s[2],
                info.name.c_str(), info.version.c_str());
    std::printf("analytic: %s (mu* %.6g); preload %s, smallest force margin %.4f F\n",
                grasp.analytic_fc ? "force closure" : "not force closure", grasp.critical_mu,
                grasp.preload.equilibrium ? "in equilibrium" : "along the normals (no equilibrium)",
                grasp.preload.min_margin);
    std::printf("simulation: %s, %d/%d directions held at %g F%s; max displacement %.4g, max rotation %.3g deg\n",
                r.held ? "HELD" : "NOT HELD", r.held_directions, r.directions, params.magnitude,
                r.undisturbed_held ? "" : " (fails undisturbed)", r.max_displacement, r.max_rotation_deg);
    if (a.sweep) {
      std::printf("%-28s %-5s %s\n", "direction (fx, fy, tau/rho)", "held", "breaking magnitude / F");
      for (size_t k = 0; k < dirs.size(); ++k) {
        std::printf("(%6.3f, %6.3f, %6.3f)        %-5s %.4g\n", dirs[k].x(), dirs[k].y(), dirs[k].z(),
                    r.runs[first + k].held ? "yes" : "no", breaking[k]);
      }
    }
  }
  return j;
}

// --engine with two or more engines (box2d,bullet): the same grasp in each,
// and whether they agree.
void RunSimulate(const SimulateArgs& a) {
  const std::vector<std::string> names = sim::ParseEngineList(a.engine);
  if (names.size() == 1) {
    SimulateIn(a, names[0], true);
    return;
  }
  std::vector<SimJson> runs;
  for (const auto& name : names) runs.push_back(SimulateIn(a, name, false));
  bool all_held = true, agree = true;
  SimJson held_by_engine;
  std::string verdicts;
  for (size_t e = 0; e < names.size(); ++e) {
    const bool h = runs[e]["held"].get<bool>();
    all_held = all_held && h;
    agree = agree && h == runs[0]["held"].get<bool>();
    held_by_engine[names[e]] = h;
    verdicts += (e == 0 ? "" : ", ") + names[e] + (h ? " held" : " not held");
  }
  SimJson j;
  j["engine"] = sim::EngineListText(names);
  j["held"] = all_held;
  j["agree"] = agree;
  j["held_by_engine"] = held_by_engine;
  j["analytic_fc"] = runs[0]["analytic_fc"];
  j["runs"] = runs;
  if (!a.json_path.empty()) WriteFileAtomic(a.json_path, DumpSimJson(j));
  if (a.json_path != "-") std::printf("engines %s: %s\n", agree ? "agree" : "DISAGREE", verdicts.c_str());
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one grasp against every disturbance direction");
  cmd->add_option("--object", args->object_path, "Object CSV file")->required();
  cmd->add_option("--mu", args->mu_text, "Friction coefficient (> 0)")->required();
  cmd->add_option("--contacts", args->contacts_text, "Boundary positions s1,s2,s3 in [1, N+1), 1-based")->required();
  cmd->add_option("--json", args->json_path, "Write JSON to PATH (- for stdout)");
  cmd->add_option("--magnitude", args->magnitude_text, "Disturbance magnitude relative to the grip force F (default 0.05)");
  cmd->add_option("--directions", args->directions, "Disturbance directions (>= 26)");
  cmd->add_option("--engine", args->engine, "Physics engine, or a comma list (box2d,bullet) to compare them");
  cmd->add_flag("--sweep", args->sweep, "Also find the breaking magnitude of every direction");
  cmd->callback([args]() { RunSimulate(*args); });
}

}  // namespace trigrasp::cli
