// Tests of scaling_study.hpp: the stages `trigrasp scaling` and
// bench_scaling time, the exponent fit, the study loop with its planner
// budget and Ctrl-C, and the rendering of its four files.

#include "trigrasp/planner_report/scaling_study.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

namespace trigrasp {
namespace {

std::string Scratch() {
  return (std::filesystem::temp_directory_path() / ("trigrasp-scaling-test-" + std::to_string(::getpid()) + ".csv"))
      .string();
}

TEST(ScalingStudy, ObjectsSizesAndStages) {
  EXPECT_EQ(ScalingObjects(), (std::vector<std::string>{"ellipse", "irregular"}));
  EXPECT_EQ(ScalingStages(),
            (std::vector<std::string>{"read", "tpn", "read+tpn", "paper", "optimal", "plan", "brute"}));
  EXPECT_TRUE(StageUsesEveryCore("plan"));
  EXPECT_FALSE(StageUsesEveryCore("optimal"));
  EXPECT_EQ(ScalingSizes(400), (std::vector<int>{40, 100, 223, 400}));
  EXPECT_EQ(ScalingSizes(1'000'000).back(), 1'000'000);
  EXPECT_EQ(MakeScalingObject("ellipse", 40).size(), 40);
  EXPECT_EQ(MakeScalingObject("irregular", 100).name, "irregular");
  EXPECT_THROW(MakeScalingObject("disc", 40), InputError);
}

TEST(ScalingStudy, EveryStageRunsOnTheObjectAndItsFile) {
  const Object o = MakeScalingObject("ellipse", 40);
  const std::string csv = Scratch();
  WriteFileAtomic(csv, FormatObjectCsv(o));
  EXPECT_EQ(RunScalingStage("read", o, csv, 0.3), "40 points");
  EXPECT_NE(RunScalingStage("tpn", o, csv, 0.3).find(" runs, "), std::string::npos);
  EXPECT_NE(RunScalingStage("read+tpn", o, csv, 0.3).find(" cells"), std::string::npos);
  EXPECT_NE(RunScalingStage("paper", o, csv, 0.3).find("3 grasps, best min region "), std::string::npos);
  const std::string optimal = RunScalingStage("optimal", o, csv, 0.3);
  EXPECT_NE(optimal.find("(gap 0)"), std::string::npos) << optimal;
  // On every core the same grasps.
  EXPECT_EQ(RunScalingStage("plan", o, csv, 0.3), optimal);
  // The optimal planner's best equals the brute-force optimum.
  const std::string brute = RunScalingStage("brute", o, csv, 0.3);
  const std::string best = optimal.substr(std::string("best min region ").size(), optimal.find(',') - 16);
  EXPECT_EQ(brute, "optimum min region " + best);
  EXPECT_THROW(RunScalingStage("sort", o, csv, 0.3), InputError);
  std::filesystem::remove(csv);
}

TEST(ScalingStudy, FitRecoversAPowerLawAndIgnoresTinyTimes) {
  std::vector<ScalingTiming> all;
  for (int n : {100, 1000, 10000}) all.push_back({"ellipse", "tpn", n, 1e-8 * n * n, 0, 1, ""});
  all.push_back({"ellipse", "tpn", 10, 1e-6, 0, 1, ""});    // below 50 us: left out
  all.push_back({"irregular", "tpn", 100, 1.0, 0, 1, ""});  // another object
  const ScalingFit f = FitScalingExponent(all, "ellipse", "tpn");
  EXPECT_NEAR(f.exponent, 2.0, 1e-9);
  EXPECT_EQ(f.points, 3);
  EXPECT_EQ(f.n_min, 100);
  EXPECT_EQ(f.n_max, 10000);
  EXPECT_TRUE(std::isnan(FitScalingExponent(all, "irregular", "tpn").exponent));  // one point
}

TEST(ScalingStudy, StudyTimesEveryStageUpToItsLimitsAndRenders) {
  ScalingOptions options;
  options.max_n = 100;
  options.brute_max_n = 40;
  options.min_time_s = 0.0;
  // No planner may stop on a predicted time: which stages run must not depend
  // on the machine's speed (PlannerBudgetAndStop tests the budget).
  options.plan_budget_s = std::numeric_limits<double>::infinity();
  options.scratch_csv = Scratch();
  std::vector<std::string> log;
  StudyControl control;
  control.log = [&](const std::string& line) { log.push_back(line); };
  const ScalingResult r = RunScalingStudy(options, control);
  EXPECT_EQ(r.sizes_total, 4);
  EXPECT_EQ(r.sizes_done, 4);
  EXPECT_FALSE(r.interrupted());
  EXPECT_FALSE(std::filesystem::exists(options.scratch_csv));
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0], "scaling: ellipse N = 40");
  // 6 stages at each of 4 sizes, brute force at N = 40 only.
  EXPECT_EQ(r.timings.size(), 4u * 6u + 2u);
  for (const auto& t : r.timings) {
    EXPECT_EQ(t.repeats, 1);
    EXPECT_GE(t.cpu_s, 0.0);
    EXPECT_EQ(StageSeconds(t), t.stage == "plan" ? t.wall_s : t.cpu_s);
    if (t.stage == "brute") {
      EXPECT_EQ(t.n, 40);
    }
  }
  const ScalingFiles files = RenderScalingStudy(r, options, "out/bench");
  EXPECT_NE(files.csv.find("\nobject,stage,n,cpu_s,wall_s,repeats,note\nellipse,read,40,"), std::string::npos);
  EXPECT_NE(files.md.find("| ellipse | 100 |"), std::string::npos);
  EXPECT_NE(files.md.find("Regenerate with `trigrasp scaling --out out/bench`."), std::string::npos);
  EXPECT_EQ(files.md.find("Interrupted"), std::string::npos);
  EXPECT_NE(files.svg.find("<svg"), std::string::npos);
  EXPECT_NE(files.svg.find("ellipse optimal"), std::string::npos);
  const auto j = nlohmann::json::parse(files.json);
  EXPECT_EQ(j["timings"].size(), r.timings.size());
  EXPECT_TRUE(j["fits"].contains("irregular/optimal"));
  const auto in = files.InFolder("out/bench");
  ASSERT_EQ(in.size(), 4u);
  EXPECT_EQ(in[0].first, "out/bench/scaling.csv");
  EXPECT_EQ(in[0].second, files.csv);
  EXPECT_EQ(in[1].first, "out/bench/scaling.json");
  EXPECT_EQ(in[1].second, files.json);
  EXPECT_EQ(in[2].first, "out/bench/scaling.md");
  EXPECT_EQ(in[2].second, files.md);
  EXPECT_EQ(in[3].first, "out/bench/scaling.svg");
  EXPECT_EQ(in[3].second, files.svg);
}

TEST(ScalingStudy, PlannerBudgetAndStop) {
  ScalingOptions options;
  options.max_n = 100;
  options.brute_max_n = 0;
  options.min_time_s = 0.0;
  options.plan_budget_s = 0.0;  // every later size is predicted beyond it
  options.scratch_csv = Scratch();
  const ScalingResult r = RunScalingStudy(options);
  for (const auto& t : r.timings) {
    if (t.stage == "paper" || t.stage == "optimal" || t.stage == "plan") {
      EXPECT_EQ(t.n, 40) << t.object << " " << t.stage;
    }
  }
  const std::atomic<bool> stop{true};
  StudyControl control;
  control.stop = &stop;
  const ScalingResult none = RunScalingStudy(options, control);
  EXPECT_TRUE(none.interrupted());
  EXPECT_TRUE(none.timings.empty());
  EXPECT_EQ(
      InterruptedScalingNote(none, "out"),
      "0 of " + std::to_string(none.sizes_total) +
          " sizes measured, written to out/scaling.md (marked partial), scaling.csv, scaling.json and scaling.svg");
  options.max_n = 39;
  EXPECT_THROW(RunScalingStudy(options), InputError);
}

}  // namespace
}  // namespace trigrasp
