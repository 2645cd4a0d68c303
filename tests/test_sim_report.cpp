// The physics commands' reports (sim/report): what each hands back to be
// written agrees with the results it ran, names its files, follows the
// thread-independence the reports promise and says when it is partial.
#include "trigrasp/sim_report/cross_engine_report.hpp"
#include "trigrasp/sim_report/judge_report.hpp"
#include "trigrasp/sim_report/physics_report.hpp"
#include "trigrasp/sim_report/simulate_report.hpp"
#include "trigrasp/sim_report/validate_report.hpp"

#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include "support/messages.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace trigrasp::sim {
namespace {

using nlohmann::json;
using testing::ThrownMessage;

long long Lines(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

const ReportFile& FileNamed(const std::vector<ReportFile>& files, const std::string& path) {
  const auto it = std::find_if(files.begin(), files.end(), [&](const ReportFile& f) { return f.first == path; });
  if (it == files.end()) throw std::runtime_error("no file " + path);
  return *it;
}

// A judge run small enough for a test: a few trials per set.
JudgeConfig TinyJudge(int threads) {
  JudgeConfig config;
  config.seed = 3;
  config.threads = threads;
  config.triples_per_object = 3;
  config.threshold_triples_per_object = 1;
  config.vertex_triples_per_object = 1;
  config.disc_sides = 32;
  return config;
}

TEST(Report, ProtocolJsonRecordsEveryProtocolField) {
  ProtocolParams p;
  p.magnitude = 0.25;
  EngineInfo info;
  info.polygon_skin = 0.01;
  const ReportJson j = ProtocolJson(p, info);
  int fields = 0;
  ForEachProtocolField(p, [&](const char* name, const auto&) {
    ++fields;
    EXPECT_TRUE(j.contains(name)) << name;
  });
  EXPECT_EQ(j.size(), static_cast<size_t>(fields) + 2);  // + units, finger_offset
  EXPECT_EQ(j["magnitude"], 0.25);
  EXPECT_DOUBLE_EQ(j["finger_offset"].get<double>(), p.finger_radius + 0.01);
}

// The experiment's protocol (experiment.json, the cells' fingerprints): the
// same fields and units text as the physics reports', the magnitude left to
// the matrix.
TEST(Report, ProtocolFieldsJsonLeavesTheMagnitudeToTheMatrix) {
  ProtocolParams p;
  p.magnitude = 0.25;
  EngineInfo info;
  const ReportJson axis = ProtocolFieldsJson(p, false);
  const ReportJson report = ProtocolJson(p, info);
  EXPECT_FALSE(axis.contains("magnitude"));
  EXPECT_EQ(axis.size() + 2, report.size());  // + magnitude, finger_offset
  for (const auto& [key, value] : axis.items()) EXPECT_EQ(report.at(key), value) << key;
  EXPECT_EQ(axis.back(), report["units"]);  // the units close the protocol fields
  EXPECT_NE(axis["units"].get<std::string>().find("diameter 2"), std::string::npos);
}

TEST(Report, WilsonTextIsTheWilsonInterval) {
  const auto [lo, hi] = WilsonInterval(7, 10);
  const std::string text = WilsonText(7, 10);
  ASSERT_EQ(text.size(), std::string("[0.397, 0.892]").size()) << text;
  EXPECT_NEAR(std::stod(text.substr(1, 5)), lo, 5e-4);
  EXPECT_NEAR(std::stod(text.substr(8, 5)), hi, 5e-4);
  EXPECT_EQ(WilsonText(10, 10).substr(8), "1.000]");
}

TEST(Report, PhaseAnnouncesItselfAndPassesStopAndProgressOn) {
  std::atomic<bool> stop{false};
  std::vector<std::string> phases;
  long long last = -1;
  ReportControl control;
  control.stop = &stop;
  control.phase = [&](const std::string& p) { phases.push_back(p); };
  control.progress = [&](long long d, long long) { last = d; };
  const RunControl run = control.Phase("first");
  control.Phase("second");
  EXPECT_EQ(phases, (std::vector<std::string>{"first", "second"}));
  EXPECT_EQ(run.stop, &stop);
  ASSERT_TRUE(run.progress);
  run.progress(4, 9);
  EXPECT_EQ(last, 4);
  EXPECT_FALSE(control.Stopped());
  stop = true;
  EXPECT_TRUE(control.Stopped());
  EXPECT_FALSE(ReportControl{}.Stopped());
}

TEST(JudgeReport, FilesMatchTheChecksAndDoNotDependOnThreads) {
  const auto engine = MakeEngine("box2d");
  Object taken = BuiltinJudgeObjects()[0];  // a name the judge uses already: left out
  const std::vector<std::string> phases_expected = {"judge (a) disc", "judge (b) random triples",
                                                    "judge (c) friction threshold", "judge (d) vertex triples"};
  std::vector<std::string> phases;
  ReportControl control;
  control.phase = [&](const std::string& p) { phases.push_back(p); };
  const JudgeReport one = RunJudgeReport(*engine, {taken}, TinyJudge(1), "out/judge", control);
  EXPECT_EQ(phases, phases_expected);
  ASSERT_EQ(one.files.size(), 2u);
  EXPECT_EQ(one.objects.size(), BuiltinJudgeObjects().size());
  EXPECT_FALSE(one.interrupted);

  const json j = json::parse(FileNamed(one.files, "out/judge/judge.json").second);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_FALSE(j["interrupted"].get<bool>());
  ASSERT_EQ(j["b_random_triples"]["trials"].size(), one.random.trials.size());
  EXPECT_EQ(one.random.trials.size(), 3 * one.objects.size());
  for (size_t k = 0; k < one.random.trials.size(); ++k) {
    const json& t = j["b_random_triples"]["trials"][k];
    EXPECT_EQ(t["held"].get<bool>(), one.random.trials[k].verdict.held);
    EXPECT_EQ(t["held_directions"].get<int>(), one.random.trials[k].verdict.held_directions);
  }
  EXPECT_EQ(j["c_friction_threshold"]["trials"].size(), one.threshold.at_double.size());
  EXPECT_EQ(j["d_undecidable"]["vertex_labelled"], one.vertex.trials.size());
  EXPECT_EQ(j["a_disc_torque"]["pass"].get<bool>(), one.disc.pass);

  const std::string& md = FileNamed(one.files, "out/judge/judge.md").second;
  EXPECT_NE(md.find("Made by `trigrasp judge --out out/judge --seed 3` with engine box2d"), std::string::npos);
  EXPECT_EQ(md.find("Interrupted"), std::string::npos);
  EXPECT_EQ(Lines(one.summary), 5);
  EXPECT_NE(one.summary.find("report: out/judge/judge.md\n"), std::string::npos);

  const JudgeReport two = RunJudgeReport(*engine, {taken}, TinyJudge(2), "out/judge");
  ASSERT_EQ(two.files.size(), one.files.size());
  for (size_t k = 0; k < one.files.size(); ++k)
    EXPECT_EQ(two.files[k].second, one.files[k].second) << one.files[k].first;
  EXPECT_EQ(two.summary, one.summary);
}

TEST(JudgeReport, AStopBeforeTheTrialsGivesAReportThatSaysItIsPartial) {
  const auto engine = MakeEngine("box2d");
  std::atomic<bool> stop{true};
  ReportControl control;
  control.stop = &stop;
  const JudgeReport r = RunJudgeReport(*engine, {}, TinyJudge(1), "out", control);
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.random.trials.empty());
  EXPECT_TRUE(json::parse(r.files[0].second)["interrupted"].get<bool>());
  EXPECT_NE(r.files[1].second.find("**Interrupted: partial.**"), std::string::npos);
}

TEST(CrossEngineReport, TwoInstancesOfOneEngineAgreeOnEveryTrial) {
  const auto a = MakeEngine("box2d");
  const auto b = MakeEngine("box2d");
  Object scenario = BuiltinJudgeObjects()[1];  // the judge's name: renamed scenario_NAME
  const std::string name = scenario.name;
  CrossEngineOptions options;
  options.out_dir = "cross";
  options.write_dir = "cross";
  options.engine_list = kDefaultCrossEngines;
  options.validate_trials = 1;
  JudgeConfig config = TinyJudge(2);
  config.triples_per_object = 2;
  const CrossEngineReport r = RunCrossEngineReport({a.get(), b.get()}, {{scenario, "scenario.csv"}}, config, options);
  ASSERT_EQ(r.objects.size(), BuiltinJudgeObjects().size() + 1);
  EXPECT_EQ(r.objects.back().object.name, "scenario_" + name);
  EXPECT_GT(r.labelled_agreement.trials, 0);
  EXPECT_EQ(r.labelled_agreement.agree, r.labelled_agreement.trials);
  EXPECT_EQ(r.vertex_agreement.agree, r.vertex_agreement.trials);
  EXPECT_EQ(r.validate_agreement.agree, r.validate_agreement.trials);
  EXPECT_EQ(r.validate.size() + 2 * r.no_grasp.size(), 2 * r.objects.size());  // one trial per arm
  EXPECT_TRUE(r.causes.empty());
  EXPECT_EQ(r.unpaired, 0);

  // The judge's objects as CSV, then the three report files.
  ASSERT_EQ(r.files.size(), BuiltinJudgeObjects().size() + 3);
  EXPECT_EQ(r.files[0].first, "cross/objects/" + BuiltinJudgeObjects()[0].name + ".csv");
  const std::string& csv = FileNamed(r.files, "cross/trials.csv").second;
  EXPECT_EQ(Lines(csv),
            1 + static_cast<long long>(r.judge.labelled.size() + r.judge.vertex.size() + r.validate.size()));
  const json j = json::parse(FileNamed(r.files, "cross/report.json").second);
  EXPECT_TRUE(j["disagreements"].empty());
  EXPECT_EQ(j["agreement"]["labelled"]["trials"], r.labelled_agreement.trials);
  EXPECT_EQ(j["objects"].back()["file"], "scenario.csv");
  // The judge's settings as judge.json writes them, then the validate runs'.
  const ReportJson judge_config = JudgeConfigJson(config);
  for (const auto& [key, value] : judge_config.items()) EXPECT_EQ(j["config"][key].dump(), value.dump()) << key;
  EXPECT_EQ(j["config"]["disc_sides"], 32);
  EXPECT_EQ(j["config"]["validate_trials_per_arm"], 1);
  const std::string& md = FileNamed(r.files, "cross/report.md").second;
  EXPECT_NE(md.find("## Disagreements (0)"), std::string::npos);
  EXPECT_EQ(md.find("By first cause"), std::string::npos);
  EXPECT_NE(md.find("`trigrasp cross-engine --out cross --seed 3 --triples 2"), std::string::npos);
  EXPECT_NE(r.summary.find("report: cross/report.md\n"), std::string::npos);
}

TEST(JudgeReport, OptionsBecomeTheConfigOrAreNamed) {
  JudgeOptions options{.seed = 5, .threads = 2, .triples = 7, .threshold_triples = 0, .vertex_triples = 100000};
  const JudgeConfig config = options.Config();
  EXPECT_EQ(config.seed, 5u);
  EXPECT_EQ(config.threads, 2);
  EXPECT_EQ(config.triples_per_object, 7);
  EXPECT_EQ(config.threshold_triples_per_object, 0);
  EXPECT_EQ(config.vertex_triples_per_object, 100000);
  EXPECT_EQ(config.disc_sides, JudgeConfig{}.disc_sides);  // the rest keeps its defaults
  options.vertex_triples = 100001;
  EXPECT_EQ(ThrownMessage([&] { options.Config(); }), "--vertex-triples 100001 must be at most 100000");
  options.vertex_triples = 1;
  options.triples = -1;  // counts are checked first, in option order
  options.threads = -3;
  EXPECT_EQ(ThrownMessage([&] { options.Config(); }), "--triples -1 must be at least 0");
  options.triples = 1LL << 40;  // beyond an int: named, not wrapped
  EXPECT_EQ(ThrownMessage([&] { options.Config(); }), "--triples 1099511627776 must be at most 100000");
  options.triples = 1;
  EXPECT_EQ(ThrownMessage([&] { options.Config(); }), "--threads -3 must be >= 0 (0: all cores)");
}

TEST(CrossEngineReport, EnginePairsAndOptionsAreChecked) {
  EXPECT_EQ(ThrownMessage([] { CrossEnginePairs("box2d", "out"); }),
            "cross-engine: --engine box2d needs two or more engines (box2d,bullet)");
  EXPECT_EQ(ThrownMessage([] { CrossEnginePairs("box2d,box2d", "out"); }), "--engine 'box2d,box2d': box2d named twice");
  const std::vector<std::string> all = AvailableEngines();
  if (all.size() >= 2) {
    const auto pairs = CrossEnginePairs(all[0] + "," + all[1], "out");
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0].engines, (std::array<std::string, 2>{all[0], all[1]}));
    EXPECT_EQ(pairs[0].dir, "out");  // two engines: the folder itself
  }
  CrossEngineOptions options;
  EXPECT_NO_THROW(CheckCrossEngineOptions(options));
  options.validate_trials = -1;
  EXPECT_EQ(ThrownMessage([&] { CheckCrossEngineOptions(options); }), "--validate-trials -1 must be at least 0");
  options.validate_trials = 0;
  options.validate_mu = 0.0;
  EXPECT_EQ(ThrownMessage([&] { CheckCrossEngineOptions(options); }), "--validate-mu 0 must be finite and > 0");
  options.validate_mu = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ThrownMessage([&] { CheckCrossEngineOptions(options); }), "--validate-mu inf must be finite and > 0");
  // The report refuses them too.
  const auto a = MakeEngine("box2d");
  EXPECT_THROW(RunCrossEngineReport({a.get(), a.get()}, {}, TinyJudge(1), options), InputError);
}

// The list's agreement joins the pairs trial by trial: all three agree,
// or exactly one engine is the odd one out (counted against it); a trial
// one pair lacks is not complete.
TEST(CrossEngineReport, EngineListAgreementNamesTheOddOneOut) {
  const std::vector<std::string> list = {"a", "b", "c"};
  // Verdicts per trial and engine: trial 0 all held, 1 only c held, 2 only a
  // failed, 3 missing from the pairs with c.
  const std::vector<std::array<bool, 3>> held = {
      {true, true, true}, {false, false, true}, {false, true, true}, {true, true, true}};
  std::vector<CrossEngineReport> pairs;
  for (const auto& [i, k] : std::vector<std::pair<size_t, size_t>>{{0, 1}, {0, 2}, {1, 2}}) {
    CrossEngineReport r;
    r.engines[0].name = list[i];
    r.engines[1].name = list[k];
    for (size_t t = 0; t < held.size(); ++t) {
      if (t == 3 && k == 2) continue;  // c never ran trial 3
      PairedTrial p;
      p.set = "random";
      p.object = "o";
      p.s = {1.0 + static_cast<double>(t), 5.0, 9.0};
      p.verdict[0].held = held[t][i];
      p.verdict[1].held = held[t][k];
      p.agree = held[t][i] == held[t][k];
      r.judge.labelled.push_back(p);
    }
    pairs.push_back(r);
  }
  const EngineListAgreement a = CompareEngineList(list, pairs, "out", "trigrasp cross-engine --engine a,b,c");
  ASSERT_EQ(a.rows.size(), 3u);
  const EngineListRow& row = a.rows[0];
  EXPECT_EQ(row.trials, "labelled");
  EXPECT_EQ(row.complete, 3);
  EXPECT_EQ(row.all_agree, 1);
  EXPECT_EQ(row.odd_one_out, (std::vector<long long>{1, 0, 1}));
  EXPECT_EQ(row.split, 0);
  EXPECT_EQ(a.rows[2].complete, 0);
  ASSERT_EQ(a.files.size(), 2u);
  EXPECT_EQ(a.files[0].first, "out/agreement.md");
  EXPECT_NE(a.files[0].second.find("| labelled | 3 | 1 = 0.333"), std::string::npos) << a.files[0].second;
  EXPECT_NE(a.summary.find("all of a,b,c agree: labelled 1/3"), std::string::npos) << a.summary;
  CrossEngineReport stranger;
  stranger.engines[0].name = "d";
  EXPECT_THROW(CompareEngineList(list, {stranger}, "out", ""), std::invalid_argument);
}

TEST(CrossEngineReport, ReplayCommandNamesTheObjectFrictionContactsAndEngines) {
  PairedTrial t;
  t.object_file = "objects/star.csv";
  t.s = {1.5, 2.25, 3.0};
  t.mu = {0.5, 0.25};
  EXPECT_EQ(ReplayCommand(t, 1, {"box2d", "bullet"}),
            "trigrasp simulate --object objects/star.csv --mu 0.25 --contacts 1.5,2.25,3 --engine box2d,bullet");
}

ValidationConfig TinyValidation() {
  ValidationConfig c;
  c.mu = 0.5;
  c.trials = 3;
  c.seed = 2;
  c.threads = 2;
  return c;
}

TEST(ValidateReport, OneEngineRowsAreItsTrialsAndVerdictsAreRunTrials) {
  const auto engine = MakeEngine("box2d");
  const Object ellipse = BuiltinJudgeObjects()[0];
  ValidateOptions options;
  options.object_path = "ellipse.csv";
  const ValidateReport r = RunValidateReport({engine.get()}, ellipse, TinyValidation(), options);
  ASSERT_EQ(r.results.size(), 1u);
  ASSERT_TRUE(r.results[0].found);
  EXPECT_EQ(Lines(r.csv), 1 + 2 * 3);
  EXPECT_EQ(r.csv.rfind("arm,trial,seed,", 0), 0u);
  // Trials are 1-based, as in every other output.
  EXPECT_NE(r.csv.find("\nregions,1,"), std::string::npos) << r.csv;
  EXPECT_NE(r.csv.find("\nregions,3,"), std::string::npos) << r.csv;
  EXPECT_EQ(r.csv.find("\nregions,0,"), std::string::npos) << r.csv;
  EXPECT_NE(r.summary.find("planned with minimum quality Q = "), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("--min-quality"), std::string::npos) << r.summary;
  const json j = json::parse(r.json);
  EXPECT_EQ(j["trials"], 3);
  EXPECT_EQ(j["object"]["file"], "ellipse.csv");
  EXPECT_EQ(j["min_quality"].get<double>(), QualityForMagnitude(ProtocolParams{}.magnitude));
  EXPECT_FALSE(r.interrupted);
  // Each trial's verdict is RunTrial's at its contacts, whole.
  const SimObject object = PrepareObject(ellipse);
  const ValidationTrial& t = r.results[0].regions[1];
  const GraspSetup g = PrepareGrasp(object, t.s, 0.5, ProtocolParams{}, engine->Info().polygon_skin);
  const TrialVerdict expected = RunTrial(*engine, object, g, ProtocolParams{});
  EXPECT_EQ(t.verdict, expected);
}

TEST(ValidateReport, AnInterruptedRunSaysWhatFinishedAndWhere) {
  ValidateReport report;
  report.finished_trials = 12;
  EXPECT_EQ(InterruptedValidateNote(report, 200, {"", ""}), "12 of 200 trials per arm finished (summary above)");
  EXPECT_EQ(InterruptedValidateNote(report, 200, {"-", "t.csv"}),
            "12 of 200 trials per arm finished, written to t.csv with \"interrupted\": true");
  EXPECT_EQ(InterruptedValidateNote(report, 200, {"v.json", "t.csv"}),
            "12 of 200 trials per arm finished, written to v.json and t.csv with \"interrupted\": true");
}

TEST(Report, TheMagnitudeOptionSetsTheProtocol) {
  ProtocolParams base;
  base.directions = 30;
  EXPECT_EQ(WithMagnitudeOption(base, "").magnitude, base.magnitude);
  EXPECT_EQ(WithMagnitudeOption(base, "0.2").magnitude, 0.2);
  EXPECT_EQ(WithMagnitudeOption(base, "0.2").directions, 30);
  EXPECT_EQ(ThrownMessage([&] { WithMagnitudeOption(base, "0"); }), "--magnitude '0' must be greater than 0");
  EXPECT_NE(ThrownMessage([&] { WithMagnitudeOption(base, "5000"); }), "");  // over the protocol's bound
  base.directions = 3;
  EXPECT_NE(ThrownMessage([&] { WithMagnitudeOption(base, ""); }), "");  // the protocol is checked
}

TEST(ValidateReport, TwoEnginesArePairedTrialByTrial) {
  const auto a = MakeEngine("box2d");
  const auto b = MakeEngine("box2d");
  ValidateOptions options;
  options.object_path = "ellipse.csv";
  options.min_quality = 0.0;
  const ValidateReport r = RunValidateReport({a.get(), b.get()}, BuiltinJudgeObjects()[0], TinyValidation(), options);
  EXPECT_EQ(r.paired.size(), 6u);
  EXPECT_EQ(r.agreement.agree, 6);
  EXPECT_EQ(r.unpaired, 0);
  EXPECT_EQ(r.plan.min_quality, 0.0);
  EXPECT_EQ(Lines(r.csv), 1 + 2 * 6);
  EXPECT_EQ(r.csv.rfind("engine,arm,", 0), 0u);
  const json j = json::parse(r.json);
  EXPECT_EQ(j["engine"], "box2d,box2d");
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["cross_engine_agree"], 6);
  EXPECT_NE(r.summary.find("engines agree on 6/6 trials = 1.000 (unpaired 0)\n"), std::string::npos);
  EXPECT_THROW(RunValidateReport({}, BuiltinJudgeObjects()[0], TinyValidation(), options), InputError);
  // A list of three: every two paired, one JSON entry per pair.
  const ValidateReport three =
      RunValidateReport({a.get(), b.get(), a.get()}, BuiltinJudgeObjects()[0], TinyValidation(), options);
  EXPECT_EQ(three.paired.size(), 6u);  // the first pair's
  EXPECT_EQ(Lines(three.csv), 1 + 3 * 6);
  const json j3 = json::parse(three.json);
  ASSERT_EQ(j3["pairs"].size(), 3u);
  for (const auto& pair : j3["pairs"]) EXPECT_EQ(pair["cross_engine_agree"], 6);
  EXPECT_EQ(j3["runs"].size(), 3u);
  EXPECT_NE(three.summary.find("box2d and box2d agree on 6/6 trials"), std::string::npos) << three.summary;
}

TEST(SimulateReport, JsonIsTheTrialAndEnginesAreCompared) {
  const auto a = MakeEngine("box2d");
  const auto b = MakeEngine("box2d");
  const Object ellipse = BuiltinJudgeObjects()[0];
  const std::array<double, 3> s = {3.5, 17.2, 30.1};
  const SimulateReport one = RunSimulateReport({a.get()}, ellipse, "e.csv", s, 0.5, ProtocolParams{}, std::nullopt);
  ASSERT_EQ(one.runs.size(), 1u);
  const json j = json::parse(one.json);
  EXPECT_EQ(j["held"].get<bool>(), one.runs[0].trial.held);
  EXPECT_EQ(j["held_directions"], one.runs[0].trial.held_directions);
  EXPECT_EQ(j["per_direction"].size(), 26u);
  EXPECT_EQ(j["analytic_fc"].get<bool>(), one.runs[0].grasp.analytic_fc);
  // The verdict lines, the hold criterion with its units, then each failed
  // direction by number with its margins.
  EXPECT_NE(one.summary.find("\nheld: displacement <= "), std::string::npos) << one.summary;
  EXPECT_NE(one.summary.find(" object units (0.02 engine units; one engine unit is "), std::string::npos)
      << one.summary;
  int failed = 0;
  for (size_t k = 1; k < one.runs[0].trial.runs.size(); ++k) {
    if (one.runs[0].trial.runs[k].held) continue;
    ++failed;
    EXPECT_NE(one.summary.find("  failed direction " + std::to_string(k) + " ("), std::string::npos) << one.summary;
  }
  EXPECT_EQ(Lines(one.summary), 4 + failed);
  // A grasp lost in the settle: one line for the undisturbed run, one for
  // every direction that failed with it.
  ProtocolParams strong;
  strong.magnitude = 0.6;
  const SimulateReport weak =
      RunSimulateReport({a.get()}, ellipse, "e.csv", {3.5, 4.5, 5.5}, 0.5, strong, std::nullopt);
  if (!weak.runs[0].trial.undisturbed_held) {
    EXPECT_NE(weak.summary.find("  failed undisturbed: displacement "), std::string::npos) << weak.summary;
    EXPECT_NE(weak.summary.find("exactly as the undisturbed run: the grasp was lost before the disturbance"),
              std::string::npos)
        << weak.summary;
  }
  // The trial's verdict opens the JSON, keys and values as VerdictJson writes them.
  const ReportJson ordered = ReportJson::parse(one.json);
  const ReportJson verdict_keys = VerdictJson(one.runs[0].trial);
  auto key = ordered.begin();
  for (auto it = verdict_keys.begin(); it != verdict_keys.end(); ++it, ++key) {
    ASSERT_NE(key, ordered.end());
    EXPECT_EQ(key.key(), it.key());
    EXPECT_EQ(key.value(), it.value());
  }
  EXPECT_EQ(key.key(), "analytic_fc");

  const SimulateReport two =
      RunSimulateReport({a.get(), b.get()}, ellipse, "e.csv", s, 0.5, ProtocolParams{}, std::nullopt);
  EXPECT_TRUE(two.agree);
  EXPECT_EQ(two.held, one.runs[0].trial.held);
  const json both = json::parse(two.json);
  EXPECT_EQ(both["runs"].size(), 2u);
  EXPECT_EQ(both["runs"][0], j);
  const std::string verdict = one.runs[0].trial.held ? " held" : " not held";
  EXPECT_NE(two.summary.find("engines agree: box2d" + verdict + ", box2d" + verdict + "\n"), std::string::npos);
  EXPECT_THROW(RunSimulateReport({}, ellipse, "e.csv", s, 0.5, ProtocolParams{}, std::nullopt), InputError);
}

TEST(SimulateReport, ContactsAreThreePositions) {
  EXPECT_EQ(ParseContacts("12.5,27,+34"), (std::array<double, 3>{12.5, 27.0, 34.0}));
  const auto message = [](const std::string& text) { return ThrownMessage([&] { (void)ParseContacts(text); }); };
  EXPECT_EQ(message("1,2"), "--contacts '1,2': need exactly three positions s1,s2,s3");
  EXPECT_EQ(message("1,2,3,"), "--contacts '1,2,3,': need exactly three positions s1,s2,s3");
  EXPECT_EQ(message(""), "--contacts '': need exactly three positions s1,s2,s3");
  EXPECT_EQ(message("1,x,3"), "--contacts position 2 'x' is not a number");
  EXPECT_EQ(message(",2,3"), "--contacts position 1 '' is not a number");
  EXPECT_EQ(message("1,2,inf"), "--contacts position 3 'inf' is not finite");
}

}  // namespace
}  // namespace trigrasp::sim
