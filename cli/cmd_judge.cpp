/// `trigrasp judge`: the checks that the physics judge itself is right,
/// written as a Markdown report and JSON.

#include "commands.hpp"
#include "input.hpp"
#include "judge_options.hpp"
#include "progress.hpp"
#include "sim_output.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/planner/text.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>

namespace trigrasp::cli {
namespace {

struct JudgeArgs {
  std::string out_dir = "results/judge";
  std::string objects_dir = "scenarios/objects";
  std::vector<std::string> objects;
  unsigned long long seed = 1;
  int threads = 0;
  long long triples = 100;
  long long threshold_triples = 25;
  long long vertex_triples = 40;
  std::string engine = "box2d";
};

std::string Ci(long long k, long long n) {
  const auto [lo, hi] = sim::WilsonInterval(k, n);
  return "[" + Fixed(lo, 3) + ", " + Fixed(hi, 3) + "]";
}

SimJson TrialJson(const sim::LabelledTrial& t) {
  SimJson j;
  j["object"] = t.object;
  j["s"] = {t.s[0], t.s[1], t.s[2]};
  j["mu"] = t.mu;
  j["analytic_fc"] = t.analytic_fc;
  j["critical_mu"] = std::isfinite(t.critical_mu) ? SimJson(t.critical_mu) : SimJson(nullptr);
  j["margin_deg"] = t.margin_deg;
  j["faceting_deg"] = t.faceting_deg;
  j["label"] = sim::LabelName(t.label);
  j["preload_equilibrium"] = t.preload_equilibrium;
  j["preload_margin"] = t.preload_margin;
  j["moved_out"] = t.moved_out;
  j["held"] = t.held;
  j["undisturbed_held"] = t.undisturbed_held;
  j["held_directions"] = t.held_directions;
  j["directions"] = t.directions;
  j["max_displacement"] = t.max_displacement;
  return j;
}

SimJson ConfusionJson(const sim::Confusion& c) {
  SimJson j;
  for (int l = 0; l < 4; ++l) {
    j[sim::LabelName(static_cast<sim::Label>(l))] = {{"held", c.held[static_cast<size_t>(l)]},
                                                      {"failed", c.failed[static_cast<size_t>(l)]}};
  }
  return j;
}

std::string ConfusionTable(const sim::Confusion& c) {
  std::string md = "| exact label | held | not held | total |\n|---|---:|---:|---:|\n";
  for (int l = 0; l < 4; ++l) {
    const long long h = c.held[static_cast<size_t>(l)];
    const long long f = c.failed[static_cast<size_t>(l)];
    md += std::string("| ") + sim::LabelName(static_cast<sim::Label>(l)) + " | " + std::to_string(h) + " | " +
          std::to_string(f) + " | " + std::to_string(h + f) + " |\n";
  }
  return md;
}

std::string TrialRow(const sim::LabelledTrial& t) {
  return "| " + t.object + " | " + Fixed(t.s[0], 3) + ", " + Fixed(t.s[1], 3) + ", " + Fixed(t.s[2], 3) + " | " + Fixed(t.mu, 3) +
         " | " + (std::isfinite(t.critical_mu) ? Fixed(t.critical_mu, 3) : std::string("inf")) + " | " +
         Fixed(t.margin_deg, 2) + " | " + Fixed(t.faceting_deg, 2) + " | " + Fixed(t.preload_margin, 4) + " | " +
         (t.undisturbed_held ? "yes" : "no") + " | " + std::to_string(t.held_directions) + "/" +
         std::to_string(t.directions) + " | " + (t.held ? "held" : "not held") + " |\n";
}

const char* kTrialHeader =
    "| object | s | mu | mu* | margin (deg) | faceting (deg) | preload margin / F | settles | dirs held | sim |\n"
    "|---|---|---:|---:|---:|---:|---:|---|---:|---|\n";

void RunJudge(const JudgeArgs& a) {
  const sim::JudgeConfig config = JudgeConfigFrom(a.seed, a.threads, a.triples, a.threshold_triples, a.vertex_triples);
  const std::vector<std::string> list = sim::ParseEngineList(a.engine);
  if (list.size() != 1) {
    throw InputError("--engine " + a.engine + ": judge checks one engine; cross-engine --engine " + a.engine +
                     " compares them");
  }
  const auto engine = sim::MakeEngine(list[0]);
  const sim::EngineInfo info = engine->Info();
  std::vector<Object> objects = sim::BuiltinJudgeObjects();
  const std::vector<std::string> files = a.objects.empty() ? CsvFilesIn(a.objects_dir) : a.objects;
  std::set<std::string> names;
  for (const auto& o : objects) names.insert(o.name);
  for (const auto& f : files) {
    Object o = LoadObject(f);
    o.name = std::filesystem::path(f).stem().string();
    if (names.insert(o.name).second) objects.push_back(std::move(o));
  }
  std::vector<sim::SimObject> prepared;
  for (const auto& o : objects) prepared.push_back(sim::PrepareObject(o));

  InterruptGuard guard;
  RunControl control;
  control.stop = &InterruptGuard::stop();
  ProgressBar bar_a("judge (a) disc");
  const sim::DiscTorqueCheck disc = sim::CheckDiscTorque(*engine, config.disc_sides, config.disc_mu, config.params);
  bar_a.Finish();
  ProgressBar bar_b("judge (b) random triples");
  control.progress = [&bar_b](long long d, long long t) { bar_b.Update(d, t); };
  const sim::RandomTriplesCheck random = sim::CheckRandomTriples(*engine, prepared, config, control);
  bar_b.Finish();
  ProgressBar bar_c("judge (c) friction threshold");
  control.progress = [&bar_c](long long d, long long t) { bar_c.Update(d, t); };
  const sim::ThresholdCheck threshold = sim::CheckFrictionThreshold(*engine, prepared, config, control);
  bar_c.Finish();
  ProgressBar bar_d("judge (d) vertex triples");
  control.progress = [&bar_d](long long d, long long t) { bar_d.Update(d, t); };
  const sim::RandomTriplesCheck vertex = sim::CheckRandomTriples(*engine, prepared, config, control, true);
  bar_d.Finish();
  const bool interrupted = InterruptGuard::interrupted();

  const size_t clear = static_cast<size_t>(sim::Label::kClearFc);
  const size_t notfc = static_cast<size_t>(sim::Label::kNotFc);
  const size_t undec = static_cast<size_t>(sim::Label::kUndecidable);
  const auto& cb = random.confusion;
  const long long n_clear = cb.held[clear] + cb.failed[clear];
  const long long n_notfc = cb.held[notfc] + cb.failed[notfc];

  SimJson j;
  j["seed"] = config.seed;
  j["engine"] = EngineJson(info);
  j["protocol"] = ProtocolJson(config.params, info);
  j["interrupted"] = interrupted;
  SimJson jc;
  jc["mu"] = config.mu;
  jc["triples_per_object"] = config.triples_per_object;
  jc["clear_margin_deg"] = config.clear_margin_deg;
  jc["threshold_triples_per_object"] = config.threshold_triples_per_object;
  jc["threshold_mu_range"] = {config.threshold_mu_min, config.threshold_mu_max};
  jc["vertex_triples_per_object"] = config.vertex_triples_per_object;
  jc["disc_sides"] = config.disc_sides;
  jc["disc_mu"] = config.disc_mu;
  jc["required_rate"] = config.required_rate;
  j["config"] = jc;
  SimJson jo = SimJson::array();
  for (const auto& o : prepared) jo.push_back(SimObjectJson(o, ""));
  j["objects"] = jo;
  j["a_disc_torque"] = {{"sides", disc.sides},
                        {"mu", disc.mu},
                        {"grip_force", disc.grip_force},
                        {"contact_radius", disc.contact_radius},
                        {"predicted_torque", disc.predicted_torque},
                        {"breaking_torque", {disc.breaking_torque[0], disc.breaking_torque[1]}},
                        {"ratio", {disc.ratio[0], disc.ratio[1]}},
                        {"tolerance", disc.tolerance},
                        {"pass", disc.pass}};
  SimJson jb;
  jb["confusion"] = ConfusionJson(cb);
  jb["labelled"] = random.trials.size();
  jb["held_rate_clear_fc"] = random.held_rate_clear_fc;
  jb["held_rate_clear_fc_ci95"] = {sim::WilsonInterval(cb.held[clear], n_clear).first, sim::WilsonInterval(cb.held[clear], n_clear).second};
  jb["failed_rate_not_fc"] = random.failed_rate_not_fc;
  jb["failed_rate_not_fc_ci95"] = {sim::WilsonInterval(cb.failed[notfc], n_notfc).first, sim::WilsonInterval(cb.failed[notfc], n_notfc).second};
  jb["pass"] = random.pass;
  SimJson tb = SimJson::array();
  for (const auto& t : random.trials) tb.push_back(TrialJson(t));
  jb["trials"] = tb;
  j["b_random_triples"] = jb;
  SimJson jt;
  jt["decided_double"] = threshold.decided_double;
  jt["held_double"] = threshold.held_double;
  jt["held_rate_double"] = threshold.held_rate_double;
  jt["decided_half"] = threshold.decided_half;
  jt["failed_half"] = threshold.failed_half;
  jt["failed_rate_half"] = threshold.failed_rate_half;
  jt["undecidable"] = threshold.undecidable;
  jt["pass"] = threshold.pass;
  SimJson tt = SimJson::array();
  for (size_t k = 0; k < threshold.at_double.size(); ++k) {
    tt.push_back({{"double", TrialJson(threshold.at_double[k])}, {"half", TrialJson(threshold.at_half[k])}});
  }
  jt["trials"] = tt;
  j["c_friction_threshold"] = jt;
  SimJson jd;
  jd["undecidable_random"] = cb.held[undec] + cb.failed[undec];
  jd["undecidable_threshold"] = threshold.undecidable;
  jd["vertex_confusion"] = ConfusionJson(vertex.confusion);
  jd["vertex_labelled"] = vertex.trials.size();
  SimJson tv = SimJson::array();
  for (const auto& t : vertex.trials) tv.push_back(TrialJson(t));
  jd["vertex_trials"] = tv;
  j["d_undecidable"] = jd;

  std::ostringstream md;
  md << "# Physics judge report\n\n";
  md << "Made by `trigrasp judge --out " << a.out_dir << " --seed " << config.seed << "` with engine " << info.name << " "
     << info.version << ". The output does not depend on the thread count." << (interrupted ? " **Interrupted: partial.**" : "")
     << "\n\n";
  md << "## Summary\n\n| check | result | pass |\n|---|---|---|\n";
  md << "| (a) disc breaking torque / 3 mu F R | +tau " << Fixed(disc.ratio[0], 3) << ", -tau " << Fixed(disc.ratio[1], 3)
     << " (within " << Fixed(100 * disc.tolerance, 0) << "%) | " << (disc.pass ? "yes" : "no") << " |\n";
  md << "| (b) held among clear-margin FC | " << cb.held[clear] << "/" << n_clear << " = " << Fixed(random.held_rate_clear_fc, 3)
     << " " << Ci(cb.held[clear], n_clear) << " | " << (random.held_rate_clear_fc >= config.required_rate ? "yes" : "no") << " |\n";
  md << "| (b) not held among non-FC | " << cb.failed[notfc] << "/" << n_notfc << " = " << Fixed(random.failed_rate_not_fc, 3)
     << " " << Ci(cb.failed[notfc], n_notfc) << " | " << (random.failed_rate_not_fc >= config.required_rate ? "yes" : "no")
     << " |\n";
  md << "| (c) held at 2 mu* | " << threshold.held_double << "/" << threshold.decided_double << " = "
     << Fixed(threshold.held_rate_double, 3) << " " << Ci(threshold.held_double, threshold.decided_double) << " | "
     << (threshold.held_rate_double >= config.required_rate ? "yes" : "no") << " |\n";
  md << "| (c) not held at mu*/2 | " << threshold.failed_half << "/" << threshold.decided_half << " = "
     << Fixed(threshold.failed_rate_half, 3) << " " << Ci(threshold.failed_half, threshold.decided_half) << " | "
     << (threshold.failed_rate_half >= config.required_rate ? "yes" : "no") << " |\n";
  md << "| (d) undecidable, left out | random " << cb.held[undec] + cb.failed[undec] << "/" << random.trials.size()
     << ", threshold " << threshold.undecidable << "/" << threshold.at_double.size() << ", vertex triples "
     << vertex.confusion.held[undec] + vertex.confusion.failed[undec] << "/" << vertex.trials.size() << " | - |\n\n";
  md << "Intervals are Wilson 95%. Labels: margin = atan(mu) - atan(mu*) at the simulated contacts; clear FC: margin >= "
     << Fixed(config.clear_margin_deg, 1) << " deg; undecidable: |margin| < local faceting (half the exterior angle at a "
        "vertex the finger touches). See docs/protocol.md.\n\n";
  md << "## Parameters\n\nseed " << config.seed << "; objects:";
  for (const auto& o : prepared) md << " " << o.object.name << " (" << o.object.size() << " samples, " << o.pieces.size() << " pieces)";
  md << ".\n\n```json\n" << ProtocolJson(config.params, info).dump(2) << "\n" << jc.dump(2) << "\n```\n\n";
  md << "## (a) Disc torque\n\n" << disc.sides << "-sided disc, mu " << disc.mu << ", fingers at 120 degrees; F = "
     << Fixed(disc.grip_force, 4) << ", R = " << Fixed(disc.contact_radius, 4) << " (face + skin), predicted 3 mu F R = "
     << Fixed(disc.predicted_torque, 4) << "; breaking torque +tau " << Fixed(disc.breaking_torque[0], 4) << ", -tau "
     << Fixed(disc.breaking_torque[1], 4) << " (engine units).\n\n";
  md << "## (b) Random triples at mu " << config.mu << " (" << random.trials.size() << " labelled)\n\n" << ConfusionTable(cb) << "\n";
  md << "Misjudged (clear FC not held, non-FC held) and every marginal FC:\n\n" << kTrialHeader;
  for (const auto& t : random.trials) {
    if ((t.label == sim::Label::kClearFc && !t.held) || (t.label == sim::Label::kNotFc && t.held) ||
        t.label == sim::Label::kMarginalFc) {
      md << TrialRow(t);
    }
  }
  {
    // What the misjudged and marginal trials have in common: their preload's force margin.
    double fail_max = 0.0, held_min = 1e300, fail_margin_max = -1e300;
    long long fails = 0, helds = 0, settle_fails = 0;
    for (const auto& t : random.trials) {
      if (t.label != sim::Label::kMarginalFc) continue;
      if (t.held) {
        ++helds;
        held_min = std::min(held_min, t.preload_margin);
      } else {
        ++fails;
        settle_fails += t.undisturbed_held ? 0 : 1;
        fail_max = std::max(fail_max, t.preload_margin);
        fail_margin_max = std::max(fail_margin_max, t.margin_deg);
      }
    }
    md << "\nMarginal FC: " << helds << " held, " << fails << " not held (" << settle_fails
       << " of them already while settling).";
    if (fails > 0) {
      md << " Every marginal FC not held has a friction margin of at most " << Fixed(fail_margin_max, 2)
         << " deg and a preload force margin of at most " << Fixed(fail_max, 4) << " F";
      if (helds > 0) md << " (the held ones: from " << Fixed(held_min, 4) << " F)";
      md << ", against a disturbance of " << Fixed(config.params.magnitude, 3) << " F.";
    }
    md << "\n";
  }
  md << "\n## (c) Friction threshold (" << threshold.at_double.size() << " triples, mu* in [" << config.threshold_mu_min
     << ", " << config.threshold_mu_max << "])\n\n";
  md << "| friction | decided | held | not held |\n|---|---:|---:|---:|\n";
  md << "| 2 mu* | " << threshold.decided_double << " | " << threshold.held_double << " | "
     << threshold.decided_double - threshold.held_double << " |\n";
  md << "| mu*/2 | " << threshold.decided_half << " | " << threshold.decided_half - threshold.failed_half << " | "
     << threshold.failed_half << " |\n\n";
  md << "Misses:\n\n" << kTrialHeader;
  for (size_t k = 0; k < threshold.at_double.size(); ++k) {
    const auto& d = threshold.at_double[k];
    const auto& h = threshold.at_half[k];
    if (d.label != sim::Label::kUndecidable && !d.held) md << TrialRow(d);
    if (h.label != sim::Label::kUndecidable && h.held) md << TrialRow(h);
  }
  md << "\n## (d) Contacts at polygon vertices (" << vertex.trials.size() << " triples at mu " << config.mu << ")\n\n"
     << ConfusionTable(vertex.confusion) << "\nUndecidable trials:\n\n" << kTrialHeader;
  for (const auto& t : vertex.trials) {
    if (t.label == sim::Label::kUndecidable) md << TrialRow(t);
  }
  for (const auto& t : random.trials) {
    if (t.label == sim::Label::kUndecidable) md << TrialRow(t);
  }

  const std::filesystem::path out(a.out_dir);
  WriteFileAtomic((out / "judge.json").string(), DumpSimJson(j));
  WriteFileAtomic((out / "judge.md").string(), md.str());
  std::printf("(a) disc torque ratio %.3f / %.3f: %s\n", disc.ratio[0], disc.ratio[1], disc.pass ? "pass" : "FAIL");
  std::printf("(b) clear FC held %lld/%lld, non-FC failed %lld/%lld: %s\n", cb.held[clear], n_clear, cb.failed[notfc],
              n_notfc, random.pass ? "pass" : "FAIL");
  std::printf("(c) held at 2mu* %lld/%lld, failed at mu*/2 %lld/%lld: %s\n", threshold.held_double,
              threshold.decided_double, threshold.failed_half, threshold.decided_half, threshold.pass ? "pass" : "FAIL");
  std::printf("(d) undecidable: random %lld, threshold %lld, vertex triples %lld of %zu\n", cb.held[undec] + cb.failed[undec],
              threshold.undecidable, vertex.confusion.held[undec] + vertex.confusion.failed[undec], vertex.trials.size());
  std::printf("report: %s\n", (out / "judge.md").string().c_str());
  if (interrupted) {
    ExitInterrupted("the report holds the trials that finished and says it is partial: " + (out / "judge.md").string());
  }
}

}  // namespace

void RegisterJudge(CLI::App& app) {
  auto args = std::make_shared<JudgeArgs>();
  CLI::App* cmd = app.add_subcommand("judge", "Check the physics judge against theory; write results/judge/");
  cmd->add_option("--out", args->out_dir, "Output directory");
  cmd->add_option("--objects", args->objects, "Object CSV files (default: built-in objects + --objects-dir)");
  cmd->add_option("--objects-dir", args->objects_dir, "Directory of scenario object CSVs, used when present");
  cmd->add_option("--seed", args->seed, "Run seed");
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)");
  cmd->add_option("--triples", args->triples, "(b) random triples per object");
  cmd->add_option("--threshold-triples", args->threshold_triples, "(c) triples per object");
  cmd->add_option("--vertex-triples", args->vertex_triples, "(d) vertex triples per object");
  cmd->add_option("--engine", args->engine, "Physics engine (one name: box2d or bullet)");
  cmd->callback([args]() { RunJudge(*args); });
}

}  // namespace trigrasp::cli
