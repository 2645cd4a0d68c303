/// `trigrasp simulate`: one grasp in the physics engine, every disturbance
/// direction, with the analytic verdict at the same contacts
/// (sim::RunSimulateReport).

#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/simulate_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::cli {
namespace {

struct SimulateArgs {
  ObjectOption object;  // --object and its silhouette options
  std::string mu_text;
  std::string contacts_text;
  std::string json_path;
  std::string magnitude_text;
  std::string engine = "box2d";
  sim::ProtocolParams params;  // --directions; the rest the defaults
  bool sweep = false;
  int bisections = sim::kDefaultBisections;
  std::string trace_dir;
};

// --engine with two or more engines (box2d,bullet): the same grasp in each,
// and whether they agree.
void RunSimulate(const SimulateArgs& a) {
  const std::vector<std::string> names = sim::ParseEngineList(a.engine);
  const double mu = ParsePositiveNumber("--mu", a.mu_text);
  const auto s = sim::ParseContacts(a.contacts_text);
  const sim::ProtocolParams params = sim::WithMagnitudeOption(a.params, a.magnitude_text);
  const sim::EngineSet engines(names);
  const sim::SimulateReport report = sim::RunSimulateReport(
      engines.Pointers(), ReadObjectOption(a.object), a.object.path, s, mu, params,
      a.sweep ? std::optional<sim::BreakingSweep>(sim::BreakingSweep{a.bisections}) : std::nullopt,
      !a.trace_dir.empty());
  if (!a.json_path.empty()) WriteFileAtomic(a.json_path, report.json);
  if (!a.trace_dir.empty()) {
    std::vector<std::pair<std::string, std::string>> files;
    for (const auto& [name, text] : report.trace_files) files.emplace_back(a.trace_dir + "/" + name, text);
    WriteFilesAtomic(std::move(files));
  }
  if (a.json_path == "-") return;
  std::fputs(report.summary.c_str(), stdout);
  if (!a.trace_dir.empty()) {
    std::printf(
        "trace: %zu files in %s (per run NAME.csv, poses at every step, and NAME.svg, an animation a browser "
        "plays)\n",
        report.trace_files.size(), a.trace_dir.c_str());
  }
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one grasp against every disturbance direction");
  AddObjectMuOptions(cmd, args->object, args->mu_text, kPhysicsObjectMu);
  cmd->add_option("--contacts", args->contacts_text, "Boundary positions s1,s2,s3 in [1, N+1), 1-based")->required();
  cmd->add_option("--json", args->json_path, "Write JSON to PATH (- for stdout)");
  cmd->add_option("--magnitude", args->magnitude_text,
                  "Disturbance magnitude relative to the grip force F (default 0.05)");
  cmd->add_option("--directions", args->params.directions, "Disturbance directions (>= 26)");
  cmd->add_option("--engine", args->engine, "Physics engine, or a comma list (box2d,bullet) to compare them");
  CLI::Option* sweep = cmd->add_flag("--sweep", args->sweep, "Also find the breaking magnitude of every direction");
  cmd->add_option("--bisections", args->bisections,
                  "With --sweep: halvings of the bracket after the doubling from the magnitude (default 10; an "
                  "experiment's [sweep] bisections, to replay its trial)")
      ->check(CLI::Range(0, 30))
      ->needs(sweep);
  cmd->add_option("--trace", args->trace_dir,
                  "Write to DIR, for the undisturbed run and each direction, the poses at every step "
                  "(undisturbed.csv, direction-NN.csv) and an animation of the trial (the same names, .svg)");
  cmd->callback([args]() { RunSimulate(*args); });
}

}  // namespace trigrasp::cli
