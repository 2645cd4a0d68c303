// Friction lower than planned: the friction_error axis of experiment specs
// (the engines simulate mu (1 - delta) while the planner keeps mu), the
// planned friction margin of both planners (plan at mu (1 - D)), and the
// report's friction threshold. The experiment runs here use an ANALYTIC
// STAND-IN (held = exact force closure at the simulated friction): they check
// the matrix, the labels, the fingerprints and the threshold arithmetic, not
// physics. The physics is checked in every engine: the disc's breaking torque
// and the friction threshold of the judge's grasps at the lowered mu.

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/experiment/spec.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/text.hpp"

#include "support/engine_test.hpp"
#include "support/files.hpp"
#include "support/messages.hpp"
#include "support/stand_in_backend.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace trigrasp::experiment {
namespace {

using trigrasp::testing::AnalyticStandIn;
using trigrasp::testing::Slurp;
using trigrasp::testing::Snapshot;

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using trigrasp::testing::ThrownMessage;

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A spec whose matrix line FRICTION (empty: none) is replaced.
std::string SpecText(const std::string& friction, const std::string& methods = R"(["regions", "random_fc"])",
                     int trials = 12) {
  return "seed = 3\ntrials = " + std::to_string(trials) +
         "\n[[objects]]\nfile = \"ellipse.csv\"\n[matrix]\nmu = [0.5]\nmethods = " + methods +
         "\nposition_error = [0.0, 0.02]\n" + friction + "\nmagnitude = [0.05]\nengines = [\"box2d\"]\n";
}

class FrictionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trigrasp_friction_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    WriteFileAtomic((dir_ / "ellipse.csv").string(), FormatObjectCsv(MakeEllipse(40, 1.0, 3.0)));
  }
  void TearDown() override { fs::remove_all(dir_); }

  ExperimentSpec Parse(const std::string& text) const { return ParseSpec(text, "spec.toml", dir_.string()); }

  RunStats Run(const ExperimentSpec& spec, const std::string& out, std::atomic<long long>* calls = nullptr) const {
    RunOptions o;
    o.out_dir = (dir_ / out).string();
    o.threads = 2;
    o.quiet = true;
    o.log = [](const std::string&) {};
    return RunExperiment(spec, AnalyticStandIn(spec, calls), o);
  }

  fs::path dir_;
};

TEST_F(FrictionTest, TheAxisIsReadAndItsBoundsNamed) {
  EXPECT_EQ(Parse(SpecText("")).friction_error, std::vector<double>{0.0});
  EXPECT_EQ(Parse(SpecText("friction_error = [0.0, 0.1, 0.2, 0.3]")).friction_error,
            (std::vector<double>{0.0, 0.1, 0.2, 0.3}));
  // The friction line is line 9 of SpecText.
  const auto error = [&](const std::string& line) { return ThrownMessage([&] { Parse(SpecText(line)); }); };
  EXPECT_EQ(error("friction_error = [0.1, 1.0]"),
            "spec.toml:9: key 'matrix.friction_error[1]': 1 is out of range [0, 1)");
  EXPECT_EQ(error("friction_error = [-0.1]"),
            "spec.toml:9: key 'matrix.friction_error[0]': -0.1 is out of range [0, 1)");
  EXPECT_EQ(error("friction_error = [0.1, 0.1]"),
            "spec.toml:9: key 'matrix.friction_error': lists a value twice (entry 1)");
  EXPECT_EQ(error("friction_error = []"),
            "spec.toml:9: key 'matrix.friction_error': is empty: the matrix would have no cells");
  EXPECT_EQ(error("friction_error = [\"low\"]"),
            "spec.toml:9: key 'matrix.friction_error[0]': expected a number, got a string");
}

TEST_F(FrictionTest, MarginArmsNameTheirPlanner) {
  const ExperimentSpec s =
      Parse(SpecText("", R"(["optimal_regions", "optimal_fm0.2_regions", "paper_fm0.10_centres", "random_fc"])"));
  ASSERT_EQ(s.methods.size(), 4u);
  EXPECT_EQ(s.methods[1].planner, "optimal_fm0.2");
  EXPECT_EQ(s.methods[1].name, "optimal_fm0.2_regions");
  EXPECT_EQ(s.methods[2].planner, "paper_fm0.1");  // the label is canonical, the name as written
  EXPECT_EQ(s.methods[2].method, Method::kCentres);
  EXPECT_EQ(SpecPlanners(s), (std::vector<std::string>{"optimal", "optimal_fm0.2", "paper_fm0.1"}));
  for (const std::string& label : SpecPlanners(s)) EXPECT_EQ(PlannerLabel(ParsePlannerLabel(label)), label);
  EXPECT_EQ(ParsePlannerLabel("paper_fm0.25").friction_margin, 0.25);
  EXPECT_NE(ThrownMessage([] { ParsePlannerLabel("optimal_fm"); }), "");
  EXPECT_NE(ThrownMessage([] { ParsePlannerLabel("greedy"); }), "");
  const auto error = [&](const std::string& methods) { return ThrownMessage([&] { Parse(SpecText("", methods)); }); };
  EXPECT_TRUE(std::regex_search(error(R"(["optimal_fm1.5_regions"])"),
                                std::regex("^spec.toml:7: key 'matrix.methods\\[0\\]': method 'optimal_fm1.5_regions': "
                                           "friction margin must be in \\[0, 1\\).*got 1.5$")))
      << error(R"(["optimal_fm1.5_regions"])");
  EXPECT_NE(error(R"(["optimal_fmx_regions"])").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(error(R"(["optimal_regions", "optimal_fm0_regions"])").find("is the same arm as 'optimal_regions'"),
            std::string::npos);
}

TEST_F(FrictionTest, LabelsIdsAndPairedContacts) {
  const ExperimentSpec s = Parse(SpecText("friction_error = [0.0, 0.2]"));
  const std::vector<MatrixCell> cells = EnumerateCells(s);
  ASSERT_EQ(cells.size(), 2u * 2u * 2u);  // methods x errors x friction errors
  // Canonical order: the friction error varies after the positioning error.
  EXPECT_EQ(CellId(s, cells[0]), "ellipse_mu0.5_regions_e0_m0.05_box2d");
  EXPECT_EQ(CellId(s, cells[1]), "ellipse_mu0.5_regions_e0_f0.2_m0.05_box2d");
  EXPECT_EQ(CellId(s, cells[2]), "ellipse_mu0.5_regions_e0.02_m0.05_box2d");
  const CellLabels low = LabelCell(s, cells[1]), nominal = LabelCell(s, cells[0]);
  EXPECT_EQ(low.friction_error, "0.2");
  EXPECT_EQ(nominal.friction_error, "0");
  EXPECT_EQ(RowName(low), "ellipse mu=0.5 regions error=0 friction_error=0.2 magnitude=0.05 box2d");
  EXPECT_EQ(RowName(nominal), "ellipse mu=0.5 regions error=0 magnitude=0.05 box2d");
  EXPECT_EQ(PlotFileTag(low), "ellipse_mu0.5_box2d_f0.2");
  EXPECT_EQ(PlotFileTag(nominal), "ellipse_mu0.5_box2d");
  // Trial t has the same contacts at every friction error (paired).
  EXPECT_EQ(ContactStream(low), ContactStream(nominal));
  EXPECT_EQ(CellTrialSeed(3, low, 4), CellTrialSeed(3, nominal, 4));
}

TEST_F(FrictionTest, SpecsWithoutTheAxisRunAsBeforeAndTheAxisIsFingerprinted) {
  Run(Parse(SpecText("")), "none");
  Run(Parse(SpecText("friction_error = [0.0]")), "zero");
  EXPECT_EQ(Snapshot(dir_ / "none"), Snapshot(dir_ / "zero"));
  const json none = json::parse(Slurp(dir_ / "none" / "experiment.json"));
  EXPECT_FALSE(none.at("matrix").contains("friction_error"));
  EXPECT_EQ(Slurp(dir_ / "none" / "summary.csv").find("friction"), std::string::npos);

  Run(Parse(SpecText("friction_error = [0.0, 0.3]")), "axis");
  const json axis = json::parse(Slurp(dir_ / "axis" / "experiment.json"));
  std::map<std::string, std::string> before, after;
  for (const auto& c : none.at("cells")) before[c.at("id").get<std::string>()] = c.at("fingerprint");
  for (const auto& c : axis.at("cells")) after[c.at("id").get<std::string>()] = c.at("fingerprint");
  ASSERT_EQ(after.size(), 2 * before.size());
  for (const auto& [id, fingerprint] : before) EXPECT_EQ(after.at(id), fingerprint) << id;  // resumable
  std::set<std::string> distinct;
  for (const auto& [id, fingerprint] : after) distinct.insert(fingerprint);
  EXPECT_EQ(distinct.size(), after.size());
  // The friction error's cells are labelled in trials.csv and every table.
  EXPECT_NE(Slurp(dir_ / "axis" / "trials.csv").find("\nellipse,0.5,regions,0,0.3,0.05,box2d,1,"), std::string::npos);
  EXPECT_EQ(Slurp(dir_ / "axis" / "summary.csv").rfind("object,mu,method,position_error,friction_error,", 0), 0u);
  EXPECT_NE(Slurp(dir_ / "axis" / "table2.md").find("ellipse, mu = 0.5, box2d, friction error 0.3"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "axis" / "plots" / "rate_vs_error_ellipse_mu0.5_box2d_f0.3.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "axis" / "friction.md"));
  EXPECT_TRUE(fs::exists(dir_ / "axis" / "plots" / "pooled_rate_vs_friction.svg"));
  EXPECT_FALSE(fs::exists(dir_ / "none" / "friction.md"));
}

// A folder written before the friction axis: trials.csv and the cell files
// without the friction_error column. It reads as friction error 0 (the
// summary, the agreement check); a rerun runs its cells again, as for any
// column added later, and writes the same rows with the column.
TEST_F(FrictionTest, AFolderWithoutTheColumnReadsAsZeroAndRerunsToTheSameRows) {
  const ExperimentSpec spec = Parse(SpecText(""));
  Run(spec, "out");
  const fs::path out = dir_ / "out";
  const std::string trials = Slurp(out / "trials.csv");
  const auto drop_column = [](const std::string& text) {  // the fifth column of each line of @p text
    std::string result;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> f = SplitLine(line);
      if (line[0] != '#') f.erase(f.begin() + 4);
      std::string joined;
      for (size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
      result += (line[0] == '#' ? line : joined) + "\n";
    }
    return result;
  };
  const std::string legacy = drop_column(trials);
  EXPECT_EQ(legacy.rfind("object,mu,method,position_error,magnitude,engine,trial,", 0), 0u);
  WriteFileAtomic((out / "trials.csv").string(), legacy);
  for (const auto& e : fs::directory_iterator(out / "cells")) {
    // Fingerprint line and rows without the column, end line recomputed.
    const std::string text = Slurp(e.path());
    const std::string body = drop_column(text.substr(0, text.rfind("# end rows=")));
    long long rows = 0;
    for (char ch : body) rows += ch == '\n';
    WriteFileAtomic(e.path().string(),
                    body + "# end rows=" + std::to_string(rows - 2) + " fnv1a=" + Hex64(Fnv1a64(body)) + "\n");
  }
  EXPECT_EQ(SummarizeFolder(out.string()).size(), 4u);
  EXPECT_EQ(ThrownMessage([&] { CheckFolderAgreement(out.string()); }), "");
  const std::vector<SummaryRow> rows = SummarizeFolder(out.string());
  for (const SummaryRow& r : rows) EXPECT_EQ(r.friction_error, "0");
  std::atomic<long long> calls{0};
  const RunStats again = Run(spec, "out", &calls);
  EXPECT_EQ(calls.load(), static_cast<long long>(again.cells) * spec.trials);
  EXPECT_EQ(Slurp(out / "trials.csv"), trials);
}

// The threshold along the friction error, against a brute-force scan of the
// held counts of trials.csv: the first crossing of 0.95 interpolated, and
// the levels whose Wilson bounds confidently hold and break.
TEST_F(FrictionTest, FrictionThresholdAgainstABruteForceScan) {
  const ExperimentSpec spec = Parse(SpecText("friction_error = [0.0, 0.1, 0.2, 0.35, 0.5, 0.65, 0.8]",
                                             R"(["regions", "optimal_fm0.3_regions", "random_fc"])", 30));
  Run(spec, "out");
  const fs::path out = dir_ / "out";
  // Held and valid per method, positioning error and friction error.
  std::map<std::string, std::map<double, std::pair<long long, long long>>> counts;
  std::istringstream csv(Slurp(out / "trials.csv"));
  std::string line;
  std::getline(csv, line);
  std::map<std::string, size_t> at;
  const std::vector<std::string> header = SplitLine(line);
  for (size_t i = 0; i < header.size(); ++i) at[header[i]] = i;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = SplitLine(line);
    if (f[at["status"]] != "ok") continue;
    auto& c = counts[f[at["method"]] + "|" + f[at["position_error"]]][std::stod(f[at["friction_error"]])];
    c.first += f[at["held"]] == "1";
    ++c.second;
  }
  const json analysis = json::parse(Slurp(out / "analysis.json"));
  ASSERT_TRUE(analysis.contains("pooled_friction"));
  ASSERT_EQ(analysis.at("pooled_friction").size(), 3u * 2u);  // methods x positioning errors
  const auto v = [](double x) -> json {
    if (std::isinf(x)) return x < 0 ? "below the grid" : "above the grid";
    return std::stod(Printf("%.6g", x));
  };
  int crossings = 0;
  for (const auto& j : analysis.at("pooled_friction")) {
    const auto& levels = counts.at(j.at("method").get<std::string>() + "|" + j.at("position_error").get<std::string>());
    std::vector<double> e, rate, lo, hi;
    for (const auto& [x, c] : levels) {
      e.push_back(x);
      rate.push_back(static_cast<double>(c.first) / static_cast<double>(c.second));
      lo.push_back(sim::WilsonInterval(c.first, c.second).first);
      hi.push_back(sim::WilsonInterval(c.first, c.second).second);
    }
    const double inf = std::numeric_limits<double>::infinity();
    double estimate = inf, high = inf, low = -inf;
    for (size_t k = 0; k < e.size(); ++k) {
      if (rate[k] >= 0.95) continue;
      estimate = k == 0 ? -inf : e[k - 1] + (rate[k - 1] - 0.95) / (rate[k - 1] - rate[k]) * (e[k] - e[k - 1]);
      break;
    }
    for (size_t k = 0; k < e.size() && high == inf; ++k)
      if (hi[k] < 0.95) high = e[k];
    for (size_t k = 0; k < e.size(); ++k)
      if (e[k] < high && lo[k] >= 0.95) low = e[k];
    crossings += std::isfinite(estimate) ? 1 : 0;
    EXPECT_EQ(j.at("estimate"), v(estimate)) << j.dump();
    EXPECT_EQ(j.at("high"), v(high)) << j.dump();
    EXPECT_EQ(j.at("low"), v(low)) << j.dump();
    EXPECT_EQ(j.at("levels").size(), e.size());
  }
  EXPECT_GT(crossings, 0);  // the scan has something to check
  const std::string md = Slurp(out / "friction.md");
  for (const char* m : {"| regions |", "| optimal_fm0.3_regions |", "| random_fc |"})
    EXPECT_NE(md.find(m), std::string::npos) << m << "\n" << md;
}

// The margin costs region size: the optimal planner's shortest region never
// grows with the margin (force closure at a lower mu is force closure at a
// higher one), and a plan with margin D is the plan at mu (1 - D).
TEST(FrictionMargin, PlansAtTheLoweredFrictionAndCostsRegionSize) {
  const Object ellipse = MakeEllipse(40, 1.0, 3.0);
  for (const std::string& method : RegionPlannerNames()) {
    const auto planner = MakeRegionPlanner(method);
    PlannerOptions options;
    options.friction_margin = 0.2;
    const Plan with = planner->Run(ellipse, 0.5, options);
    options.friction_margin = 0.0;
    const Plan lowered = planner->Run(ellipse, 0.4, options);
    EXPECT_EQ(with.mu, 0.5);
    EXPECT_EQ(with.friction_margin, 0.2);
    ASSERT_EQ(with.grasps.size(), lowered.grasps.size()) << method;
    for (size_t g = 0; g < with.grasps.size(); ++g) {
      EXPECT_EQ(with.grasps[g].I, lowered.grasps[g].I);
      EXPECT_EQ(with.grasps[g].J, lowered.grasps[g].J);
      EXPECT_EQ(with.grasps[g].K, lowered.grasps[g].K);
      for (size_t f = 0; f < 3; ++f) {
        EXPECT_EQ(with.grasps[g].arcs[f].begin, lowered.grasps[g].arcs[f].begin);
        EXPECT_EQ(with.grasps[g].arcs[f].length, lowered.grasps[g].arcs[f].length);
      }
    }
  }
  const auto optimal = MakeRegionPlanner("optimal");
  int previous = std::numeric_limits<int>::max();
  for (const double margin : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    PlannerOptions options;
    options.friction_margin = margin;
    const Plan p = optimal->Run(ellipse, 0.5, options);
    ASSERT_FALSE(p.grasps.empty()) << margin;
    EXPECT_LE(p.grasps[0].min_region, previous) << margin;
    previous = p.grasps[0].min_region;
  }
  PlannerOptions bad;
  bad.friction_margin = 1.0;
  EXPECT_EQ(ThrownMessage([&] { optimal->Run(ellipse, 0.5, bad); }),
            "friction margin must be in [0, 1) (mu (1 - friction margin) is the friction used), got 1");
}

}  // namespace
}  // namespace trigrasp::experiment

namespace trigrasp::sim {
namespace {

using FrictionErrorInEveryEngine = EngineTest;

// The disc's breaking torque follows the simulated friction: 3 mu (1 - delta)
// F R, not the planned 3 mu F R: at delta = 0.4 it breaks at 0.6 of the
// torque it holds at the planned mu (the preload is the same, computed at
// the planned mu).
TEST_P(FrictionErrorInEveryEngine, DiscBreaksAtTheSimulatedFriction) {
  const DiscTorqueCheck low = CheckDiscTorque(*engine_, 128, 0.5, ProtocolParams{}, 7, 0.4);
  const DiscTorqueCheck planned = CheckDiscTorque(*engine_, 128, 0.5, ProtocolParams{}, 7, 0.0);
  EXPECT_TRUE(low.pass) << low.ratio[0] << " " << low.ratio[1];
  EXPECT_NEAR(low.predicted_torque, 0.6 * planned.predicted_torque, 1e-9 * planned.predicted_torque);
  for (size_t k = 0; k < 2; ++k) {
    RecordProperty(k == 0 ? "breaking_ratio_plus" : "breaking_ratio_minus",
                   Printf("%.4f", low.breaking_torque[k] / planned.breaking_torque[k]));
    EXPECT_NEAR(low.breaking_torque[k] / planned.breaking_torque[k], 0.6, 0.06)
        << low.breaking_torque[k] << " vs " << planned.breaking_torque[k];
  }
}

// The judge's threshold grasps (critical friction mu* known), planned at
// 4 mu*: held where the simulated mu (1 - delta) is 2 mu*, failed where it
// is mu* / 2; the engine's scene and the analytic verdict are at mu (1 - delta).
TEST_P(FrictionErrorInEveryEngine, ThresholdGraspsHoldAboveTheirCriticalFrictionOnly) {
  JudgeConfig config;
  config.seed = 6;
  config.threshold_triples_per_object = 4;
  std::vector<SimObject> objects;
  for (const auto& o : BuiltinJudgeObjects()) objects.push_back(PrepareObject(o));
  const double skin = engine_->Info().polygon_skin;
  const std::vector<LabelledWork> work = DrawThresholdWork(objects, config, skin);
  ASSERT_EQ(work.size(), 24u);
  int held_above = 0, held_below = 0, pairs = 0;
  for (size_t k = 0; k < work.size(); k += 2) {
    const LabelledWork& w = work[k];
    const double mu_star = 0.5 * w.mu;
    for (const double delta : {0.5, 0.875}) {
      const GraspSetup g = PrepareGrasp(objects[w.object], w.s, 4.0 * mu_star, config.params, skin, delta);
      EXPECT_DOUBLE_EQ(g.scene.mu, 4.0 * mu_star * (1.0 - delta));
      EXPECT_EQ(g.mu, 4.0 * mu_star);
      EXPECT_EQ(g.analytic_fc, delta == 0.5);
      const bool held = RunTrial(*engine_, objects[w.object], g, config.params).held;
      (delta == 0.5 ? held_above : held_below) += held ? 1 : 0;
    }
    ++pairs;
  }
  RecordProperty("held_at_2_mu_star", std::to_string(held_above) + "/" + std::to_string(pairs));
  RecordProperty("held_at_half_mu_star", std::to_string(held_below) + "/" + std::to_string(pairs));
  EXPECT_EQ(held_below, 0);
  EXPECT_GE(held_above, pairs - 1) << held_above << "/" << pairs;
}

TRIGRASP_INSTANTIATE_FOR_ENGINES(FrictionErrorInEveryEngine);

}  // namespace
}  // namespace trigrasp::sim
