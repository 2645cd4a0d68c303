#include "trigrasp/sim_report/cross_engine_report.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

namespace trigrasp::sim {
namespace {

ReportJson AgreementJson(const Agreement& a) {
  return {{"trials", a.trials},
          {"agree", a.agree},
          {"rate", a.rate},
          {"ci95", {WilsonInterval(a.agree, a.trials).first, WilsonInterval(a.agree, a.trials).second}},
          {"decidable", a.decidable},
          {"decidable_agree", a.decidable_agree},
          {"decidable_rate", a.decidable_rate}};
}

// One engine's verdict and the mu it simulated.
ReportJson EngineVerdictJson(const TrialVerdict& v, double mu) {
  ReportJson j = VerdictJson(v);
  j["mu"] = mu;
  return j;
}

ReportJson JudgeJson(const EngineJudge& j) {
  const Confusion& cb = j.random.confusion;
  ReportJson o;
  o["engine"] = j.engine;
  o["version"] = j.version;
  o["polygon_skin"] = j.polygon_skin;
  o["a_disc_torque"] = {{"predicted_torque", j.disc.predicted_torque},
                        {"breaking_torque", {j.disc.breaking_torque[0], j.disc.breaking_torque[1]}},
                        {"ratio", {j.disc.ratio[0], j.disc.ratio[1]}},
                        {"pass", j.disc.pass}};
  o["b_random_triples"] = {{"labelled", j.random.trials.size()},
                           {"clear_fc_held", cb.Held(Label::kClearFc)},
                           {"clear_fc", cb.Total(Label::kClearFc)},
                           {"held_rate_clear_fc", j.random.held_rate_clear_fc},
                           {"not_fc_failed", cb.Failed(Label::kNotFc)},
                           {"not_fc", cb.Total(Label::kNotFc)},
                           {"failed_rate_not_fc", j.random.failed_rate_not_fc},
                           {"undecidable", cb.Total(Label::kUndecidable)},
                           {"pass", j.random.pass}};
  o["c_friction_threshold"] = {
      {"held_double", j.threshold.held_double},           {"decided_double", j.threshold.decided_double},
      {"held_rate_double", j.threshold.held_rate_double}, {"failed_half", j.threshold.failed_half},
      {"decided_half", j.threshold.decided_half},         {"failed_rate_half", j.threshold.failed_rate_half},
      {"undecidable", j.threshold.undecidable},           {"pass", j.threshold.pass}};
  o["d_vertex_triples"] = {{"labelled", j.vertex.trials.size()},
                           {"undecidable", j.vertex.confusion.Total(Label::kUndecidable)}};
  return o;
}

// The lists of pairs in report order.
std::array<const std::vector<PairedTrial>*, 3> PairLists(const CrossEngineReport& r) {
  return {&r.judge.labelled, &r.judge.vertex, &r.validate};
}

ReportJson ReportJsonOf(const CrossEngineReport& r, const std::vector<std::string>& files, const JudgeConfig& config,
                        const CrossEngineOptions& options, const std::array<std::string, 2>& names) {
  ReportJson j;
  j["seed"] = config.seed;
  j["engines"] = {EngineJson(r.engines[0]), EngineJson(r.engines[1])};
  j["protocol"] = ProtocolJson(config.params, r.engines[0]);
  j["interrupted"] = r.interrupted;
  j["config"] = JudgeConfigJson(config);
  j["config"]["validate_trials_per_arm"] = options.validate_trials;
  j["config"]["validate_mu"] = options.validate_mu;
  j["config"]["validate_aim"] = AimRuleText(FingerRest{ValidationConfig{}.params.finger_radius, EngineSkins()});
  j["config"]["method"] = options.method;
  ReportJson jo = ReportJson::array();
  for (size_t k = 0; k < r.objects.size(); ++k) jo.push_back(SimObjectJson(r.objects[k], files[k]));
  j["objects"] = jo;
  j["judge"] = {JudgeJson(r.judge.judge[0]), JudgeJson(r.judge.judge[1])};
  j["agreement"] = {{"labelled", AgreementJson(r.labelled_agreement)},
                    {"vertex", AgreementJson(r.vertex_agreement)},
                    {"validate", AgreementJson(r.validate_agreement)},
                    {"unpaired", r.unpaired},
                    {"validate_without_grasp", r.no_grasp}};
  ReportJson jd = ReportJson::array();
  for (const auto* list : PairLists(r)) {
    for (const auto& t : *list) {
      if (t.agree) continue;
      jd.push_back({{"set", t.set},
                    {"object", t.object},
                    {"object_file", t.object_file},
                    {"s", {t.s[0], t.s[1], t.s[2]}},
                    {"analytic_fc", t.analytic_fc},
                    {"label", t.label},
                    {"margin_deg", t.margin_deg},
                    {"faceting_deg", t.faceting_deg},
                    {names[0], EngineVerdictJson(t.verdict[0], t.mu[0])},
                    {names[1], EngineVerdictJson(t.verdict[1], t.mu[1])},
                    {"explanation", t.explanation},
                    {"replay", ReplayCommand(t, 0, names)}});
    }
  }
  j["disagreements"] = jd;
  return j;
}

std::string TrialsCsv(const CrossEngineReport& r, const std::array<std::string, 2>& names) {
  std::string csv = "set,object,s1,s2,s3,mu_" + names[0] + ",mu_" + names[1] +
                    ",analytic_fc,label,margin_deg,faceting_deg,held_" + names[0] + ",held_" + names[1] + ",dirs_" +
                    names[0] + ",dirs_" + names[1] + ",agree\n";
  for (const auto* list : PairLists(r)) {
    for (const auto& t : *list) {
      csv += t.set + "," + t.object + "," + RoundTrip(t.s[0]) + "," + RoundTrip(t.s[1]) + "," + RoundTrip(t.s[2]) +
             "," + RoundTrip(t.mu[0]) + "," + RoundTrip(t.mu[1]) + "," + (t.analytic_fc ? "1" : "0") + "," + t.label +
             "," + Fixed(t.margin_deg, 3) + "," + Fixed(t.faceting_deg, 3) + "," + (t.verdict[0].held ? "1" : "0") +
             "," + (t.verdict[1].held ? "1" : "0") + "," + std::to_string(t.verdict[0].held_directions) + "," +
             std::to_string(t.verdict[1].held_directions) + "," + (t.agree ? "1" : "0") + "\n";
    }
  }
  return csv;
}

// The judge's checks, one column per engine.
std::string JudgeTable(const CrossEngineReport& r, const std::array<std::string, 2>& names) {
  const auto& judge = r.judge.judge;
  TextTable t =
      ReportTable({"check", names[0] + " " + r.engines[0].version, names[1] + " " + r.engines[1].version}, "---");
  const auto row = [&](const std::string& check, const auto& cell) {
    t.rows.push_back({check, cell(judge[0]), cell(judge[1])});
  };
  row("(a) disc breaking torque / 3 mu F R (+tau, -tau; within 10%)", [](const EngineJudge& x) {
    return Fixed(x.disc.ratio[0], 3) + ", " + Fixed(x.disc.ratio[1], 3) + (x.disc.pass ? " pass" : " FAIL");
  });
  row("(b) held among clear-margin force closure (>= 95%)", [](const EngineJudge& x) {
    const Confusion& c = x.random.confusion;
    return CountRateText(c.Held(Label::kClearFc), c.Total(Label::kClearFc), x.random.held_rate_clear_fc);
  });
  row("(b) not held among not force closure (>= 95%)", [](const EngineJudge& x) {
    const Confusion& c = x.random.confusion;
    return CountRateText(c.Failed(Label::kNotFc), c.Total(Label::kNotFc), x.random.failed_rate_not_fc);
  });
  row("(c) held at 2 mu* (>= 95%)", [](const EngineJudge& x) {
    return std::to_string(x.threshold.held_double) + "/" + std::to_string(x.threshold.decided_double) + " = " +
           Fixed(x.threshold.held_rate_double, 3);
  });
  row("(c) not held at mu*/2 (>= 95%)", [](const EngineJudge& x) {
    return std::to_string(x.threshold.failed_half) + "/" + std::to_string(x.threshold.decided_half) + " = " +
           Fixed(x.threshold.failed_rate_half, 3);
  });
  row("judge checks pass", [](const EngineJudge& x) {
    return std::string(x.disc.pass && x.random.pass && x.threshold.pass ? "yes" : "no");
  });
  return MarkdownTable(t);
}

std::vector<std::string> AgreementCells(const char* what, const Agreement& g) {
  return {what, CountRateText(g.agree, g.trials, g.rate),
          std::to_string(g.decidable_agree) + "/" + std::to_string(g.decidable) + " = " + Fixed(g.decidable_rate, 3)};
}

std::string MarkdownOf(const CrossEngineReport& r, const std::vector<std::string>& files, const JudgeConfig& config,
                       const CrossEngineOptions& options, const std::array<std::string, 2>& names, double draw_skin) {
  std::ostringstream md;
  md << "# Cross-engine report: " << names[0] << " " << r.engines[0].version << " vs " << names[1] << " "
     << r.engines[1].version << "\n\n";
  md << "Made by `" << CrossEngineCommand(config, options)
     << "`. Same protocol, same objects, same contacts in both engines; "
        "the output does not depend on the thread count."
     << (r.interrupted ? " **Interrupted: partial.**" : "") << "\n\n";
  TextTable agreement = ReportTable({"trials", "all", "decidable only"}, "---");
  agreement.rows = {
      AgreementCells("judge's labelled set: random triples + friction threshold pairs", r.labelled_agreement),
      AgreementCells("triples with every contact at a polygon vertex", r.vertex_agreement),
      AgreementCells("validate runs (regions + baseline arms) of every object", r.validate_agreement)};
  md << "## Agreement (held / not held, same verdict)\n\n" << MarkdownTable(agreement);
  md << "Judge trials are drawn once (skin " << draw_skin
     << " for the finger-spacing test and mu*) and run in both "
        "engines, each with its own skin; validate trials are paired by arm and index when both engines drew the "
        "same contacts (unpaired: "
     << r.unpaired << "). Intervals are Wilson 95%. "
     << "Decidable only leaves out trials whose friction margin is smaller than the local faceting (judge label "
        "`undecidable`): there the contact normal depends on how each engine rounds the vertex.";
  if (!r.no_grasp.empty()) {
    md << " Objects without a verified grasp at mu " << options.validate_mu << " (nothing to validate):";
    for (const auto& n : r.no_grasp) md << " " << n;
    md << ".";
  }
  md << "\n\n## The judge's checks in each engine\n\n";
  md << JudgeTable(r, names);
  long long disagreements = 0;
  for (const auto* list : PairLists(r)) {
    for (const auto& t : *list) disagreements += t.agree ? 0 : 1;
  }
  md << "## Disagreements (" << disagreements
     << ")\n\nEach line replays with its `trigrasp simulate` command "
        "(objects in `objects/` or `scenarios/objects/`).\n\n";
  for (const auto* list : PairLists(r)) {
    for (const auto& t : *list) {
      if (t.agree) continue;
      md << "- **" << t.set << "**, " << t.object << ", s = " << Fixed(t.s[0], 4) << ", " << Fixed(t.s[1], 4) << ", "
         << Fixed(t.s[2], 4) << ", mu " << Fixed(t.mu[0], 4) << ", exact " << (t.analytic_fc ? "FC" : "not FC")
         << (t.label.empty() ? "" : " (" + t.label + ")") << ": " << t.explanation << ".  \n  `"
         << ReplayCommand(t, 0, names) << "`\n";
    }
  }
  if (!r.causes.empty()) {
    TextTable causes = ReportTable({"cause", "trials"}, "-r");
    for (const auto& [c, n] : r.causes) causes.rows.push_back({c, std::to_string(n)});
    md << "\n### By first cause\n\n" << MarkdownTable(causes);
  } else {
    md << "\n";
  }
  md << "## Parameters\n\nObjects:";
  for (size_t k = 0; k < r.objects.size(); ++k) {
    md << " " << r.objects[k].object.name << " (" << r.objects[k].object.size() << " samples, "
       << r.objects[k].pieces.size() << " pieces, `" << files[k] << "`)";
  }
  md << ".\n\n```json\n" << ProtocolJson(config.params, r.engines[0]).dump(2) << "\n```\n";
  return md.str();
}

std::string SummaryOf(const CrossEngineReport& r, const std::string& report_path) {
  const Agreement& l = r.labelled_agreement;
  const Agreement& v = r.vertex_agreement;
  const Agreement& w = r.validate_agreement;
  std::string s = Printf("agreement: labelled %lld/%lld = %.3f, vertex %lld/%lld = %.3f, validate %lld/%lld = %.3f\n",
                         l.agree, l.trials, l.rate, v.agree, v.trials, v.rate, w.agree, w.trials, w.rate);
  for (const auto& x : r.judge.judge) {
    s += Printf("%s: disc %.3f/%.3f, (b) %.3f/%.3f, (c) %.3f/%.3f\n", x.engine.c_str(), x.disc.ratio[0],
                x.disc.ratio[1], x.random.held_rate_clear_fc, x.random.failed_rate_not_fc, x.threshold.held_rate_double,
                x.threshold.failed_rate_half);
  }
  return s + "report: " + report_path + "\n";
}

}  // namespace

std::string CrossEngineCommand(const JudgeConfig& config, const CrossEngineOptions& options) {
  std::ostringstream c;
  c << "trigrasp cross-engine --out " << options.out_dir
    << (options.engine_list == kDefaultCrossEngines ? "" : " --engine " + options.engine_list) << " --seed "
    << config.seed << " --triples " << config.triples_per_object << " --threshold-triples "
    << config.threshold_triples_per_object << " --vertex-triples " << config.vertex_triples_per_object
    << " --validate-trials " << options.validate_trials;
  return c.str();
}

std::string ReplayCommand(const PairedTrial& t, int engine, const std::array<std::string, 2>& names) {
  return "trigrasp simulate --object " + t.object_file + " --mu " + RoundTrip(t.mu[static_cast<size_t>(engine)]) +
         " --contacts " + RoundTrip(t.s[0]) + "," + RoundTrip(t.s[1]) + "," + RoundTrip(t.s[2]) + " --engine " +
         names[0] + "," + names[1];
}

void CheckCrossEngineOptions(const CrossEngineOptions& options) {
  CheckCount("--validate-trials", options.validate_trials, 0, kMaxTrials);
  if (!(options.validate_mu > 0) || !std::isfinite(options.validate_mu)) {
    throw InputError("--validate-mu " + RoundTrip(options.validate_mu) + " must be finite and > 0");
  }
}

std::vector<CrossEnginePair> CrossEnginePairs(const std::string& engine_list, const std::string& out_dir) {
  const std::vector<std::string> list = ParseEngineList(engine_list);
  if (list.size() < 2) {
    throw InputError("cross-engine: --engine " + engine_list + " needs two or more engines (box2d,bullet)");
  }
  std::vector<CrossEnginePair> pairs;
  for (size_t i = 0; i < list.size(); ++i) {
    for (size_t k = i + 1; k < list.size(); ++k) {
      const std::string dir =
          list.size() == 2 ? out_dir : (std::filesystem::path(out_dir) / (list[i] + "_" + list[k])).string();
      pairs.push_back({{list[i], list[k]}, dir});
    }
  }
  return pairs;
}

CrossEngineReport RunCrossEngineReport(const std::array<const Engine*, 2>& engines,
                                       const std::vector<ReportObject>& scenario, const JudgeConfig& config,
                                       const CrossEngineOptions& options, const ReportControl& control) {
  CheckCrossEngineOptions(options);
  CrossEngineReport r;
  r.engines = {engines[0]->Info(), engines[1]->Info()};
  const std::array<std::string, 2> names = {r.engines[0].name, r.engines[1].name};
  const std::filesystem::path out(options.write_dir);

  // The judge's objects, written out so every listed trial can be replayed
  // from a file, then the scenario objects by their own paths.
  std::vector<Object> objects = BuiltinJudgeObjects();
  std::vector<std::string> files;
  files.reserve(objects.size() + scenario.size());
  for (const auto& o : objects) files.push_back((out / "objects" / (o.name + ".csv")).string());
  const size_t builtin_objects = objects.size();
  std::set<std::string> seen;
  for (const auto& o : objects) seen.insert(o.name);
  for (const auto& s : scenario) {
    Object o = s.object;
    if (!seen.insert(o.name).second) o.name = "scenario_" + o.name;  // e.g. the paper's ellipse is both
    objects.push_back(std::move(o));
    files.push_back(s.file);
  }
  std::map<std::string, std::string> file_of;
  for (size_t k = 0; k < objects.size(); ++k) {
    file_of[objects[k].name] = files[k];
    r.objects.push_back(PrepareObject(objects[k]));
  }

  // The judge's trials drawn once with the larger skin: both engines get
  // the same contacts and mu, and the first engine's lists are those of
  // `trigrasp judge` when it is the one with that skin.
  const double draw_skin =
      options.draw_skin > 0.0 ? options.draw_skin : std::max(r.engines[0].polygon_skin, r.engines[1].polygon_skin);
  const std::vector<LabelledWork> work = DrawLabelledWork(r.objects, config, draw_skin);
  r.judge =
      RunCrossJudge(engines, r.objects, config, work, control.Phase("cross-engine: judge trials in both engines"));

  // One plan per object, validated in both engines.
  std::vector<Plan> plans;
  if (options.validate_trials > 0) {
    PlannerOptions plan_options;
    plan_options.max_grasps = 1;
    for (const auto& o : r.objects) {
      plans.push_back(MakeRegionPlanner(options.method)->Run(o.object, options.validate_mu, plan_options));
    }
  }
  std::array<std::vector<ValidationResult>, 2> validation;
  for (size_t e = 0; e < 2; ++e) {
    for (size_t k = 0; k < r.objects.size(); ++k) {
      const SimObject& o = r.objects[k];
      const RunControl run = control.Phase("cross-engine: validate " + o.object.name + " in " + names[e]);
      ValidationConfig vc;
      vc.mu = options.validate_mu;
      vc.trials = options.validate_trials;
      vc.seed = config.seed;
      vc.threads = config.threads;
      vc.rest_skins = EngineSkins();  // the same contacts in both engines
      validation[e].push_back(options.validate_trials > 0 ? RunValidation(*engines[e], o, plans[k], vc, run)
                                                          : ValidationResult{});
    }
  }
  r.interrupted = control.Stopped();

  for (size_t k = 0; k < r.objects.size(); ++k) {
    if (!validation[0][k].found || !validation[1][k].found) {
      if (options.validate_trials > 0) r.no_grasp.push_back(r.objects[k].object.name);
      continue;
    }
    const auto p =
        PairValidation(r.objects[k].object.name, options.validate_mu, validation[0][k], validation[1][k], r.unpaired);
    r.validate.insert(r.validate.end(), p.begin(), p.end());
  }
  std::map<std::string, double> threshold_of;
  for (const auto& o : r.objects) threshold_of[o.object.name] = config.params.max_displacement / o.length_scale;
  for (auto* list : {&r.judge.labelled, &r.judge.vertex, &r.validate}) {
    for (auto& t : *list) {
      t.object_file = file_of[t.object];
      t.explanation = ExplainDisagreement(t, names, threshold_of[t.object]);
      if (!t.agree) ++r.causes[DisagreementCause(t)];
    }
  }
  r.labelled_agreement = ComputeAgreement(r.judge.labelled);
  r.vertex_agreement = ComputeAgreement(r.judge.vertex);
  r.validate_agreement = ComputeAgreement(r.validate);

  const std::string md_path = (out / "report.md").string();
  for (size_t k = 0; k < builtin_objects; ++k) {
    r.files.emplace_back(files[k],
                         FormatObjectCsv(objects[k], "judge object " + objects[k].name + " (trigrasp cross-engine)"));
  }
  r.files.emplace_back((out / "report.json").string(), DumpReportJson(ReportJsonOf(r, files, config, options, names)));
  r.files.emplace_back(md_path, MarkdownOf(r, files, config, options, names, draw_skin));
  r.files.emplace_back((out / "trials.csv").string(), TrialsCsv(r, names));
  r.summary = SummaryOf(r, md_path);
  return r;
}

namespace {

// A trial's identity in every pair: its set, object and contacts, bitwise.
std::string TrialKey(const PairedTrial& t) {
  return t.set + "|" + t.object + "|" + RoundTrip(t.s[0]) + "," + RoundTrip(t.s[1]) + "," + RoundTrip(t.s[2]);
}

}  // namespace

EngineListAgreement CompareEngineList(const std::vector<std::string>& engines,
                                      const std::vector<CrossEngineReport>& pairs, const std::string& out_dir,
                                      const std::string& command) {
  EngineListAgreement a;
  a.engines = engines;
  const auto index = [&](const std::string& name) {
    const auto it = std::find(engines.begin(), engines.end(), name);
    if (it == engines.end()) throw std::invalid_argument("CompareEngineList: engine " + name + " not in the list");
    return static_cast<size_t>(it - engines.begin());
  };
  const std::array<const char*, 3> names = {"labelled", "vertex", "validate"};
  for (size_t list = 0; list < names.size(); ++list) {
    // Per trial, in first-seen order: each engine's verdict (-1: not run).
    std::vector<std::string> order;
    std::map<std::string, std::vector<int>> held;
    for (const auto& r : pairs) {
      const std::array<size_t, 2> e = {index(r.engines[0].name), index(r.engines[1].name)};
      for (const auto& t : *PairLists(r)[list]) {
        const std::string key = TrialKey(t);
        auto [it, inserted] = held.try_emplace(key, engines.size(), -1);
        if (inserted) order.push_back(key);
        for (size_t k = 0; k < 2; ++k) it->second[e[k]] = t.verdict[k].held ? 1 : 0;
      }
    }
    EngineListRow row;
    row.trials = names[list];
    row.odd_one_out.assign(engines.size(), 0);
    for (const auto& key : order) {
      const std::vector<int>& v = held[key];
      if (std::count(v.begin(), v.end(), -1) > 0) continue;
      ++row.complete;
      const long long ones = std::count(v.begin(), v.end(), 1);
      const long long n = static_cast<long long>(v.size());
      if (ones == 0 || ones == n) {
        ++row.all_agree;
      } else if (ones == 1 || ones == n - 1) {
        const int odd = ones == 1 ? 1 : 0;
        ++row.odd_one_out[static_cast<size_t>(std::find(v.begin(), v.end(), odd) - v.begin())];
      } else {
        ++row.split;
      }
    }
    a.rows.push_back(row);
  }

  std::ostringstream md;
  md << "# Cross-engine agreement of " << EngineListText(engines) << "\n\nMade by `" << command
     << "`: the trials every pair ran (the judge's trials drawn once with the largest skin of the list, the "
        "validate trials paired by contacts), joined by set, object and contacts. Each pair's report, with every "
        "disagreement explained and its replay command, is in its folder (";
  for (size_t k = 0; k < pairs.size(); ++k) {
    md << (k ? ", " : "") << "`" << pairs[k].engines[0].name << "_" << pairs[k].engines[1].name << "/report.md`";
  }
  md << ").\n\n";
  TextTable table = ReportTable({"trials", "every engine ran", "all agree"}, "-r-");
  for (const auto& e : engines) table.header.push_back(e + " the odd one out");
  if (engines.size() > 3) table.header.push_back("split");
  table.align.append(table.header.size() - 3, 'r');
  ReportJson rows = ReportJson::array();
  for (const auto& row : a.rows) {
    const double rate = row.complete > 0 ? static_cast<double>(row.all_agree) / static_cast<double>(row.complete) : 0;
    std::vector<std::string> cells = {
        row.trials, std::to_string(row.complete),
        std::to_string(row.all_agree) + " = " + Fixed(rate, 3) + " " + WilsonText(row.all_agree, row.complete)};
    for (long long n : row.odd_one_out) cells.push_back(std::to_string(n));
    if (engines.size() > 3) cells.push_back(std::to_string(row.split));
    table.rows.push_back(cells);
    ReportJson odd;
    for (size_t e = 0; e < engines.size(); ++e) odd[engines[e]] = row.odd_one_out[e];
    rows.push_back({{"trials", row.trials},
                    {"complete", row.complete},
                    {"all_agree", row.all_agree},
                    {"rate", rate},
                    {"odd_one_out", odd},
                    {"split", row.split}});
    a.summary += Printf("all of %s agree: %s %lld/%lld = %.3f\n", EngineListText(engines).c_str(), row.trials.c_str(),
                        row.all_agree, row.complete, rate);
  }
  md << MarkdownTable(table)
     << "With two verdicts (held, not held) and three engines, every trial they do not all agree on has exactly "
        "one engine the odd one out.\n";
  const ReportJson json = {{"command", command}, {"engines", engines}, {"rows", rows}};
  const std::filesystem::path out(out_dir);
  a.files.emplace_back((out / "agreement.md").string(), md.str());
  a.files.emplace_back((out / "agreement.json").string(), DumpReportJson(json));
  a.summary += "agreement: " + (out / "agreement.md").string() + "\n";
  return a;
}

std::optional<EngineListAgreement> RunCrossEngineList(const std::vector<ReportObject>& scenario,
                                                      const JudgeConfig& config, CrossEngineOptions options,
                                                      const CrossEnginePairRunner& run_pair) {
  const std::vector<CrossEnginePair> pairs = CrossEnginePairs(options.engine_list, options.out_dir);
  CheckCrossEngineOptions(options);
  // A longer list: every pair draws the judge's trials with the largest
  // skin of the list, so that all pairs run the same trials and the list's
  // agreement joins them.
  const std::vector<std::string> list = ParseEngineList(options.engine_list);
  if (pairs.size() > 1) {
    for (const auto& name : list)
      options.draw_skin = std::max(options.draw_skin, MakeEngine(name)->Info().polygon_skin);
  }
  std::vector<CrossEngineReport> reports;
  for (const CrossEnginePair& pair : pairs) {
    const EngineSet engines({pair.engines[0], pair.engines[1]});
    options.write_dir = pair.dir;
    CrossEngineReport report = run_pair(pair, [&](const ReportControl& control) {
      return RunCrossEngineReport({engines.Pointers()[0], engines.Pointers()[1]}, scenario, config, options, control);
    });
    if (pairs.size() > 1) reports.push_back(std::move(report));
  }
  if (pairs.size() < 2) return std::nullopt;
  return CompareEngineList(list, reports, options.out_dir, CrossEngineCommand(config, options));
}

}  // namespace trigrasp::sim
