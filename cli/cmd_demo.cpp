// `trigrasp demo`: the main job on the embedded default scenario. Plans the
// paper's Example 1 (ellipse40) and an Example-2-like irregular object
// (blob223, built in from the committed generator), prints Table I beside
// the paper's published regions, then validates the best grasp of each in
// every compiled engine and prints Table II.

#include "commands.hpp"
#include "progress.hpp"

#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/validation.hpp"
#include "trigrasp/planner/text.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace trigrasp::cli {
namespace {

struct DemoArgs {
  long long trials = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string engine;  // empty: every compiled engine
};

// The regions the paper publishes (Section IV), 1-based and inclusive.
struct PaperGrasp {
  const char* object;
  const char* cell;
  const char* regions;
};
constexpr PaperGrasp kPaper[] = {
    {"ellipse40", "i=[12..18] j=[4..10]", "I=[12, 18] J=[4, 10] K=[31]"},
    {"ellipse40", "i=[24..30] j=[12..18]", "I=[24, 29] J=[13, 18] K=[39, 3]"},
    {"blob223", "i=[110..130] j=[39..49]", "I=[115, 130] J=[39, 53] K=[154, 168] (paper's object)"},
    {"blob223", "i=[110..130] j=[162..175]", "I=[110, 126] J=[162, 175] K=[94, 108] (paper's object)"},
};

std::string Run(const CyclicInterval& r, int n) {
  if (r.count == 1) return "[" + std::to_string(r.first + 1) + "]";
  return "[" + std::to_string(r.first + 1) + ".." + std::to_string(r.last(n) + 1) + "]";
}

void RunDemo(const DemoArgs& a) {
  if (a.trials < 1) throw InputError("--trials " + std::to_string(a.trials) + " must be at least 1");
  if (a.threads < 0) throw InputError("--threads " + std::to_string(a.threads) + " must be >= 0 (0: all cores)");
  const std::vector<std::string> engines = a.engine.empty() ? sim::AvailableEngines() : sim::ParseEngineList(a.engine);
  std::vector<std::unique_ptr<sim::Engine>> made;
  for (const auto& e : engines) made.push_back(sim::MakeEngine(e));

  const double mu = 0.3;  // both examples of the paper use mu = 0.3
  std::vector<Object> objects;
  for (auto& s : MakeScenarioObjects()) {
    if (s.file == "ellipse40.csv" || s.file == "blob223.csv") objects.push_back(std::move(s.object));
  }

  // Each object planned by every method once; Table II validates each plan.
  struct Planned {
    const Object* object;
    Plan plan;
  };
  // Installed before planning, so that a Ctrl-C during it stops the run at
  // its first trial with the message (planning itself is not interruptible).
  InterruptGuard guard;
  std::vector<Planned> plans;
  const double quality = sim::QualityForMagnitude(sim::ProtocolParams{}.magnitude);
  for (const Object& o : objects) {
    for (const std::string& method : {std::string("paper"), std::string("optimal")}) {
      PlannerOptions options;
      options.with_partition = true;  // Table I shows the T_pn size for both
      // optimal plans with the margin the protocol's disturbance calls for;
      // paper stays the reproduction (plain force closure, the published regions).
      if (method == "optimal") options.min_quality = quality;
      plans.push_back({&o, MakeRegionPlanner(method)->Run(o, mu, options)});
    }
  }

  std::printf("Table I. Independent regions, mu = %.1f: \"paper\" is T_pn + Algorithm 2 (the reproduction), \"optimal\"\n"
              "the largest regions the sampled force-closure space allows with every |I|x|J|x|K| triple of Ferrari-Canny quality >= %g,\n"
              "the margin the disturbance of magnitude %g F calls for (paper: every triple force closure)\n\n",
              mu, quality, sim::ProtocolParams{}.magnitude);
  std::printf("%-10s %4s %5s %6s %-8s %-24s %2s  %-11s %-11s %-11s %8s %8s %9s %9s\n", "object", "N", "runs", "cells", "method",
              "cell (i x j)", "C", "I", "J", "K", "shortest", "verified", "arc", "plan (us)");
  for (const Planned& pl : plans) {
    const Object& o = *pl.object;
    const Partition& p = *pl.plan.partition;
    const double us = 1e6 * (pl.plan.method == "paper" ? pl.plan.timings.total : pl.plan.timings.regions);
    const int n = o.size();
    if (pl.plan.grasps.empty()) std::printf("%-10s %4d %5zu %6zu %-8s no verified grasp\n", o.name.c_str(), n, p.runs.size(), p.cells.size(), pl.plan.method.c_str());
    for (const auto& g : pl.plan.grasps) {
      std::string cell = "-";
      int c = 0;
      if (g.cell_index >= 0) {
        const Cell& x = p.cells[static_cast<size_t>(g.cell_index)];
        cell = "i=" + Run(x.i, n) + " j=" + Run(x.j, n);
        c = x.c;
      }
      // The shortest certified arc (positions; the fingers land on these arcs).
      const std::string arc =
          g.arcs_certified ? Fixed(std::min({g.arcs[0].length, g.arcs[1].length, g.arcs[2].length}), 2) : "none";
      std::printf("%-10s %4d %5zu %6zu %-8s %-24s %2s  %-11s %-11s %-11s %8d %8s %9s %9.0f\n", o.name.c_str(), n, p.runs.size(),
                  p.cells.size(), pl.plan.method.c_str(), cell.c_str(), c > 0 ? std::to_string(c).c_str() : "-",
                  FormatInterval(g.I, n).c_str(), FormatInterval(g.J, n).c_str(), FormatInterval(g.K, n).c_str(),
                  g.min_region, g.verified ? "yes" : "no", arc.c_str(), us);
    }
  }
  std::printf("(arc: the shortest certified arc in positions, where the fingers land: every contact on the polygon\n"
              " there, between samples too, keeps force closure)\n");
  std::printf("\nThe paper's published regions (Section IV):\n");
  for (const auto& pg : kPaper) std::printf("  %-10s %-26s %s\n", pg.object, pg.cell, pg.regions);
  std::printf("  (Example 2's 223-point object is not published; blob223 is a generated stand-in, so its regions differ.)\n");

  std::printf("\nTable II. Validation in physics: %lld trials per arm, seed %llu. \"regions\": each finger uniform by arc\n"
              "length on its certified arc (the polygon arc where every contact is certified); \"centres\": the region centres perturbed by the same spread.\n\n",
              a.trials, static_cast<unsigned long long>(a.seed));
  std::printf("%-10s %-8s %-7s %-8s %7s %9s %17s %12s %10s %9s\n", "object", "method", "engine", "arm", "trials", "held", "95% CI (Wilson)",
              "analytic FC", "agreement", "time (s)");
  for (const Planned& pl : plans) {
    const Object& o = *pl.object;
    const sim::SimObject so = sim::PrepareObject(o);
    for (size_t e = 0; e < made.size(); ++e) {
      sim::ValidationConfig config;
      config.mu = mu;
      config.trials = a.trials;
      config.seed = a.seed;
      config.threads = a.threads;
      ProgressBar bar("demo " + o.name + " " + pl.plan.method + " " + engines[e]);
      RunControl control;
      control.stop = &InterruptGuard::stop();
      control.progress = [&bar](long long done, long long total) { bar.Update(done, total); };
      const auto t0 = std::chrono::steady_clock::now();
      const sim::ValidationResult r = sim::RunValidation(*made[e], so, pl.plan, config, control);
      bar.Finish();
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!r.found) {
        std::printf("%-10s %-8s %-7s no verified grasp to validate\n", o.name.c_str(), pl.plan.method.c_str(), engines[e].c_str());
        continue;
      }
      auto row = [&](const char* arm, const sim::ArmSummary& s) {
        std::printf("%-10s %-8s %-7s %-8s %7lld %9.3f    [%.3f, %.3f] %12.3f %10.3f %9.1f\n", o.name.c_str(),
                    pl.plan.method.c_str(), engines[e].c_str(), arm, s.trials, s.held_rate, s.ci95.first, s.ci95.second, s.analytic_rate, s.agreement, secs);
      };
      row("regions", r.regions_summary);
      row("centres", r.baseline_summary);
      if (r.interrupted) {
        std::fflush(stdout);
        ExitInterrupted("the rows above hold the trials that finished");
      }
    }
  }
  std::printf("\nMore: trigrasp plan --svg, trigrasp validate --csv, trigrasp experiment scenarios/experiments/paper.toml\n");
}

}  // namespace

void RegisterDemo(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "The main job on the embedded default scenario: plan ellipse40 and blob223, validate in the engines, print paper-style tables");
  cmd->add_option("--trials", args->trials, "Trials per arm and engine")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Run seed")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)")->capture_default_str();
  cmd->add_option("--engine", args->engine, "Engines as a comma list (box2d,bullet); default: every compiled engine");
  cmd->callback([args] { RunDemo(*args); });
}

}  // namespace trigrasp::cli
