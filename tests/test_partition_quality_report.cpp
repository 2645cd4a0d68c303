// Tests of partition_quality_report.hpp: the study of `trigrasp quality`
// measures every object at every mu in order, stops cleanly, and renders
// the numbers MeasurePartitionQuality gives into its three files.

#include "trigrasp/planner_report/partition_quality_report.hpp"

#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp {
namespace {

QualityStudy SmallStudy() {
  QualityStudy study;
  study.inputs.push_back({"e40", "ellipse", MakeEllipse(40, 1, 3)});
  study.inputs.push_back({"star60", "star", SampleFourierCurve(StarCurve(5, 0.15), 60, "star60")});
  study.mus = {0.3, 0.5};
  study.mu_texts = {"0.3", "0.5"};
  return study;
}

TEST(PartitionQualityReport, MeasuresEveryObjectAndMuInOrder) {
  QualityStudy study = SmallStudy();
  std::vector<std::string> lines;
  long long last_done = -1;
  StudyControl control;
  control.log = [&](const std::string& line) { lines.push_back(line); };
  control.progress = [&](long long done, long long total, double work_done, double work_total) {
    EXPECT_EQ(total, 4);
    EXPECT_GT(done, last_done);
    EXPECT_LT(work_done, work_total);
    last_done = done;
  };
  RunQualityStudy(study, control);
  ASSERT_EQ(study.rows.size(), 4u);
  EXPECT_FALSE(study.interrupted());
  EXPECT_EQ(study.rows[1].input, 0u);
  EXPECT_EQ(study.rows[1].mu, 0.5);
  EXPECT_EQ(study.rows[2].input, 1u);
  // The measurement is MeasurePartitionQuality's, the reflex count the generator's.
  const PartitionQuality direct = MeasurePartitionQuality(study.inputs[1].object, 0.3);
  EXPECT_EQ(study.rows[2].quality.marked, direct.marked);
  EXPECT_EQ(study.rows[2].quality.admitting, direct.admitting);
  EXPECT_EQ(study.rows[2].reflex_vertices, CountReflexVertices(study.inputs[1].object.points));
  EXPECT_EQ(study.rows[0].reflex_vertices, 0);  // an ellipse is convex
  // Every wrongly marked pair once, sorted.
  for (const auto& row : study.rows) {
    EXPECT_GE(row.wrong.size(), row.quality.wrong.size());
    for (size_t k = 1; k < row.wrong.size(); ++k) {
      EXPECT_TRUE(row.wrong[k - 1].i < row.wrong[k].i ||
                  (row.wrong[k - 1].i == row.wrong[k].i && row.wrong[k - 1].j < row.wrong[k].j));
    }
  }
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("e40 mu=0.3: soundness ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[0], QualityRowLine(study, study.rows[0]));
}

TEST(PartitionQualityReport, RendersTheMeasuredNumbers) {
  QualityStudy study = SmallStudy();
  RunQualityStudy(study);
  const QualityFiles files = RenderQualityStudy(study);
  const auto j = nlohmann::json::parse(files.json);
  EXPECT_EQ(j["command_line"], "trigrasp quality --mu 0.3 0.5");
  EXPECT_FALSE(j["interrupted"].get<bool>());
  ASSERT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["rows"][2]["object"], "star60");
  EXPECT_EQ(j["rows"][2]["points"], 60);
  EXPECT_EQ(j["rows"][2]["marked"], study.rows[2].quality.marked);
  EXPECT_EQ(j["rows"][2]["wrong_pairs"].size(), study.rows[2].wrong.size());
  EXPECT_NE(files.md.find("| e40 | 40 | 0 | 0.3 | 780 |"), std::string::npos) << files.md;
  EXPECT_NE(files.md.find("- star60: star\n"), std::string::npos);
  EXPECT_EQ(files.md.find("Interrupted"), std::string::npos);
  size_t wrong = 0;
  for (const auto& row : study.rows) wrong += row.wrong.size();
  EXPECT_EQ(files.csv.rfind("object,mu,i,j,c,cell_c\n", 0), 0u);
  EXPECT_EQ(static_cast<size_t>(std::count(files.csv.begin(), files.csv.end(), '\n')), wrong + 1);
}

TEST(PartitionQualityReport, AStopBeforeTheFirstPairLeavesAPartialReport) {
  QualityStudy study = SmallStudy();
  const std::atomic<bool> stop{true};
  StudyControl control;
  control.stop = &stop;
  RunQualityStudy(study, control);
  EXPECT_TRUE(study.rows.empty());
  EXPECT_TRUE(study.interrupted());
  const QualityFiles files = RenderQualityStudy(study);
  EXPECT_NE(files.md.find("**Interrupted: partial.** 0 of 4 object and mu pairs measured."), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(files.json)["interrupted"].get<bool>());
  EXPECT_EQ(InterruptedQualityNote(study, "out"),
            "0 of 4 object and mu pairs measured, written to out/quality.md (marked partial), quality.json and "
            "wrong_pairs.csv");
}

TEST(PartitionQualityReport, InputsFromAFolderAndTheFilesInAFolder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("trigrasp_quality_inputs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteFileAtomic((dir / "b40.csv").string(), FormatObjectCsv(MakeEllipse(40, 1.0, 2.0)));
  WriteFileAtomic((dir / "a30.csv").string(), FormatObjectCsv(MakeEllipse(30, 1.0, 3.0)));
  WriteFileAtomic((dir / "note.txt").string(), "not an object");
  const std::vector<QualityInput> inputs = QualityObjectInputs(dir.string());
  ASSERT_EQ(inputs.size(), 2u);  // in name order, the .csv files only
  EXPECT_EQ(inputs[0].label, "a30");
  EXPECT_EQ(inputs[0].source, "scenarios/objects/a30.csv");  // no machine path
  EXPECT_EQ(inputs[0].object.size(), 30);
  EXPECT_EQ(inputs[1].label, "b40");
  EXPECT_THROW(QualityObjectInputs((dir / "none").string()), InputError);
  fs::remove_all(dir);

  const QualityFiles files{"md", "json", "csv"};
  const auto in = files.InFolder("out");
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[0], (std::pair<std::string, std::string>{"out/quality.md", "md"}));
  EXPECT_EQ(in[1], (std::pair<std::string, std::string>{"out/quality.json", "json"}));
  EXPECT_EQ(in[2], (std::pair<std::string, std::string>{"out/wrong_pairs.csv", "csv"}));
}

TEST(PartitionQualityReport, RefusesNegativeThreadsAndTakesZeroAsEveryCore) {
  QualityStudy study = SmallStudy();
  study.threads = -1;
  EXPECT_THROW(RunQualityStudy(study), InputError);
  QualityStudy all = SmallStudy();
  all.threads = 0;
  RunQualityStudy(all);
  EXPECT_EQ(all.threads, ResolveThreads(0));
  QualityStudy one = SmallStudy();
  one.threads = 1;
  RunQualityStudy(one);
  ASSERT_EQ(all.rows.size(), one.rows.size());
  for (size_t i = 0; i < all.rows.size(); ++i) EXPECT_EQ(all.rows[i].wrong.size(), one.rows[i].wrong.size());
}

}  // namespace
}  // namespace trigrasp
