/// `trigrasp cross-engine`: the judge's checks and validate runs in two
/// engines (default box2d and bullet), paired trial by trial; writes the
/// agreement, each engine's judge checks and every disagreement with the
/// `trigrasp simulate` line that replays it.

#include "commands.hpp"
#include "input.hpp"
#include "judge_options.hpp"
#include "progress.hpp"
#include "sim_output.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/sim/cross_engine.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/planner/text.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>

namespace trigrasp::cli {
namespace {

struct CrossArgs {
  std::string out_dir = "results/cross_engine";
  std::string objects_dir = "scenarios/objects";
  std::string engine = "box2d,bullet";
  std::vector<std::string> retired_engines;  // the old --engines A B
  unsigned long long seed = 1;
  int threads = 0;
  long long triples = 150;
  long long threshold_triples = 40;
  long long vertex_triples = 60;
  long long validate_trials = 100;
  double validate_mu = 0.5;
  std::string method = "optimal";
};

std::string Ci(long long k, long long n) {
  const auto [lo, hi] = sim::WilsonInterval(k, n);
  return "[" + Fixed(lo, 3) + ", " + Fixed(hi, 3) + "]";
}

std::string Replay(const sim::PairedTrial& t, int engine, const std::array<std::string, 2>& names) {
  return "trigrasp simulate --object " + t.object_file + " --mu " + RoundTrip(t.verdict[static_cast<size_t>(engine)].mu) +
         " --contacts " + RoundTrip(t.s[0]) + "," + RoundTrip(t.s[1]) + "," + RoundTrip(t.s[2]) + " --engine " +
         names[0] + "," + names[1];
}

SimJson AgreementJson(const sim::Agreement& a) {
  return {{"trials", a.trials},
          {"agree", a.agree},
          {"rate", a.rate},
          {"ci95", {sim::WilsonInterval(a.agree, a.trials).first, sim::WilsonInterval(a.agree, a.trials).second}},
          {"decidable", a.decidable},
          {"decidable_agree", a.decidable_agree},
          {"decidable_rate", a.decidable_rate}};
}

SimJson VerdictJson(const sim::EngineVerdict& v) {
  return {{"held", v.held},
          {"undisturbed_held", v.undisturbed_held},
          {"held_directions", v.held_directions},
          {"directions", v.directions},
          {"max_displacement", v.max_displacement},
          {"mu", v.mu}};
}

SimJson JudgeJson(const sim::EngineJudge& j) {
  const size_t clear = static_cast<size_t>(sim::Label::kClearFc);
  const size_t notfc = static_cast<size_t>(sim::Label::kNotFc);
  const size_t undec = static_cast<size_t>(sim::Label::kUndecidable);
  const auto& cb = j.random.confusion;
  SimJson o;
  o["engine"] = j.engine;
  o["version"] = j.version;
  o["polygon_skin"] = j.polygon_skin;
  o["a_disc_torque"] = {{"predicted_torque", j.disc.predicted_torque},
                        {"breaking_torque", {j.disc.breaking_torque[0], j.disc.breaking_torque[1]}},
                        {"ratio", {j.disc.ratio[0], j.disc.ratio[1]}},
                        {"pass", j.disc.pass}};
  o["b_random_triples"] = {{"labelled", j.random.trials.size()},
                           {"clear_fc_held", cb.held[clear]},
                           {"clear_fc", cb.held[clear] + cb.failed[clear]},
                           {"held_rate_clear_fc", j.random.held_rate_clear_fc},
                           {"not_fc_failed", cb.failed[notfc]},
                           {"not_fc", cb.held[notfc] + cb.failed[notfc]},
                           {"failed_rate_not_fc", j.random.failed_rate_not_fc},
                           {"undecidable", cb.held[undec] + cb.failed[undec]},
                           {"pass", j.random.pass}};
  o["c_friction_threshold"] = {{"held_double", j.threshold.held_double},
                               {"decided_double", j.threshold.decided_double},
                               {"held_rate_double", j.threshold.held_rate_double},
                               {"failed_half", j.threshold.failed_half},
                               {"decided_half", j.threshold.decided_half},
                               {"failed_rate_half", j.threshold.failed_rate_half},
                               {"undecidable", j.threshold.undecidable},
                               {"pass", j.threshold.pass}};
  o["d_vertex_triples"] = {{"labelled", j.vertex.trials.size()},
                           {"undecidable", j.vertex.confusion.held[undec] + j.vertex.confusion.failed[undec]}};
  return o;
}

// One pair of engines, written to @p out_dir.
void RunCrossEnginePair(const CrossArgs& a, const std::array<std::string, 2>& pair, const std::string& out_dir) {
  const sim::JudgeConfig config = JudgeConfigFrom(a.seed, a.threads, a.triples, a.threshold_triples, a.vertex_triples);
  CheckCount("--validate-trials", a.validate_trials, 0, sim::kMaxTrials);
  if (!(a.validate_mu > 0) || !std::isfinite(a.validate_mu)) {
    throw InputError("--validate-mu " + RoundTrip(a.validate_mu) + " must be finite and > 0");
  }
  const std::array<std::unique_ptr<sim::Engine>, 2> engines = {sim::MakeEngine(pair[0]), sim::MakeEngine(pair[1])};
  const std::array<sim::EngineInfo, 2> info = {engines[0]->Info(), engines[1]->Info()};
  const std::array<std::string, 2> names = {info[0].name, info[1].name};
  const std::filesystem::path out(out_dir);

  // The judge's objects, written out so every listed trial can be replayed
  // from a file, then the scenario objects by their own paths.
  // They are written with the report, so a bad scenario object leaves no output.
  std::vector<Object> objects = sim::BuiltinJudgeObjects();
  std::vector<std::string> files;
  for (const auto& o : objects) files.push_back((out / "objects" / (o.name + ".csv")).string());
  const size_t builtin_objects = objects.size();
  const std::vector<std::string> scenario_files = CsvFilesIn(a.objects_dir);
  std::set<std::string> seen;
  for (const auto& o : objects) seen.insert(o.name);
  for (const auto& f : scenario_files) {
    Object o = LoadObject(f);
    o.name = std::filesystem::path(f).stem().string();
    if (!seen.insert(o.name).second) o.name = "scenario_" + o.name;  // e.g. the paper's ellipse is both
    objects.push_back(std::move(o));
    files.push_back(f);
  }
  std::map<std::string, std::string> file_of;
  std::vector<sim::SimObject> prepared;
  for (size_t k = 0; k < objects.size(); ++k) {
    file_of[objects[k].name] = files[k];
    prepared.push_back(sim::PrepareObject(objects[k]));
  }

  InterruptGuard guard;
  RunControl control;
  control.stop = &InterruptGuard::stop();
  // The judge's trials drawn once with the larger skin: both engines get
  // the same contacts and mu, and the first engine's lists are those of
  // `trigrasp judge` when it is the one with that skin.
  const double draw_skin = std::max(info[0].polygon_skin, info[1].polygon_skin);
  const std::vector<sim::LabelledWork> work = sim::DrawLabelledWork(prepared, config, draw_skin);
  ProgressBar bar("cross-engine: judge trials in both engines");
  control.progress = [&bar](long long d, long long t) { bar.Update(d, t); };
  sim::CrossJudge cross = sim::RunCrossJudge({engines[0].get(), engines[1].get()}, prepared, config, work, control);
  bar.Finish();
  const std::array<sim::EngineJudge, 2>& judge = cross.judge;
  std::vector<std::vector<sim::ValidationResult>> validation(2);
  // One plan per object, validated in both engines.
  std::vector<Plan> plans;
  if (a.validate_trials > 0) {
    PlannerOptions plan_options;
    plan_options.max_grasps = 1;
    for (const auto& o : prepared) plans.push_back(MakeRegionPlanner(a.method)->Run(o.object, a.validate_mu, plan_options));
  }
  for (int e = 0; e < 2; ++e) {
    for (size_t k = 0; k < prepared.size(); ++k) {
      const auto& o = prepared[k];
      ProgressBar vbar("cross-engine: validate " + o.object.name + " in " + names[static_cast<size_t>(e)]);
      control.progress = [&vbar](long long d, long long t) { vbar.Update(d, t); };
      sim::ValidationConfig vc;
      vc.mu = a.validate_mu;
      vc.trials = a.validate_trials;
      vc.seed = a.seed;
      vc.threads = a.threads;
      validation[static_cast<size_t>(e)].push_back(
          a.validate_trials > 0 ? sim::RunValidation(*engines[static_cast<size_t>(e)], o, plans[k], vc, control)
                                : sim::ValidationResult{});
      vbar.Finish();
    }
  }
  const bool interrupted = InterruptGuard::interrupted();

  long long unpaired = 0;
  std::vector<sim::PairedTrial>& labelled = cross.labelled;
  std::vector<sim::PairedTrial>& vertex = cross.vertex;
  std::vector<sim::PairedTrial> validate;
  std::vector<std::string> no_grasp;
  for (size_t k = 0; k < prepared.size(); ++k) {
    if (!validation[0][k].found || !validation[1][k].found) {
      if (a.validate_trials > 0) no_grasp.push_back(prepared[k].object.name);
      continue;
    }
    auto p = sim::PairValidation(prepared[k].object.name, a.validate_mu, validation[0][k], validation[1][k], unpaired);
    validate.insert(validate.end(), p.begin(), p.end());
  }
  std::map<std::string, double> threshold_of;
  for (const auto& o : prepared) threshold_of[o.object.name] = config.params.max_displacement / o.length_scale;
  for (auto* list : {&labelled, &vertex, &validate}) {
    for (auto& t : *list) {
      t.object_file = file_of[t.object];
      t.explanation = sim::ExplainDisagreement(t, names, threshold_of[t.object]);
    }
  }
  const sim::Agreement ag_labelled = sim::ComputeAgreement(labelled);
  const sim::Agreement ag_vertex = sim::ComputeAgreement(vertex);
  const sim::Agreement ag_validate = sim::ComputeAgreement(validate);

  // JSON: everything; Markdown: the summary and the disagreements; CSV: all pairs.
  SimJson j;
  j["seed"] = config.seed;
  j["engines"] = {EngineJson(info[0]), EngineJson(info[1])};
  j["protocol"] = ProtocolJson(config.params, info[0]);
  j["interrupted"] = interrupted;
  j["config"] = {{"mu", config.mu},
                 {"triples_per_object", config.triples_per_object},
                 {"threshold_triples_per_object", config.threshold_triples_per_object},
                 {"vertex_triples_per_object", config.vertex_triples_per_object},
                 {"clear_margin_deg", config.clear_margin_deg},
                 {"validate_trials_per_arm", a.validate_trials},
                 {"validate_mu", a.validate_mu},
                 {"method", a.method}};
  SimJson jo = SimJson::array();
  for (size_t k = 0; k < prepared.size(); ++k) jo.push_back(SimObjectJson(prepared[k], files[k]));
  j["objects"] = jo;
  j["judge"] = {JudgeJson(judge[0]), JudgeJson(judge[1])};
  j["agreement"] = {{"labelled", AgreementJson(ag_labelled)},
                    {"vertex", AgreementJson(ag_vertex)},
                    {"validate", AgreementJson(ag_validate)},
                    {"unpaired", unpaired},
                    {"validate_without_grasp", no_grasp}};
  SimJson jd = SimJson::array();
  std::string csv = "set,object,s1,s2,s3,mu_" + names[0] + ",mu_" + names[1] + ",analytic_fc,label,margin_deg,faceting_deg,held_" +
                    names[0] + ",held_" + names[1] + ",dirs_" + names[0] + ",dirs_" + names[1] + ",agree\n";
  std::vector<const sim::PairedTrial*> disagreements;
  for (const auto* list : {&labelled, &vertex, &validate}) {
    for (const auto& t : *list) {
      csv += t.set + "," + t.object + "," + RoundTrip(t.s[0]) + "," + RoundTrip(t.s[1]) + "," + RoundTrip(t.s[2]) + "," + RoundTrip(t.verdict[0].mu) +
             "," + RoundTrip(t.verdict[1].mu) + "," + (t.analytic_fc ? "1" : "0") + "," + t.label + "," + Fixed(t.margin_deg, 3) +
             "," + Fixed(t.faceting_deg, 3) + "," + (t.verdict[0].held ? "1" : "0") + "," + (t.verdict[1].held ? "1" : "0") +
             "," + std::to_string(t.verdict[0].held_directions) + "," + std::to_string(t.verdict[1].held_directions) +
             "," + (t.agree ? "1" : "0") + "\n";
      if (t.agree) continue;
      disagreements.push_back(&t);
      jd.push_back({{"set", t.set},
                    {"object", t.object},
                    {"object_file", t.object_file},
                    {"s", {t.s[0], t.s[1], t.s[2]}},
                    {"analytic_fc", t.analytic_fc},
                    {"label", t.label},
                    {"margin_deg", t.margin_deg},
                    {"faceting_deg", t.faceting_deg},
                    {names[0], VerdictJson(t.verdict[0])},
                    {names[1], VerdictJson(t.verdict[1])},
                    {"explanation", t.explanation},
                    {"replay", Replay(t, 0, names)}});
    }
  }
  j["disagreements"] = jd;

  auto judge_rows = [&](std::ostringstream& md) {
    const size_t clear = static_cast<size_t>(sim::Label::kClearFc);
    const size_t notfc = static_cast<size_t>(sim::Label::kNotFc);
    md << "| check | " << names[0] << " " << info[0].version << " | " << names[1] << " " << info[1].version
       << " |\n|---|---|---|\n";
    md << "| (a) disc breaking torque / 3 mu F R (+tau, -tau; within 10%) |";
    for (const auto& x : judge) md << " " << Fixed(x.disc.ratio[0], 3) << ", " << Fixed(x.disc.ratio[1], 3) << (x.disc.pass ? " pass" : " FAIL") << " |";
    md << "\n| (b) held among clear-margin force closure (>= 95%) |";
    for (const auto& x : judge) {
      const auto& c = x.random.confusion;
      md << " " << c.held[clear] << "/" << c.held[clear] + c.failed[clear] << " = " << Fixed(x.random.held_rate_clear_fc, 3) << " "
         << Ci(c.held[clear], c.held[clear] + c.failed[clear]) << " |";
    }
    md << "\n| (b) not held among not force closure (>= 95%) |";
    for (const auto& x : judge) {
      const auto& c = x.random.confusion;
      md << " " << c.failed[notfc] << "/" << c.held[notfc] + c.failed[notfc] << " = " << Fixed(x.random.failed_rate_not_fc, 3) << " "
         << Ci(c.failed[notfc], c.held[notfc] + c.failed[notfc]) << " |";
    }
    md << "\n| (c) held at 2 mu* (>= 95%) |";
    for (const auto& x : judge) {
      md << " " << x.threshold.held_double << "/" << x.threshold.decided_double << " = " << Fixed(x.threshold.held_rate_double, 3) << " |";
    }
    md << "\n| (c) not held at mu*/2 (>= 95%) |";
    for (const auto& x : judge) {
      md << " " << x.threshold.failed_half << "/" << x.threshold.decided_half << " = " << Fixed(x.threshold.failed_rate_half, 3) << " |";
    }
    md << "\n| judge checks pass |";
    for (const auto& x : judge) md << " " << (x.disc.pass && x.random.pass && x.threshold.pass ? "yes" : "no") << " |";
    md << "\n\n";
  };
  auto agreement_row = [&](std::ostringstream& md, const char* what, const sim::Agreement& g) {
    md << "| " << what << " | " << g.agree << "/" << g.trials << " = " << Fixed(g.rate, 3) << " " << Ci(g.agree, g.trials) << " | "
       << g.decidable_agree << "/" << g.decidable << " = " << Fixed(g.decidable_rate, 3) << " |\n";
  };

  std::ostringstream md;
  md << "# Cross-engine report: " << names[0] << " " << info[0].version << " vs " << names[1] << " " << info[1].version
     << "\n\n";
  md << "Made by `trigrasp cross-engine --out " << a.out_dir << (a.engine == CrossArgs{}.engine ? "" : " --engine " + a.engine)
     << " --seed " << config.seed << " --triples " << a.triples
     << " --threshold-triples " << a.threshold_triples << " --vertex-triples " << a.vertex_triples
     << " --validate-trials " << a.validate_trials << "`. Same protocol, same objects, same contacts in both engines; "
        "the output does not depend on the thread count."
     << (interrupted ? " **Interrupted: partial.**" : "") << "\n\n";
  md << "## Agreement (held / not held, same verdict)\n\n| trials | all | decidable only |\n|---|---|---|\n";
  agreement_row(md, "judge's labelled set: random triples + friction threshold pairs", ag_labelled);
  agreement_row(md, "triples with every contact at a polygon vertex", ag_vertex);
  agreement_row(md, "validate runs (regions + baseline arms) of every object", ag_validate);
  md << "\nJudge trials are drawn once (skin " << draw_skin << " for the finger-spacing test and mu*) and run in both "
        "engines, each with its own skin; validate trials are paired by arm and index when both engines drew the same "
        "contacts (unpaired: " << unpaired << "). Intervals are Wilson 95%. "
     << "Decidable only leaves out trials whose friction margin is smaller than the local faceting (judge label "
        "`undecidable`): there the contact normal depends on how each engine rounds the vertex.";
  if (!no_grasp.empty()) {
    md << " Objects without a verified grasp at mu " << a.validate_mu << " (nothing to validate):";
    for (const auto& n : no_grasp) md << " " << n;
    md << ".";
  }
  md << "\n\n## The judge's checks in each engine\n\n";
  judge_rows(md);
  md << "## Disagreements (" << disagreements.size() << ")\n\nEach line replays with its `trigrasp simulate` command "
        "(objects in `objects/` or `scenarios/objects/`).\n\n";
  std::map<std::string, int> causes;
  for (const auto* t : disagreements) {
    md << "- **" << t->set << "**, " << t->object << ", s = " << Fixed(t->s[0], 4) << ", " << Fixed(t->s[1], 4) << ", "
       << Fixed(t->s[2], 4) << ", mu " << Fixed(t->verdict[0].mu, 4) << ", exact " << (t->analytic_fc ? "FC" : "not FC")
       << (t->label.empty() ? "" : " (" + t->label + ")") << ": " << t->explanation << ".  \n  `" << Replay(*t, 0, names) << "`\n";
    const std::string cause = sim::DisagreementCause(*t);
    ++causes[cause];
  }
  if (!causes.empty()) {
    md << "\n### By first cause\n\n| cause | trials |\n|---|---:|\n";
    for (const auto& [c, n] : causes) md << "| " << c << " | " << n << " |\n";
  }
  md << "\n## Parameters\n\nObjects:";
  for (size_t k = 0; k < prepared.size(); ++k) {
    md << " " << prepared[k].object.name << " (" << prepared[k].object.size() << " samples, " << prepared[k].pieces.size()
       << " pieces, `" << files[k] << "`)";
  }
  md << ".\n\n```json\n" << ProtocolJson(config.params, info[0]).dump(2) << "\n```\n";

  for (size_t k = 0; k < builtin_objects; ++k) {
    WriteFileAtomic(files[k], FormatObjectCsv(objects[k], "judge object " + objects[k].name + " (trigrasp cross-engine)"));
  }
  WriteFileAtomic((out / "report.json").string(), DumpSimJson(j));
  WriteFileAtomic((out / "report.md").string(), md.str());
  WriteFileAtomic((out / "trials.csv").string(), csv);
  std::printf("agreement: labelled %lld/%lld = %.3f, vertex %lld/%lld = %.3f, validate %lld/%lld = %.3f\n",
              ag_labelled.agree, ag_labelled.trials, ag_labelled.rate, ag_vertex.agree, ag_vertex.trials, ag_vertex.rate,
              ag_validate.agree, ag_validate.trials, ag_validate.rate);
  for (const auto& x : judge) {
    std::printf("%s: disc %.3f/%.3f, (b) %.3f/%.3f, (c) %.3f/%.3f\n", x.engine.c_str(), x.disc.ratio[0], x.disc.ratio[1],
                x.random.held_rate_clear_fc, x.random.failed_rate_not_fc, x.threshold.held_rate_double,
                x.threshold.failed_rate_half);
  }
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  if (interrupted) {
    ExitInterrupted("the report holds the trials that finished and says it is partial: " + (out / "report.md").string());
  }
}

// --engine A,B compares A with B in --out; a list of more engines compares
// every pair, each in its own folder --out/A_B.
void RunCrossEngine(const CrossArgs& a) {
  if (!a.retired_engines.empty()) {
    throw InputError("cross-engine: --engines A B is now spelled --engine A,B (--engine " + a.retired_engines[0] + "," +
                     a.retired_engines.back() + ")");
  }
  const std::vector<std::string> list = sim::ParseEngineList(a.engine);
  if (list.size() < 2) throw InputError("cross-engine: --engine " + a.engine + " needs two or more engines (box2d,bullet)");
  for (size_t i = 0; i < list.size(); ++i) {
    for (size_t k = i + 1; k < list.size(); ++k) {
      const std::string dir =
          list.size() == 2 ? a.out_dir : (std::filesystem::path(a.out_dir) / (list[i] + "_" + list[k])).string();
      RunCrossEnginePair(a, {list[i], list[k]}, dir);
    }
  }
}

}  // namespace

void RegisterCrossEngine(CLI::App& app) {
  auto args = std::make_shared<CrossArgs>();
  CLI::App* cmd = app.add_subcommand(
      "cross-engine", "Judge checks and validate runs in two engines, paired; write results/cross_engine/");
  cmd->add_option("--out", args->out_dir, "Output directory");
  cmd->add_option("--objects-dir", args->objects_dir, "Directory of scenario object CSVs, used when present");
  cmd->add_option("--engine", args->engine, "Engines compared, as a comma list (more than two: every pair)")
      ->capture_default_str();
  cmd->add_option("--engines", args->retired_engines, "Retired: use --engine A,B")->expected(1, 2)->group("");
  cmd->add_option("--seed", args->seed, "Run seed");
  cmd->add_option("--threads", args->threads, "Threads (0: all cores)");
  cmd->add_option("--triples", args->triples, "Judge (b) random triples per object");
  cmd->add_option("--threshold-triples", args->threshold_triples, "Judge (c) triples per object");
  cmd->add_option("--vertex-triples", args->vertex_triples, "Judge (d) vertex triples per object");
  cmd->add_option("--validate-trials", args->validate_trials, "Validate trials per arm and object");
  cmd->add_option("--validate-mu", args->validate_mu, "Friction of the validate runs");
  cmd->add_option("--method", args->method, "Planner of the validate runs: optimal (default) or paper")
      ->check(CLI::IsMember(RegionPlannerNames()));
  cmd->callback([args]() { RunCrossEngine(*args); });
}

}  // namespace trigrasp::cli
