// Tests of plan_report.hpp (the report, JSON and figures of `trigrasp
// plan`) and of the helpers it brought beside their kin: FormatCellRun
// (interval.hpp) and WriteFilesAtomic (atomic_file.hpp).

#include "trigrasp/planner_report/plan_report.hpp"

#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/text.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <string>

namespace trigrasp {
namespace {

// The paper's Example 1 planned by Algorithm 2, as `plan --method paper` plans it.
Plan PaperPlan(const Object& o) {
  PlannerOptions options;
  options.with_partition = true;
  return MakeRegionPlanner("paper")->Run(o, 0.3, options);
}

TEST(PlanReport, PaperExampleOneShowsThePublishedCellsAndRegions) {
  const Object o = MakeEllipse(40, 1, 3);
  const Plan plan = PaperPlan(o);
  const PlanRequest request{"ellipse40", "scenarios/objects/ellipse40.csv", 3, 8, 0};
  const std::string text = FormatPlanReport(o, plan, request);
  EXPECT_EQ(text.rfind("trigrasp plan: ellipse40 (scenarios/objects/ellipse40.csv), N = 40 points, mu = 0.3", 0), 0u)
      << text;
  EXPECT_NE(text.find("maximum C = 4"), std::string::npos) << text;
  // The paper's two cells (Section IV) are among the cells of maximum C.
  EXPECT_NE(text.find("[12..18]    [4..10]     4"), std::string::npos) << text;
  EXPECT_NE(text.find("[24..30]    [12..18]    4"), std::string::npos) << text;
  EXPECT_NE(text.find("Best: I = [24, 29], J = [13, 18], K = [39, 3] (shortest region 5 samples, verified; certified "
                      "arcs "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(", method paper, minimum quality Q = 0 (plain force closure)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("Algorithm 2 on up to 8 of these cells"), std::string::npos);
  // paper claims no optimality; the timing table closes the report.
  EXPECT_EQ(text.find("Optimal:"), std::string::npos);
  EXPECT_NE(text.find("\nTiming (microseconds)\n  partition (Algorithm 1, T_pn)"), std::string::npos);
  EXPECT_NE(text.find("arc certificate"), std::string::npos);
}

// On a regular polygon every edge is P / N: an arc of L positions is 100 L / N
// percent of P, which the report states beside each certified arc's length.
TEST(PlanReport, EachCertifiedArcIsGivenInSamplesAndInPercentOfThePerimeter) {
  const Object circle = MakeEllipse(40, 2, 2);
  PlannerOptions options;
  options.with_partition = true;
  const Plan plan = MakeRegionPlanner("optimal")->Run(circle, 0.4, options);
  ASSERT_FALSE(plan.grasps.empty());
  const std::string text = FormatPlanReport(circle, plan, {"c", "c.csv", 3, 8, options.node_budget});
  int rows = 0;
  for (const IndependentRegions& g : plan.grasps) {
    if (!g.arcs_certified) continue;
    std::string samples, shares;
    for (size_t k = 0; k < 3; ++k) {
      if (k > 0) {
        samples += ", ";
        shares += ", ";
      }
      samples += Shortest(std::round(g.arcs[k].length * 100.0) / 100.0);
      shares += Fixed(100.0 * g.arcs[k].length / 40, 1);
      shares += '%';
    }
    EXPECT_NE(text.find(samples + " samples (" + shares + " of P)"), std::string::npos) << samples << "\n" << text;
    ++rows;
  }
  EXPECT_GT(rows, 0);
  EXPECT_NE(
      text.find("shortest region " + std::to_string(plan.grasps[0].min_region) + " samples, verified; certified arcs "),
      std::string::npos)
      << text;
}

TEST(PlanReport, OptimalStatesItsProofAndTpnOnlyLeavesTheRegionsOut) {
  const Object o = MakeEllipse(40, 1, 3);
  PlannerOptions options;
  options.with_partition = true;
  const Plan optimal = MakeRegionPlanner("optimal")->Run(o, 0.3, options);
  const std::string text = FormatPlanReport(o, optimal, {"e", "e.csv", 3, 8, options.node_budget});
  EXPECT_NE(text.find("largest certified regions, no cell boundaries"), std::string::npos);
  EXPECT_NE(text.find("Optimal: no grasp has a longer shortest region (proven)"), std::string::npos) << text;

  options.max_grasps = 0;
  const Plan tpn = MakeRegionPlanner("paper")->Run(o, 0.3, options);
  const std::string only = FormatPlanReport(o, tpn, {"e", "e.csv", 0, 8, 0});
  EXPECT_EQ(only.find("Independent regions"), std::string::npos);
  EXPECT_EQ(only.find("arc certificate"), std::string::npos);
  EXPECT_NE(only.find("Cells of maximum C"), std::string::npos);
}

TEST(PlanReport, JsonHoldsEveryCellAndTheGraspsOneBased) {
  const Object o = MakeEllipse(40, 1, 3);
  const Plan plan = PaperPlan(o);
  const std::string text = FormatPlanJson(o, plan, {"ellipse40", "x/ellipse40.csv", 3, 8, 0});
  // One cell or grasp per line, everything else on its key's line.
  EXPECT_EQ(text.rfind("{\n  \"object\": \"ellipse40\",\n  \"source\": \"x/ellipse40.csv\",\n  \"points\": 40,\n", 0),
            0u)
      << text.substr(0, 200);
  EXPECT_NE(text.find("\n  \"cells\": [\n    {\"i\":"), std::string::npos);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["mu"], 0.3);
  EXPECT_EQ(j["method"], "paper");
  EXPECT_EQ(j["max_c"], 4);
  EXPECT_EQ(j["cells"].size(), plan.partition->cells.size());
  ASSERT_EQ(j["grasps"].size(), plan.grasps.size());
  EXPECT_EQ(j["grasps"][0]["I"], nlohmann::json::array({24, 29}));
  EXPECT_EQ(j["grasps"][0]["K"], nlohmann::json::array({39, 3}));
  EXPECT_EQ(j["grasps"][0]["cell"]["i"], nlohmann::json::array({24, 30}));
  EXPECT_FALSE(j.contains("upper_bound"));  // paper claims no bound
  EXPECT_TRUE(j["timings_us"].contains("total"));
}

TEST(PlanReport, FiguresAreOnePerPartitionAndOnePerGrasp) {
  const Object o = MakeEllipse(40, 1, 3);
  const Plan plan = PaperPlan(o);
  const auto files = RenderPlanFigures(o, plan, {"ellipse40", "e.csv", 3, 8, 0}, "figs");
  ASSERT_EQ(files.size(), 2 + plan.grasps.size());
  EXPECT_EQ(files[0].first, (std::filesystem::path("figs") / "ppn.svg").string());
  EXPECT_EQ(files[1].first, (std::filesystem::path("figs") / "tpn.svg").string());
  EXPECT_EQ(files[2].first, (std::filesystem::path("figs") / "regions-1.svg").string());
  for (const auto& [path, svg] : files) EXPECT_NE(svg.find("<svg"), std::string::npos) << path;
  EXPECT_NE(files[2].second.find("Independent regions, grasp 1 (cell "), std::string::npos);
}

TEST(PlanReport, APlanWithoutItsPartitionIsRefused) {
  const Object o = MakeEllipse(40, 1, 3);
  Plan plan = PaperPlan(o);
  plan.partition.reset();
  EXPECT_THROW(FormatPlanReport(o, plan, {}), InputError);
  EXPECT_THROW(FormatPlanJson(o, plan, {}), InputError);
}

TEST(ObjectIo, ObjectFileLabelIsTheFileStem) {
  EXPECT_EQ(ObjectFileLabel("scenarios/objects/blob223.csv"), "blob223");
  EXPECT_EQ(ObjectFileLabel("blob"), "blob");
  EXPECT_EQ(ObjectFileLabel("/"), "/");
}

TEST(Interval, CellRunIsThePapersNotation) {
  EXPECT_EQ(FormatCellRun({11, 7}, 40), "[12..18]");
  EXPECT_EQ(FormatCellRun({38, 5}, 40), "[39..3]");
  EXPECT_EQ(FormatCellRun({4, 1}, 40), "[5]");
  EXPECT_EQ(FormatCellRun({4, 0}, 40), "[]");
}

TEST(AtomicFile, WriteFilesAtomicWritesAllOrNothing) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("trigrasp-write-all-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteFilesAtomic({{(dir / "a.txt").string(), "A"}, {(dir / "b.txt").string(), "B"}});
  EXPECT_EQ(ReadFileText((dir / "a.txt").string()), "A");
  EXPECT_EQ(ReadFileText((dir / "b.txt").string()), "B");
  // The second target is a directory: the call fails and the first file it wrote is gone.
  fs::create_directories(dir / "blocked");
  EXPECT_THROW(WriteFilesAtomic({{(dir / "c.txt").string(), "C"}, {(dir / "blocked").string(), "D"}}), InputError);
  EXPECT_FALSE(fs::exists(dir / "c.txt"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trigrasp
