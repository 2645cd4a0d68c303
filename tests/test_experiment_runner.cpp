// The experiment machinery: determinism whatever the thread count, shards
// that merge to the bytes of the unsharded run, resuming from finished
// cells, and the report rendered from the CSV alone. Trials here come from
// an ANALYTIC STAND-IN (held = exact force closure at the contacts), not
// from a physics engine: these tests check the matrix, shard and merge
// machinery only, and nothing they produce is a result.

#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/regression.hpp"
#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/experiment/spec.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/progress.hpp"

#include "support/files.hpp"
#include "support/messages.hpp"
#include "support/stand_in_backend.hpp"
#include "support/test_objects.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

namespace trigrasp::experiment {
namespace {

using trigrasp::testing::AnalyticStandIn;
using trigrasp::testing::Slurp;
using trigrasp::testing::Snapshot;

namespace fs = std::filesystem;

// The arc a region [a, b] (1-based, inclusive, wrapping) stands for, in
// percent of the perimeter: half the edge into a, the edges from a to b,
// half the edge out of b.
double RegionPercentOfPerimeter(const Object& o, int a, int b) {
  const int n = o.size();
  const auto edge = [&](int k) {
    return (o.points[static_cast<size_t>((k + 1) % n)] - o.points[static_cast<size_t>(k % n)]).norm();
  };
  double perimeter = 0.0;
  for (int k = 0; k < n; ++k) perimeter += edge(k);
  double length = 0.0;  // from sample a to sample b
  for (int k = a - 1; k != b - 1; k = (k + 1) % n) length += edge(k);
  return 100.0 * length / perimeter;
}

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trigrasp_runner_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    WriteFileAtomic((dir_ / "ellipse.csv").string(), FormatObjectCsv(MakeEllipse(40, 1.0, 3.0)));
    spec_ = ParseSpec(R"(seed = 9
trials = 7
[[objects]]
file = "ellipse.csv"
paper = "Example 1"
[[objects.published]]
cell_i = "[24..30]"
cell_j = "[12..18]"
I = "[24, 29]"
J = "[13, 18]"
K = "[39, 3]"
shortest = 5
[matrix]
mu = [0.3]
methods = ["regions", "centres", "best_quality", "random_fc"]
position_error = [0.0, 0.03]
magnitude = [0.05, 0.5]
engines = ["box2d"]
)",
                      "unit.toml", dir_.string());
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunStats Run(const std::string& out, int threads, Shard shard = {}, bool restart = false,
               std::atomic<long long>* calls = nullptr, std::vector<std::string>* log = nullptr,
               const std::atomic<bool>* stop = nullptr) {
    RunOptions o;
    o.out_dir = (dir_ / out).string();
    o.threads = threads;
    o.shard = shard;
    o.restart = restart;
    o.force = force_;
    o.quiet = true;
    o.control.stop = stop;
    o.log = [log](const std::string& line) {
      if (log) log->push_back(line);
    };
    return RunExperiment(spec_, AnalyticStandIn(spec_, calls), o);
  }
  std::string Dir(const std::string& name) const { return (dir_ / name).string(); }
  bool force_ = false;  ///< RunOptions::force of Run.

  fs::path dir_;
  ExperimentSpec spec_;
};

TEST_F(RunnerTest, SameBytesWhateverTheThreadCount) {
  Run("one", 1);
  Run("three", 3);
  const auto a = Snapshot(dir_ / "one"), b = Snapshot(dir_ / "three");
  EXPECT_EQ(a, b);
  // 4 methods x 2 errors (the regions too) x 2 magnitudes cells.
  EXPECT_EQ(a.count("cells/ellipse_mu0.3_regions_e0_m0.05_box2d.csv"), 1u);
  EXPECT_EQ(a.count("cells/ellipse_mu0.3_regions_e0.03_m0.05_box2d.csv"), 1u);
  for (const char* f :
       {"trials.csv", "summary.csv", "summary.json", "table1.md", "table1.tex", "table2.md", "table2.tex",
        "experiment.json", "planning.json", "plots/rate_vs_error_ellipse_mu0.3_box2d.svg",
        "plots/rate_vs_magnitude_ellipse_mu0.3_box2d.svg", "figures/ellipse_mu0.3_regions.svg", "thresholds.md",
        "appendix.md", "pairwise.md", "analysis.json", "plots/pooled_rate_vs_error.svg"}) {
    EXPECT_EQ(a.count(f), 1u) << f;
  }
  const auto rows = SummarizeTrials(a.at("trials.csv"), "trials.csv");
  EXPECT_EQ(rows.size(), 16u);
  for (const auto& r : rows) EXPECT_EQ(r.trials, 7);
}

TEST_F(RunnerTest, ShardsMergeToTheUnshardedBytes) {
  Run("whole", 2);
  for (int k = 1; k <= 3; ++k) Run("shard" + std::to_string(k), 1, Shard{k, 3});
  // A shard alone has only its own cells, and says which shard it is.
  EXPECT_LT(Snapshot(dir_ / "shard2").size(), Snapshot(dir_ / "whole").size());
  EXPECT_EQ(ReadShardMarker(Dir("shard2")).k, 2);
  EXPECT_EQ(ReadShardMarker(Dir("shard2")).n, 3);
  EXPECT_EQ(ReadShardMarker(Dir("whole")).n, 1);
  const MergeResult r = MergeExperiments({Dir("shard1"), Dir("shard2"), Dir("shard3")}, Dir("merged"));
  EXPECT_TRUE(r.missing.empty());
  EXPECT_EQ(r.cells, 16);
  EXPECT_EQ(Snapshot(dir_ / "merged"), Snapshot(dir_ / "whole"));
  // A complete report never says "missing" or "PARTIAL"; every method has
  // the error axis, so nothing is "-" (not in the matrix) either.
  const std::string t2 = Slurp(dir_ / "whole" / "table2.md");
  EXPECT_EQ(t2.find("missing |"), std::string::npos);
  EXPECT_EQ(t2.find("PARTIAL"), std::string::npos);
  EXPECT_EQ(t2.find("| - |"), std::string::npos);
  EXPECT_EQ(t2.find("in region"), std::string::npos);
}

// Arms of both planners in one matrix: both are planned, Table I lists each
// planner's grasps, the regions arms at error 0 are certified, and the
// analysis covers every method; the bytes still do not depend on threads.
TEST_F(RunnerTest, ArmsOfBothPlannersAndTheAnalysis) {
  spec_.methods = {Arm{Method::kRegions, "paper", "paper_regions"}, Arm{Method::kCentres, "paper", "paper_centres"},
                   Arm{Method::kRegions, "optimal", "optimal_regions"}, Arm{Method::kRandomFc, "", "random_fc"}};
  spec_.planner = "paper";
  spec_.min_quality = 0.0;  // plain force closure: the paper planner finds the ellipse's regions
  Run("one", 1);
  Run("two", 2);
  const auto a = Snapshot(dir_ / "one");
  EXPECT_EQ(a, Snapshot(dir_ / "two"));
  EXPECT_EQ(a.count("figures/ellipse_mu0.3_regions.svg"), 1u);          // the paper planner's ([planner] method)
  EXPECT_EQ(a.count("figures/ellipse_mu0.3_optimal_regions.svg"), 1u);  // the other's
  const std::string t1 = a.at("table1.md");
  EXPECT_NE(t1.find("| ours (paper), rank 1 |"), std::string::npos) << t1;
  EXPECT_NE(t1.find("| ours (optimal), rank 1 |"), std::string::npos) << t1;
  EXPECT_NE(t1.find("'paper' and 'optimal' planners"), std::string::npos) << t1;
  const auto meta = nlohmann::json::parse(a.at("experiment.json"));
  EXPECT_EQ(meta.at("planner").at("planners"), (nlohmann::json{"paper", "optimal"}));
  EXPECT_EQ(meta.at("matrix").at("arms").at(2).at("planner"), "optimal");
  for (const auto& r : SummarizeTrials(a.at("trials.csv"), "trials.csv")) {
    if (r.method.find("regions") != std::string::npos && r.position_error == "0") {
      EXPECT_EQ(r.analytic_fc, r.valid) << "certified arcs: " << RowName(r);
    }
  }
  const auto analysis = nlohmann::json::parse(a.at("analysis.json"));
  EXPECT_EQ(analysis.at("pooled").size(), 4u * 2);  // methods x magnitudes (1 mu, 1 engine)
  EXPECT_EQ(analysis.at("pairwise").size(), 6u);    // 4 choose 2
  EXPECT_EQ(analysis.at("seed"), 9);
  for (const char* m : {"paper_regions", "paper_centres", "optimal_regions", "random_fc"}) {
    EXPECT_NE(a.at("thresholds.md").find("| " + std::string(m) + " |"), std::string::npos) << m;
    EXPECT_NE(a.at("plots/pooled_rate_vs_error.svg").find("series-" + std::string(m)), std::string::npos) << m;
  }
}

using testing::ThrownMessage;

TEST_F(RunnerTest, MergeRefusesAnIncompleteSetUnlessPartial) {
  for (int k = 1; k <= 3; ++k) Run("shard" + std::to_string(k), 1, Shard{k, 3});
  // Shard 3 not given: refused, naming the shard and its cells, nothing written.
  const std::string m = ThrownMessage([&] { MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("refused")); });
  EXPECT_NE(m.find("incomplete"), std::string::npos) << m;
  EXPECT_NE(m.find("shard 3/3 not given"), std::string::npos) << m;
  EXPECT_NE(m.find("ellipse_mu0.3_regions_e0.03_m0.05_box2d"), std::string::npos) << m;  // cell index 2: shard 3
  EXPECT_NE(m.find("--partial"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
  // A shard folder that lacks one of its cells (a task killed mid-way).
  fs::remove(dir_ / "shard2" / "cells" / "ellipse_mu0.3_regions_e0_m0.5_box2d.csv");  // cell index 1
  const std::string lacks = ThrownMessage([&] {
    MergeExperiments({Dir("shard1"), Dir("shard2"), Dir("shard3")}, Dir("refused"));
  });
  EXPECT_NE(lacks.find("shard 2/3 (" + Dir("shard2") + ") lacks 1 cells: ellipse_mu0.3_regions_e0_m0.5_box2d"),
            std::string::npos)
      << lacks;
  // --partial merges what is there, and every table says so.
  const MergeResult r = MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("partial"), true);
  ASSERT_FALSE(r.missing.empty());
  const ReportInfo info = WriteReport(Dir("partial"));
  EXPECT_EQ(info.missing, r.missing);
  const std::string note = "PARTIAL: " + std::to_string(r.missing.size()) + " of 16 cells of the matrix missing";
  for (const char* f : {"table1.md", "table1.tex", "table2.md", "table2.tex", "summary.json",
                        "plots/rate_vs_error_ellipse_mu0.3_box2d.svg", "thresholds.md", "appendix.md", "pairwise.md",
                        "analysis.json", "plots/pooled_rate_vs_error.svg"}) {
    EXPECT_NE(Slurp(dir_ / "partial" / f).find(note), std::string::npos) << f;
  }
  // A missing cell says so; "-" (not in the matrix) is never used for it:
  // every method of this matrix has every error.
  const std::string t2 = Slurp(dir_ / "partial" / "table2.md");
  EXPECT_NE(t2.find("| missing |"), std::string::npos) << t2;
  EXPECT_EQ(t2.find("| - |"), std::string::npos) << t2;
}

// What `trigrasp table` warns of a partial folder, and the regression check
// of a folder that experiment, merge and table run.
TEST_F(RunnerTest, APartialFolderIsNamedAndAFolderIsCheckedAgainstABaseline) {
  Run("whole", 2);
  Run("shard1", 1, Shard{1, 3});
  EXPECT_EQ(PartialFolderWarning(Dir("whole"), WriteReport(Dir("whole"))), "");
  const ReportInfo info = WriteReport(Dir("shard1"));
  ASSERT_FALSE(info.missing.empty());
  EXPECT_EQ(PartialFolderWarning(Dir("shard1"), info),
            Dir("shard1") + " is partial: " + std::to_string(info.missing.size()) +
                " of 16 cells of the matrix missing (it is shard 1/3: merge the shards with trigrasp merge); the "
                "tables say so");
  EXPECT_EQ(PartialFolderWarning(Dir("whole"), ReportInfo{16, {"a", "b"}}),
            Dir("whole") + " is partial: 2 of 16 cells of the matrix missing; the tables say so");

  const std::string baseline = Dir("baseline.json");
  WriteGateBaseline(spec_, Dir("whole"), baseline);
  const FolderCheck pass = CheckFolder(Dir("whole"), baseline, &spec_);
  EXPECT_TRUE(pass.failures.empty()) << pass.summary;
  EXPECT_EQ(pass.rows, SummarizeFolder(Dir("whole")).size());
  EXPECT_GT(pass.rows, 0u);
  EXPECT_FALSE(CheckFolder(Dir("shard1"), baseline).failures.empty());  // rows of the baseline missing
  EXPECT_TRUE(fs::is_regular_file(dir_ / "shard1" / "gate.md"));        // the summary of a failed check
  EXPECT_EQ(ThrownMessage([&] { CheckFolder(Dir("whole"), Dir("none.json")); }),
            "--check " + Dir("none.json") + ": baseline file does not exist");
  EXPECT_EQ(ThrownMessage([&] { ReadGateBaseline(Dir("whole")); }),
            "--check " + Dir("whole") + ": baseline file does not exist");
  // No baseline from a partial folder.
  EXPECT_NE(
      ThrownMessage([&] { WriteGateBaseline(spec_, Dir("shard1"), Dir("partial.json")); }).find("no baseline written"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(Dir("partial.json")));
}

// The commands' run: the protocol back end (a physics engine), the same
// bytes as RunExperiment on it, and the lines the command prints.
TEST_F(RunnerTest, TheCommandsRunIsRunExperimentOnTheProtocolAndItsLines) {
  spec_.trials = 1;
  RunOptions options;
  options.out_dir = Dir("direct");
  options.threads = 2;
  options.quiet = true;
  RunExperiment(spec_, MakeProtocolBackend(spec_, 2), options);
  options.out_dir = Dir("command");
  options.quiet = false;  // the per-cell lines go to the log, not into any file
  InterruptGuard guard;
  const RunStats stats = RunExperimentWithProgress(spec_, options, "test");
  EXPECT_FALSE(stats.interrupted);
  EXPECT_EQ(stats.cells, 16);
  EXPECT_EQ(stats.trials_run, 16);
  auto direct = Snapshot(dir_ / "direct"), command = Snapshot(dir_ / "command");
  direct.erase("timing.json");  // wall times
  command.erase("timing.json");
  EXPECT_EQ(command, direct);

  options.shard = Shard{2, 3};
  RunStats s;
  s.cells = 6;
  s.cells_resumed = 2;
  s.cells_rerun = 1;
  s.cells_missing = 3;
  s.trials_run = 40;
  s.seconds = 1.25;
  EXPECT_EQ(RunStatsLine(spec_, options, s),
            "experiment unit: shard 2/3, 6 cells (2 resumed, 1 damaged and rerun), 40 "
            "trials run, 1.2 s on 2 threads -> " +
                Dir("command"));
  EXPECT_EQ(InterruptedRunNote(options, s),
            "3 of 6 cells of shard 2/3 finished (2 resumed, 40 trials run), written to " + Dir("command") +
                " with a partial trials.csv and report; rerun the same command to resume");
}

TEST_F(RunnerTest, MergeRefusesAnInconsistentSet) {
  for (int k = 1; k <= 2; ++k) Run("shard" + std::to_string(k), 1, Shard{k, 2});
  Run("third", 1, Shard{1, 3});
  EXPECT_NE(ThrownMessage([&] {
              MergeExperiments({Dir("shard1"), Dir("shard2"), Dir("third")}, Dir("m"));
            }).find("different splits"),
            std::string::npos);
  EXPECT_NE(ThrownMessage([&] {
              MergeExperiments({Dir("shard1"), Dir("shard2"), Dir("shard1")}, Dir("m"));
            }).find("shard 1/2 given twice"),
            std::string::npos);
  // A damaged cell file is refused, even though another copy could be missing.
  const fs::path cell = dir_ / "shard1" / "cells" / "ellipse_mu0.3_regions_e0_m0.05_box2d.csv";
  std::string text = Slurp(cell);
  text[text.size() / 2] = text[text.size() / 2] == '1' ? '2' : '1';
  WriteFileAtomic(cell.string(), text);
  const std::string m = ThrownMessage([&] { MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("m")); });
  EXPECT_NE(m.find("inconsistent"), std::string::npos) << m;
  EXPECT_NE(m.find(cell.string() + " altered"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
  // With --partial it is left out with a warning.
  const MergeResult r = MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("m"), true);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.missing, std::vector<std::string>{"ellipse_mu0.3_regions_e0_m0.05_box2d"});
}

TEST_F(RunnerTest, MergeOfCorruptFilesNamesThemAndWritesNothing) {
  for (int k = 1; k <= 2; ++k) Run("shard" + std::to_string(k), 1, Shard{k, 2});
  const auto merge_message = [&] {
    return ThrownMessage([&] { MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("m")); });
  };
  const auto both = [&](const std::string& file, const std::string& text) {
    for (const char* d : {"shard1", "shard2"}) WriteFileAtomic((dir_ / d / file).string(), text);
  };
  const std::string meta = Slurp(dir_ / "shard1" / "experiment.json");
  const std::string planning = Slurp(dir_ / "shard1" / "planning.json");
  // experiment.json cut short, in both folders (they must be identical).
  both("experiment.json", meta.substr(0, meta.size() / 2));
  std::string m = merge_message();
  EXPECT_NE(m.find(Dir("shard1") + "/experiment.json: not valid JSON (parse error"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
  // Valid JSON that lacks what the report reads.
  both("experiment.json", std::regex_replace(meta, std::regex("\"plot_magnitude\""), "\"plot_size\""));
  m = merge_message();
  EXPECT_NE(m.find(Dir("shard1") + "/experiment.json: key 'plot_magnitude' not found"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
  both("experiment.json", meta);
  // planning.json cut short: found by the report, which is rendered before anything is written.
  both("planning.json", planning.substr(0, planning.size() - 3));
  m = merge_message();
  EXPECT_NE(m.find(Dir("shard1") + "/planning.json: not valid JSON"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
  both("planning.json", planning);
  // A cell file whose checksum holds but whose rows the report cannot read.
  const fs::path cell = dir_ / "shard1" / "cells" / "ellipse_mu0.3_regions_e0_m0.05_box2d.csv";
  const std::string text = Slurp(cell);
  const std::string fingerprint = text.substr(0, text.find('\n') + 1);
  const CellCheck good = CheckCellFile(cell.string(), fingerprint, 7);
  ASSERT_EQ(good.status, CellCheck::Status::kGood);
  WriteFileAtomic(cell.string(),
                  FormatCellFile(fingerprint, std::regex_replace(good.rows, std::regex(",ok,"), ",maybe,")));
  m = merge_message();
  EXPECT_NE(m.find(cell.string() + " has a malformed row: " + cell.string() + ":3: unknown status 'maybe'"),
            std::string::npos)
      << m;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
  // With --partial it is left out like any damaged cell.
  const MergeResult r = MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("m"), true);
  EXPECT_EQ(r.missing, std::vector<std::string>{"ellipse_mu0.3_regions_e0_m0.05_box2d"});
  ASSERT_EQ(r.warnings.size(), 1u);
}

TEST_F(RunnerTest, NonFiniteStateStopsTheRunNamingTheCellAndTrial) {
  // The stand-in diverges on the third trial of the first cell at magnitude 0.5.
  TrialBackend b = AnalyticStandIn(spec_, nullptr);
  auto inner = b.run;
  auto count = std::make_shared<std::atomic<int>>(0);
  b.run = [inner, count](const TrialRequest& r) {
    if (r.magnitude == 0.5 && ++*count == 3) {
      throw sim::NonFiniteStateError("box2d: the object state is not finite (position nan, nan, angle nan)");
    }
    return inner(r);
  };
  RunOptions o;
  o.out_dir = Dir("out");
  o.threads = 1;
  o.quiet = true;
  std::string m;
  try {
    RunExperiment(spec_, b, o);
    ADD_FAILURE() << "a non-finite state passed";
  } catch (const sim::NonFiniteStateError& e) {
    m = e.what();
  }
  std::smatch cell;
  ASSERT_TRUE(std::regex_search(m, cell,
                                std::regex("^cell ([^ ]+_m0\\.5_box2d), trial 3 of 7: box2d: the object state "
                                           "is not finite")))
      << m;
  // No verdict of that cell anywhere: its file is not written, and trials.csv
  // and the partial report hold the cells finished before it, whole.
  EXPECT_FALSE(fs::exists(dir_ / "out" / "cells" / (cell[1].str() + ".csv")));
  const auto rows = SummarizeFolder(Dir("out"));
  ASSERT_FALSE(rows.empty());
  for (const auto& r : rows) {
    EXPECT_EQ(r.trials, 7) << RowName(r);
    EXPECT_NE(r.magnitude, "0.5") << RowName(r);
  }
  EXPECT_NE(Slurp(dir_ / "out" / "table2.md").find("PARTIAL"), std::string::npos);
  // They resume.
  std::atomic<long long> calls{0};
  const RunStats again = Run("out", 1, {}, false, &calls);
  EXPECT_GT(again.cells_resumed, 0);
  EXPECT_EQ(again.trials_run, 7LL * (again.cells - again.cells_resumed));
}

TEST_F(RunnerTest, ResumesFromFinishedCells) {
  std::atomic<long long> calls{0};
  Run("out", 2, {}, false, &calls);
  const long long first = calls.load();
  EXPECT_GT(first, 0);
  const auto before = Snapshot(dir_ / "out");
  // Nothing to do on a rerun.
  const RunStats again = Run("out", 2, {}, false, &calls);
  EXPECT_EQ(again.trials_run, 0);
  EXPECT_EQ(again.cells_resumed, again.cells);
  EXPECT_EQ(calls.load(), first);
  // An interrupted run: one cell file never written (and trials.csv, which
  // would otherwise give the cell back, not yet assembled).
  fs::remove(dir_ / "out" / "cells" / "ellipse_mu0.3_centres_e0.03_m0.5_box2d.csv");
  fs::remove(dir_ / "out" / "trials.csv");
  const RunStats resumed = Run("out", 1, {}, false, &calls);
  EXPECT_EQ(resumed.trials_run, 7);
  EXPECT_EQ(Snapshot(dir_ / "out"), before);
  // A different seed invalidates every finished cell (another spec: --force).
  spec_.seed = 10;
  force_ = true;
  const RunStats reseeded = Run("out", 2);
  EXPECT_EQ(reseeded.cells_resumed, 0);
  EXPECT_NE(Snapshot(dir_ / "out").at("trials.csv"), before.at("trials.csv"));
}

// A folder kept without cells/ (as results/ commits them: trials.csv holds
// every row) is resumed from its trials.csv, not run again: each cell file is
// written back from the cell's rows when experiment.json gave the cell the
// fingerprint it has now. A cell whose rows are not all there runs again.
TEST_F(RunnerTest, ResumesFromTrialsCsvWithoutCellFiles) {
  std::atomic<long long> calls{0};
  const RunStats first = Run("out", 2, {}, false, &calls);
  const long long simulated = calls.load();
  const auto before = Snapshot(dir_ / "out");
  fs::remove_all(dir_ / "out" / "cells");
  const RunStats again = Run("out", 2, {}, false, &calls);
  EXPECT_EQ(again.trials_run, 0);
  EXPECT_EQ(again.cells_resumed, first.cells);
  EXPECT_EQ(again.cells_from_trials, first.cells);
  EXPECT_EQ(calls.load(), simulated);
  EXPECT_EQ(Snapshot(dir_ / "out"), before);
  // One row gone from trials.csv: that cell alone runs again.
  fs::remove_all(dir_ / "out" / "cells");
  std::string csv = ReadFileText((dir_ / "out" / "trials.csv").string());
  const size_t second_row = csv.find('\n', csv.find('\n') + 1) + 1;
  csv.erase(second_row, csv.find('\n', second_row) + 1 - second_row);
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), csv);
  const RunStats damaged = Run("out", 2, {}, false, &calls);
  EXPECT_EQ(damaged.cells_from_trials, first.cells - 1);
  EXPECT_EQ(damaged.trials_run, spec_.trials);
  EXPECT_EQ(Snapshot(dir_ / "out"), before);
  // Another seed: the recorded fingerprints no longer match, nothing is taken.
  fs::remove_all(dir_ / "out" / "cells");
  spec_.seed = 10;
  force_ = true;
  const RunStats reseeded = Run("out", 2);
  EXPECT_EQ(reseeded.cells_from_trials, 0);
  EXPECT_EQ(reseeded.cells_resumed, 0);
}

// Nothing stale passes for new. A run of a changed spec into a folder kept
// without cells/ (as results/ commits them) is killed mid-run: at the moment
// of its first trial, which is where a kill lands, experiment.json and
// trials.csv already agree (trials.csv holds no row of the old seed), so the
// rerun resumes nothing stale and ends with a fresh run's bytes. A folder
// where they disagree (as an earlier version left it: the new experiment.json
// beside the old rows) is refused by table, naming the cells, and its rows are
// never resumed.
TEST_F(RunnerTest, StaleTrialsNeverPassForNew) {
  Run("out", 2);
  fs::remove_all(dir_ / "out" / "cells");
  const std::string old_csv = Slurp(dir_ / "out" / "trials.csv");
  spec_.seed = 10;
  force_ = true;
  Run("fresh", 2);
  RunOptions o;
  o.out_dir = Dir("out");
  o.threads = 1;
  o.quiet = true;
  o.force = true;
  std::atomic<bool> stop{false};
  o.control.stop = &stop;
  TrialBackend backend = AnalyticStandIn(spec_, nullptr);
  std::string at_first_trial;
  const auto run = backend.run;
  backend.run = [&](const TrialRequest& r) {
    if (!stop.exchange(true)) {  // the first trial: what a kill here would leave
      at_first_trial = ThrownMessage([&] { CheckFolderAgreement(Dir("out")); });
      const std::string csv = Slurp(dir_ / "out" / "trials.csv");
      EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1) << csv;  // the header: no row of seed 9 is left
    }
    return run(r);
  };
  const RunStats killed = RunExperiment(spec_, backend, o);
  EXPECT_TRUE(killed.interrupted);
  EXPECT_EQ(at_first_trial, "");  // no disagreement on disk at any point of the run
  EXPECT_EQ(killed.cells_from_trials, 0);
  const RunStats rerun = Run("out", 2);
  EXPECT_EQ(rerun.cells_from_trials, 0);
  EXPECT_EQ(Snapshot(dir_ / "out"), Snapshot(dir_ / "fresh"));

  // The folder an earlier version left: seed 10's experiment.json beside
  // seed 9's rows, no cells/.
  fs::remove_all(dir_ / "out" / "cells");
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), old_csv);
  const std::string m = ThrownMessage([&] { CheckFolderAgreement(Dir("out")); });
  EXPECT_TRUE(std::regex_search(m, std::regex("trials.csv disagrees with experiment.json in 16 cells: "
                                              "ellipse_mu0.3_regions_e0_m0.05_box2d \\(trial 1 has the seed of "
                                              "another run \\(not of seed 10\\)\\)")))
      << m;
  std::atomic<long long> calls{0};
  const RunStats resumed = Run("out", 2, {}, false, &calls);
  EXPECT_EQ(resumed.cells_from_trials, 0);  // the old rows are run again, not taken
  EXPECT_EQ(calls.load(), 16LL * spec_.trials);
  EXPECT_EQ(Snapshot(dir_ / "out"), Snapshot(dir_ / "fresh"));
}

// A folder written before the later columns of trials.csv (as results/
// commits them, without cells/) still reads: the same summary, no
// disagreement, and the agreement check still reads its trials and seeds.
TEST_F(RunnerTest, TableReadsAFolderWrittenBeforeTheLaterColumns) {
  Run("out", 1);
  const std::string csv = Slurp(dir_ / "out" / "trials.csv");
  const std::string columns =
      "object,mu,method,position_error,friction_error,magnitude,engine,trial,seed,s1,s2,s3,status,analytic_fc,held,"
      "held_directions,directions,max_displacement,max_rotation_deg,";
  ASSERT_EQ(csv.rfind(columns + "held_by_direction,breaking_magnitude,breaking_by_direction,note,quality_l1,", 0), 0u);
  // The stand-in back end gives no contacts and no sweep: the two breaking
  // fields and the 11 metric fields are empty.
  EXPECT_NE(csv.find(",ok,1,1,26,26,0,0," + std::string(26, 'H') + ",,," + std::string(11, ',') + "\n"),
            std::string::npos)
      << csv.substr(0, 600);
  // Drop the later columns of every line: held_by_direction (after the 19th
  // field), the two breaking columns after it, and the metric columns
  // (after the note); or only the two breaking columns.
  std::string earlier, without_sweep;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    size_t field = 0;
    for (int k = 0; k < 19; ++k) field = line.find(',', field) + 1;
    const size_t breaking = line.find(',', field);
    const size_t note = line.find(',', line.find(',', breaking + 1) + 1), end = line.find(',', note + 1);
    earlier += line.substr(0, field - 1) + line.substr(note, end - note) + "\n";
    without_sweep += line.substr(0, breaking) + line.substr(note) + "\n";
  }
  ASSERT_EQ(earlier.rfind(columns + "note\n", 0), 0u);
  ASSERT_EQ(without_sweep.rfind(columns + "held_by_direction,note,quality_l1,", 0), 0u);
  // A folder of the current format written before the sweep's columns (a
  // row without them is a row without a sweep) is resumed as it is: no
  // trial runs, and trials.csv gets the columns, empty.
  fs::remove_all(dir_ / "out" / "cells");
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), without_sweep);
  {
    std::atomic<long long> none{0};
    const RunStats resumed = Run("out", 1, {}, false, &none);
    EXPECT_EQ(none.load(), 0);
    EXPECT_EQ(resumed.cells_from_trials, 16);
    EXPECT_EQ(Slurp(dir_ / "out" / "trials.csv"), csv);
  }
  fs::remove_all(dir_ / "out" / "cells");
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), earlier);
  EXPECT_EQ(ThrownMessage([&] { CheckFolderAgreement(Dir("out")); }), "");
  const auto a = SummarizeTrials(csv, "new.csv"), b = SummarizeTrials(earlier, "earlier.csv");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].held, b[i].held);
    EXPECT_EQ(a[i].trials, b[i].trials);
  }
  EXPECT_TRUE(WriteReport(Dir("out")).missing.empty());
  // A run into the folder does not take its rows for rows of the current
  // format (they lack the later columns): every cell runs again, and the
  // folder is what the first run wrote.
  std::atomic<long long> calls{0};
  Run("out", 1, {}, false, &calls);
  EXPECT_EQ(calls.load(), 16LL * spec_.trials);
  EXPECT_EQ(Slurp(dir_ / "out" / "trials.csv"), csv);
  fs::remove_all(dir_ / "out" / "cells");
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), earlier);
  // A seed changed in the earlier file is still found.
  std::string wrong = earlier;
  const size_t row = wrong.find("\nellipse,0.3,centres,0,0,0.05,box2d,1,") + 1;
  wrong.insert(wrong.find(',', wrong.find(",box2d,1,", row) + 9), "7");
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), wrong);
  const std::string message = ThrownMessage([&] { CheckFolderAgreement(Dir("out")); });
  EXPECT_NE(message.find("has the seed of another run"), std::string::npos) << message;
}

// What else table refuses: rows that differ from their verified cell file,
// and rows of a cell experiment.json does not list.
TEST_F(RunnerTest, TableRefusesAFolderWhoseFilesDisagree) {
  Run("out", 1);
  EXPECT_EQ(ThrownMessage([&] { CheckFolderAgreement(Dir("out")); }), "");
  const std::string csv = Slurp(dir_ / "out" / "trials.csv");
  // One trial's held flag changed in trials.csv, not in its cell file.
  std::string changed = csv;
  const size_t row = changed.find("\nellipse,0.3,centres,0,0,0.05,box2d,1,") + 1;
  const size_t status = changed.find(",ok,", row) + 4;
  changed[status + 2] = changed[status + 2] == '1' ? '0' : '1';
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), changed);
  const std::string m = ThrownMessage([&] { CheckFolderAgreement(Dir("out")); });
  EXPECT_NE(m.find("in 1 cells: ellipse_mu0.3_centres_e0_m0.05_box2d (its rows differ from those of "
                   "cells/ellipse_mu0.3_centres_e0_m0.05_box2d.csv)"),
            std::string::npos)
      << m;
  // Rows of a cell the matrix does not have.
  std::string extra = csv;
  extra += "blob,0.3,centres,0,0,0.05,box2d,1,1,1,2,3,no_grasp,,,,,,,,\n";
  WriteFileAtomic((dir_ / "out" / "trials.csv").string(), extra);
  const std::string e = ThrownMessage([&] { CheckFolderAgreement(Dir("out")); });
  EXPECT_NE(e.find("rows of blob,0.3,centres,0,0,0.05,box2d, a cell experiment.json does not list"), std::string::npos)
      << e;
}

// No silent overwrite: a run of another spec into a folder is refused,
// naming both specs and what differs, and changes nothing; with force it
// replaces the folder, leaving exactly what a fresh run of the new spec
// writes (here the plots of the magnitude it no longer has are gone).
TEST_F(RunnerTest, AnotherSpecIsRefusedUnlessForced) {
  Run("out", 2);
  const auto before = Snapshot(dir_ / "out");
  spec_.seed = 11;
  spec_.magnitude = {0.05};
  std::atomic<long long> calls{0};
  const std::string m = ThrownMessage([&] { Run("out", 2, {}, false, &calls); });
  EXPECT_EQ(m, Dir("out") +
                   " holds the results of experiment 'unit' (unit.toml, seed 9), not of this run's experiment "
                   "'unit' (unit.toml, seed 11) (they differ in seed, matrix); pass --force to replace them, or "
                   "choose another --out");
  EXPECT_EQ(calls.load(), 0);
  EXPECT_EQ(Snapshot(dir_ / "out"), before);
  force_ = true;
  Run("out", 2);
  force_ = false;
  Run("fresh", 2);
  EXPECT_EQ(Snapshot(dir_ / "out"), Snapshot(dir_ / "fresh"));
  // The same spec read from another folder is the same spec: it resumes.
  const RunStats again = Run("out", 1);
  EXPECT_EQ(again.cells_resumed, again.cells);
}

// A cell file of another fingerprint than its folder's experiment.json is
// never merged: refused naming the folder and the cell, left out (with a
// warning) by --partial.
TEST_F(RunnerTest, MergeRefusesCellsOfAnotherFingerprint) {
  Run("shard1", 1, Shard{1, 2});
  Run("shard2", 1, Shard{2, 2});
  spec_.seed = 12;
  Run("other", 1, Shard{2, 2});
  const std::string id = "ellipse_mu0.3_regions_e0_m0.5_box2d";  // cell index 1: shard 2
  fs::copy_file(dir_ / "other" / "cells" / (id + ".csv"), dir_ / "shard2" / "cells" / (id + ".csv"),
                fs::copy_options::overwrite_existing);
  const std::string m = ThrownMessage([&] { MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("merged")); });
  EXPECT_NE(m.find(Dir("shard2") +
                   " holds cell files of another spec or planner than its experiment.json (1 cells: " + id + ")"),
            std::string::npos)
      << m;
  EXPECT_FALSE(fs::exists(dir_ / "merged"));
  const MergeResult r = MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("merged"), true);
  EXPECT_EQ(r.missing, std::vector<std::string>{id});
  ASSERT_EQ(r.warnings.size(), 1u);
}

// The temporaries a killed run leaves (*.tmp.PID) are removed by the next
// run into the folder and never copied by merge.
TEST_F(RunnerTest, OrphanTemporariesAreRemovedAndNeverMerged) {
  Run("shard1", 1, Shard{1, 2});
  Run("shard2", 1, Shard{2, 2});
  Run("whole", 1);
  WriteFileAtomic((dir_ / "shard1" / "figures" / "ellipse_mu0.3_regions.svg.tmp.4242").string(), "<svg");
  WriteFileAtomic((dir_ / "shard1" / "cells" / "x.csv.tmp.77").string(), "half");
  MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("merged"));
  EXPECT_EQ(Snapshot(dir_ / "merged"), Snapshot(dir_ / "whole"));
  const RunStats again = Run("shard1", 1, Shard{1, 2});
  EXPECT_EQ(again.trials_run, 0);
  EXPECT_FALSE(fs::exists(dir_ / "shard1" / "figures" / "ellipse_mu0.3_regions.svg.tmp.4242"));
  EXPECT_FALSE(fs::exists(dir_ / "shard1" / "cells" / "x.csv.tmp.77"));
}

// A name the file system cannot hold (a 225-byte object name makes cell
// file names over 255 bytes) is refused before planning or any trial.
TEST_F(RunnerTest, FileNamesOverTheFolderLimitAreRefusedBeforeWork) {
  spec_.objects[0].name = std::string(225, 'o');
  std::atomic<long long> calls{0};
  const std::string m = ThrownMessage([&] { Run("out", 1, {}, false, &calls); });
  EXPECT_TRUE(std::regex_search(m, std::regex("the file name cells/o{225}_mu0\\.3_regions_e0_m0\\.05_box2d\\.csv "
                                              "\\(\\d+ bytes with its temporary's suffix, path \\d+\\) is over what "
                                              "the folder allows \\(255 bytes a name, \\d+ a path\\); shorten the "
                                              "object name 'o{225}'")))
      << m;
  EXPECT_EQ(calls.load(), 0);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "experiment.json"));
}

// A planner change reruns exactly the cells whose contacts it changes: a
// cell's fingerprint holds what it takes from the plans (the certified arcs
// of the grasp the regions and centres arms use, best_quality's triple;
// random_fc takes nothing). A stand-in for changed planner code
// (RunOptions::plan_object) first shortens the certified arcs at one mu only,
// then moves the best triple at the other; each time exactly the cells that
// draw on what changed are run again, the others are resumed, and the folder
// ends with the bytes of a fresh run of the changed planner.
TEST_F(RunnerTest, APlanChangeRerunsExactlyTheCellsItAffects) {
  spec_.mu = {0.3, 0.5};
  using Planner = std::function<ObjectPlan(const ExperimentSpec&, int, double)>;
  const Planner shorter_arcs_at_05 = [](const ExperimentSpec& spec, int object, double mu) {
    ObjectPlan plan = PlanObject(spec, object, mu);
    if (mu == 0.5) {
      for (PlannerGrasps& p : plan.planners)
        for (IndependentRegions& g : p.grasps) g.arcs[0].length *= 0.5;
    }
    return plan;
  };
  const Planner also_other_best_at_03 = [shorter_arcs_at_05](const ExperimentSpec& spec, int object, double mu) {
    ObjectPlan plan = shorter_arcs_at_05(spec, object, mu);
    if (mu == 0.3 && plan.best) {
      const int n = spec.objects[static_cast<size_t>(object)].object.size();
      for (int& s : plan.best->samples) s = (s + 1) % n;
      std::sort(plan.best->samples.begin(), plan.best->samples.end());
    }
    return plan;
  };
  std::atomic<long long> calls{0};
  // The rows of the cells a run simulated, from its per-cell lines.
  const auto run = [&](const std::string& out, const Planner& planner) {
    std::set<std::string> ran;
    RunOptions o;
    o.out_dir = Dir(out);
    o.threads = 2;
    o.plan_object = planner;
    o.log = [&ran](const std::string& line) {
      const size_t from = line.find("] ") + 2;
      ran.insert(line.substr(from, line.find(": ", from) - from));
    };
    calls = 0;
    const RunStats s = RunExperiment(spec_, AnalyticStandIn(spec_, &calls), o);
    EXPECT_EQ(s.cells_rerun, 0);  // nothing damaged: a changed plan is another fingerprint
    EXPECT_EQ(s.trials_run, 7LL * static_cast<long long>(ran.size()));
    EXPECT_EQ(calls.load(), s.trials_run);
    EXPECT_EQ(s.cells_resumed, s.cells - static_cast<int>(ran.size()));
    return ran;
  };
  const auto rows_where = [this](const std::function<bool(const CellLabels&)>& affected) {
    std::set<std::string> rows;
    for (const MatrixCell& c : EnumerateCells(spec_)) {
      const CellLabels l = LabelCell(spec_, c);
      if (affected(l)) rows.insert(RowName(l));
    }
    return rows;
  };
  const std::set<std::string> all = run("out", nullptr);
  ASSERT_EQ(all.size(), 32u);
  const auto before = Snapshot(dir_ / "out");

  const std::set<std::string> arcs_changed = run("out", shorter_arcs_at_05);
  EXPECT_EQ(arcs_changed, rows_where([](const CellLabels& l) {
              return l.mu == "0.5" && (l.method == "regions" || l.method == "centres");
            }));
  EXPECT_EQ(arcs_changed.size(), 8u);
  run("fresh_arcs", shorter_arcs_at_05);
  const auto after_arcs = Snapshot(dir_ / "out");
  EXPECT_EQ(after_arcs, Snapshot(dir_ / "fresh_arcs"));
  // Shorter arcs move the regions and centres contacts, so those cells and
  // the planning file differ from the first run; every other cell is as it was.
  EXPECT_NE(after_arcs.at("planning.json"), before.at("planning.json"));
  for (const auto& [name, bytes] : before) {
    if (name.rfind("cells/", 0) != 0) continue;
    const bool moved =
        name.find("_mu0.5_regions_") != std::string::npos || name.find("_mu0.5_centres_") != std::string::npos;
    if (!moved) {
      EXPECT_EQ(after_arcs.at(name), bytes) << name;
    }
  }
  EXPECT_NE(after_arcs.at("cells/ellipse_mu0.5_centres_e0_m0.05_box2d.csv"),
            before.at("cells/ellipse_mu0.5_centres_e0_m0.05_box2d.csv"));

  const std::set<std::string> best_changed = run("out", also_other_best_at_03);
  EXPECT_EQ(best_changed, rows_where([](const CellLabels& l) { return l.mu == "0.3" && l.method == "best_quality"; }));
  EXPECT_EQ(best_changed.size(), 4u);
  run("fresh_best", also_other_best_at_03);
  EXPECT_EQ(Snapshot(dir_ / "out"), Snapshot(dir_ / "fresh_best"));
  // The same planner again: everything resumes.
  EXPECT_TRUE(run("out", also_other_best_at_03).empty());
}

TEST_F(RunnerTest, ResumeRerunsTruncatedAndAlteredCells) {
  std::atomic<long long> calls{0};
  Run("out", 2, {}, false, &calls);
  const auto before = Snapshot(dir_ / "out");
  const std::string name = "cells/ellipse_mu0.3_centres_e0.03_m0.05_box2d.csv";
  const fs::path cell = dir_ / "out" / name;
  const std::string& text = before.at(name);
  // Truncated: the fingerprint, the header and 3 of 7 rows.
  size_t cut = 0;
  for (int line = 0; line < 5; ++line) cut = text.find('\n', cut) + 1;
  WriteFileAtomic(cell.string(), text.substr(0, cut));
  std::vector<std::string> log;
  calls = 0;
  RunStats s = Run("out", 1, {}, false, &calls, &log);
  EXPECT_EQ(s.cells_rerun, 1);
  EXPECT_EQ(s.trials_run, 7);
  EXPECT_EQ(calls.load(), 7);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("warning: cell file " + cell.string() + " truncated: 3 of 7 rows"), std::string::npos)
      << log[0];
  EXPECT_EQ(Snapshot(dir_ / "out"), before);
  // Altered: one byte of a row changed (a held 1 becomes 0, or a digit of a seed).
  std::string altered = text;
  const size_t at = altered.find(",ok,1,1,");
  ASSERT_NE(at, std::string::npos);
  altered[at + 6] = '0';
  WriteFileAtomic(cell.string(), altered);
  log.clear();
  s = Run("out", 1, {}, false, nullptr, &log);
  EXPECT_EQ(s.cells_rerun, 1);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find(cell.string() + " altered"), std::string::npos) << log[0];
  EXPECT_EQ(Snapshot(dir_ / "out"), before);
  // Rows dropped together with a forged end line: the row count gives it away.
  const CellCheck good = CheckCellFile(cell.string(), text.substr(0, text.find('\n') + 1), 7);
  ASSERT_EQ(good.status, CellCheck::Status::kGood);
  const std::string first_row = good.rows.substr(0, good.rows.find('\n') + 1);
  WriteFileAtomic(cell.string(), FormatCellFile(text.substr(0, text.find('\n') + 1), first_row));
  const CellCheck short_cell = CheckCellFile(cell.string(), text.substr(0, text.find('\n') + 1), 7);
  EXPECT_EQ(short_cell.status, CellCheck::Status::kDamaged);
  EXPECT_NE(short_cell.problem.find("has 1 rows"), std::string::npos) << short_cell.problem;
}

TEST_F(RunnerTest, StopWritesTheFinishedCellsAndResumes) {
  Run("whole", 1);
  // The stand-in raises the stop flag during the 20th trial, as Ctrl-C would.
  std::atomic<bool> stop{false};
  RunOptions o;
  o.out_dir = Dir("out");
  o.threads = 2;
  o.quiet = true;
  o.control.stop = &stop;
  long long last_done = 0;
  o.control.progress = [&last_done](long long done, long long total) {
    EXPECT_EQ(total, 16 * 7);
    last_done = done;
  };
  TrialBackend b = AnalyticStandIn(spec_, nullptr);
  auto inner = b.run;
  auto count = std::make_shared<std::atomic<int>>(0);
  b.run = [inner, count, &stop](const TrialRequest& r) {
    if (++*count == 20) stop = true;
    return inner(r);
  };
  const RunStats s = RunExperiment(spec_, b, o);
  EXPECT_TRUE(s.interrupted);
  EXPECT_GT(s.cells_missing, 0);
  EXPECT_LT(s.cells_missing, 16);
  EXPECT_GE(last_done, 20);
  // What is written is whole cells only, and trials.csv holds exactly them.
  const auto rows = SummarizeFolder(Dir("out"));
  EXPECT_EQ(static_cast<int>(rows.size()), 16 - s.cells_missing);
  for (const auto& r : rows) EXPECT_EQ(r.trials, 7);
  EXPECT_NE(Slurp(dir_ / "out" / "table2.md").find("PARTIAL"), std::string::npos);
  // The rerun resumes and ends with the bytes of the uninterrupted run.
  std::atomic<long long> calls{0};
  const RunStats again = Run("out", 2, {}, false, &calls);
  EXPECT_FALSE(again.interrupted);
  EXPECT_EQ(again.cells_resumed, 16 - s.cells_missing);
  EXPECT_EQ(again.trials_run, 7LL * s.cells_missing);
  EXPECT_EQ(Snapshot(dir_ / "out"), Snapshot(dir_ / "whole"));
}

TEST_F(RunnerTest, TrialSeedsDependOnIdentityNotPosition) {
  Run("a", 1);
  // The same cell in a larger matrix (one more magnitude) keeps its trials.
  spec_.magnitude.push_back(0.1);
  Run("b", 1);
  const std::string cell = "cells/ellipse_mu0.3_random_fc_e0.03_m0.05_box2d.csv";
  EXPECT_EQ(Snapshot(dir_ / "a").at(cell), Snapshot(dir_ / "b").at(cell));
  // And trial t has the same contacts at every magnitude (paired design).
  const auto rows_a = Slurp(dir_ / "a" / cell);
  const auto rows_c = Slurp(dir_ / "b" / "cells/ellipse_mu0.3_random_fc_e0.03_m0.5_box2d.csv");
  auto contacts = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line.rfind("object,", 0) == 0) continue;
      // fields 8..10 are s1, s2, s3
      size_t p = 0;
      for (int f = 0; f < 8; ++f) p = line.find(',', p) + 1;
      size_t q = p;
      for (int f = 0; f < 3; ++f) q = line.find(',', q) + 1;
      out.push_back(line.substr(p, q - p));
    }
    return out;
  };
  EXPECT_EQ(contacts(rows_a), contacts(rows_c));
  EXPECT_EQ(contacts(rows_a).size(), 7u);
}

TEST_F(RunnerTest, TableRerendersFromTheCsvAlone) {
  Run("out", 2);
  const auto before = Snapshot(dir_ / "out");
  for (const char* f : {"summary.csv", "summary.json", "table1.md", "table2.md", "table2.tex",
                        "plots/rate_vs_error_ellipse_mu0.3_box2d.svg"})
    fs::remove(dir_ / "out" / f);
  WriteReport((dir_ / "out").string());
  EXPECT_EQ(Snapshot(dir_ / "out"), before);
  // Table I shows the paper's numbers beside ours.
  const std::string t1 = before.at("table1.md");
  EXPECT_NE(t1.find("paper, Example 1, cell 1 | [24..30] | [12..18] | 4 | [24, 29] | [13, 18] | [39, 3] | 5"),
            std::string::npos)
      << t1;
  EXPECT_NE(t1.find("ours, rank 1"), std::string::npos);
  // Region lengths in percent of the perimeter, against the polygon itself:
  // the paper's regions span their first to last sample, ours are the
  // certified arcs, which lie within that span.
  const std::regex row(
      R"(\| (paper, Example 1, cell 1|ours, rank \d) \|[^|]*\|[^|]*\|[^|]*\| \[(\d+)(?:, (\d+))?\] \| \[(\d+)(?:, (\d+))?\] \| \[(\d+)(?:, (\d+))?\] \| \d+ \| ([0-9.]+) / ([0-9.]+) / ([0-9.]+) \|)");
  int rows_checked = 0;
  for (auto it = std::sregex_iterator(t1.begin(), t1.end(), row); it != std::sregex_iterator(); ++it, ++rows_checked) {
    const std::smatch& m = *it;
    for (int r = 0; r < 3; ++r) {
      const int a = std::stoi(m[2 + 2 * r]);
      const int b = m[3 + 2 * r].matched ? std::stoi(m[3 + 2 * r]) : a;
      const double span = RegionPercentOfPerimeter(MakeEllipse(40, 1.0, 3.0), a, b);
      if (m[1] != "paper, Example 1, cell 1") {
        // The certified arc the fingers land on: within the span of its
        // samples (a point for a region of one sample).
        EXPECT_GE(std::stod(m[8 + r]), 0.0) << m[1] << " region " << r;
        EXPECT_LE(std::stod(m[8 + r]), span + 0.051) << m[1] << " region " << r;
      } else {
        EXPECT_NEAR(std::stod(m[8 + r]), span, 0.051) << m[1] << " region " << r;
      }
    }
  }
  EXPECT_GE(rows_checked, 2) << t1;  // the paper's row and at least one of ours with certified arcs
  // Not timed unless the spec asks: no timing.json, "-" in Table I, and
  // neither caption claims a timing; both claim the published numbers
  // beside ours (this spec has them, of this very object), from one text.
  EXPECT_EQ(before.count("timing.json"), 0u);
  EXPECT_NE(t1.find("mu = 0.3; planning time -;"), std::string::npos) << t1;
  for (const char* f : {"table1.md", "table1.tex"}) {
    const std::string& text = before.at(f);
    EXPECT_EQ(text.find("fastest of 3"), std::string::npos) << f;
    EXPECT_NE(text.find("Planning time: not measured in this run"), std::string::npos) << f;
    EXPECT_NE(text.find("beside ours where the paper's object is ours"), std::string::npos) << f;
    EXPECT_EQ(text.find("in a note under the table"), std::string::npos) << f;
  }
  // Each table's Markdown and LaTeX captions are one text: the paragraph
  // under the Markdown heading is, escaped for LaTeX, the float's caption.
  for (const char* table : {"table1", "table2"}) {
    const std::string& md = before.at(std::string(table) + ".md");
    const size_t from = md.find("\n\n") + 2;
    std::string caption;
    for (const char c : md.substr(from, md.find('\n', from) - from)) {
      if (c == '_' || c == '&' || c == '%' || c == '#') caption += '\\';
      caption += c;
    }
    EXPECT_GT(caption.size(), 200u) << table;
    EXPECT_NE(before.at(std::string(table) + ".tex").find("\\caption{" + caption + "}"), std::string::npos)
        << table << ": " << caption;
  }
  // The folder explains itself: each file and the commands that remake it.
  const std::string readme = before.at("README.md");
  for (const char* f : {"`experiment.json`", "`trials.csv`", "`table1.md`", "`table2.tex`", "`plots/`",
                        "`trigrasp table DIR`", "`trigrasp experiment unit.toml --out DIR`"}) {
    EXPECT_NE(readme.find(f), std::string::npos) << f << " in\n" << readme;
  }
  // The LaTeX is one booktabs float per table, with $\mu$, the seed and the engine versions.
  const auto count = [](const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  for (const char* f : {"table1.tex", "table2.tex"}) {
    const std::string tex = before.at(f);
    EXPECT_EQ(count(tex, "\\begin{table*}"), 1u) << f;
    EXPECT_EQ(count(tex, "\\toprule"), 1u) << f;
    EXPECT_EQ(count(tex, "\\bottomrule"), 1u) << f;
    EXPECT_EQ(count(tex, "\\hline"), 0u) << f;
    EXPECT_NE(tex.find("$\\mu = 0.3$"), std::string::npos) << f;
    EXPECT_EQ(tex.find("mu = 0.3"), tex.find("\\mu = 0.3") + 1) << f << ": plain mu";
  }
  const std::string t2 = before.at("table2.tex");
  EXPECT_NE(t2.find("seed 9; box2d stand-in."), std::string::npos) << t2;
  // One group of method rows per object, mu and engine; every method in it.
  EXPECT_EQ(count(t2, "\\multicolumn{5}{@{}l}"), 1u) << t2;  // method + 2 errors + 2 magnitudes
  EXPECT_EQ(t2.find("in region"), std::string::npos) << t2;
  for (const char* m : {"\nregions &", "\ncentres &", "\nbest\\_quality &", "\nrandom\\_fc &"})
    EXPECT_EQ(count(t2, m), 1u) << m;
  // The stand-in holds every force-closure grasp at the small magnitude and
  // none at the large one (its rule), so the summary must say exactly that.
  const auto rows = SummarizeTrials(before.at("trials.csv"), "trials.csv");
  for (const auto& r : rows) {
    if (r.magnitude == "0.5") {
      EXPECT_EQ(r.held, 0) << RowName(r);
    } else {
      EXPECT_EQ(r.held, r.analytic_fc) << RowName(r);
    }
    if (r.method == "regions" && r.position_error == "0") {
      EXPECT_EQ(r.analytic_fc, r.valid) << "regions are certified: " << RowName(r);
    }
  }
}

// One magnitude: no magnitude sweep in the tables, the plots or the README.
TEST_F(RunnerTest, OneMagnitudeGetsNoMagnitudeSweep) {
  spec_.magnitude = {0.05};
  Run("one", 1);
  const auto a = Snapshot(dir_ / "one");
  EXPECT_EQ(a.count("plots/rate_vs_error_ellipse_mu0.3_box2d.svg"), 1u);
  EXPECT_EQ(a.count("plots/rate_vs_magnitude_ellipse_mu0.3_box2d.svg"), 0u);
  EXPECT_EQ(a.at("table2.md").find("vs disturbance magnitude"), std::string::npos) << a.at("table2.md");
  EXPECT_NE(a.at("table2.md").find("vs positioning error"), std::string::npos);
  EXPECT_EQ(a.at("table2.tex").find("Disturbance magnitude"), std::string::npos) << a.at("table2.tex");
  EXPECT_NE(a.at("table2.tex").find("\\multicolumn{3}{@{}l}"), std::string::npos)
      << a.at("table2.tex");  // method + 2 errors
  EXPECT_EQ(a.at("README.md").find("disturbance magnitude"), std::string::npos) << a.at("README.md");
}

// [report] planning_time: the planner is timed into timing.json and Table
// I; a merge keeps the first shard's times. The paper's numbers of another
// object go to a note under Table I, not beside our rows.
TEST_F(RunnerTest, PlanningTimeAndAnotherObjectsPaperNumbers) {
  spec_.planning_time = true;
  spec_.objects[0].paper_label = "Example 2";
  spec_.objects[0].paper_same_object = false;
  Run("whole", 2);
  const auto whole = Snapshot(dir_ / "whole");
  ASSERT_EQ(whole.count("timing.json"), 1u);
  const auto timing = nlohmann::json::parse(whole.at("timing.json"));
  ASSERT_EQ(timing.at("planning").size(), 1u);
  EXPECT_EQ(timing.at("planning")[0].at("object"), "ellipse");
  EXPECT_GT(timing.at("planning")[0].at("seconds").get<double>(), 0.0);
  const std::string t1 = whole.at("table1.md");
  EXPECT_TRUE(std::regex_search(t1, std::regex(R"(mu = 0\.3; planning time [0-9.]+ (ms|s);)"))) << t1;
  EXPECT_EQ(t1.find("| paper, "), std::string::npos) << t1;
  EXPECT_NE(t1.find("Note: ellipse: the paper's Example 2 is not this object"), std::string::npos) << t1;
  EXPECT_NE(t1.find("I [24, 29], J [13, 18], K [39, 3], shortest 5"), std::string::npos) << t1;
  const std::string tex = whole.at("table1.tex");
  for (const std::string& text : {t1, tex}) {
    EXPECT_NE(text.find("the fastest of 3 runs"), std::string::npos) << text;
    EXPECT_NE(text.find("in a note under the table where it is not"), std::string::npos) << text;
    EXPECT_EQ(text.find("beside ours where"), std::string::npos) << text;
  }
  EXPECT_NE(whole.at("README.md").find("`timing.json`"), std::string::npos);
  EXPECT_NE(tex.find("\\textsuperscript{a}} \\\\"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\textsuperscript{a}ellipse: the paper's Example 2"), std::string::npos) << tex;
  for (int k = 1; k <= 2; ++k) Run("shard" + std::to_string(k), 1, Shard{k, 2});
  MergeExperiments({Dir("shard1"), Dir("shard2")}, Dir("merged"));
  EXPECT_EQ(Slurp(dir_ / "merged" / "timing.json"), Slurp(dir_ / "shard1" / "timing.json"));
  // Every other file is the unsharded run's, the times in Table I aside.
  auto merged = Snapshot(dir_ / "merged"), unsharded = whole;
  for (auto* files : {&merged, &unsharded})
    for (const char* f : {"timing.json", "table1.md", "table1.tex"}) files->erase(f);
  EXPECT_EQ(merged, unsharded);
}

// A regions arm's fingers rest where they are aimed in every engine's skin,
// with and without a positioning error on top (experiment and validate
// aim by one rule, sim::RegionArc::DrawAim); a centres arm keeps the centres.
TEST(PlaceContacts, RegionsArmAimsRestInEveryEngine) {
  const sim::SimObject o = sim::PrepareObject(testing::MakeLShape());
  IndependentRegions g;
  g.verified = true;
  g.arcs_certified = true;
  g.arcs = {PositionArc{3.5, 1.0}, PositionArc{1.25, 0.5}, PositionArc{5.25, 0.5}};  // the first across the corner
  ObjectPlan plan;
  plan.planners.push_back(PlannerGrasps{"optimal", {g}, {}});
  ExperimentSpec spec;
  const sim::FingerRest rest = SpecFingerRest(spec);
  EXPECT_EQ(rest.finger_radius, spec.protocol.finger_radius);
  EXPECT_EQ(rest.skins, sim::EngineSkins());
  const Arm regions{Method::kRegions, "optimal", "regions"};
  int first_near_corner = 0;
  for (std::uint64_t seed = 1; seed <= 500; ++seed) {
    const auto s = PlaceContacts(spec, o, plan, regions, 0.5, 0.0, seed);
    ASSERT_TRUE(s);
    EXPECT_GE((*s)[0], 3.5);
    EXPECT_LE((*s)[0], 4.5);
    for (double pos : *s) EXPECT_TRUE(rest.At(o, pos)) << "seed " << seed << " s " << pos;
    if (std::abs((*s)[0] - 4.0) < 0.2) ++first_near_corner;
    // The error moves the resting aims: the same aims, then the offsets.
    const auto moved = PlaceContacts(spec, o, plan, regions, 0.5, 0.001, seed);
    ASSERT_TRUE(moved);
    EXPECT_NEAR((*moved)[1], (*s)[1], 0.001 * o.arc_engine.back() / (o.arc_engine[1] - o.arc_engine[0]) + 1e-9);
  }
  EXPECT_GT(first_near_corner, 0);
  const auto centres = PlaceContacts(spec, o, plan, Arm{Method::kCentres, "optimal", "centres"}, 0.5, 0.0, 1);
  ASSERT_TRUE(centres);
  EXPECT_NEAR((*centres)[0], 4.0, 1e-9);  // the centre, though no finger rests there
}

// The committed results/paper folder (written before the region lengths and
// paper_same_object) still renders: blob223's paper numbers in the note.
TEST(Report, CommittedPaperFolderRenders) {
  const fs::path from = fs::path(TRIGRASP_SOURCE_DIR) / "results" / "paper";
  const fs::path dir = fs::temp_directory_path() / ("trigrasp_paper_table_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"trials.csv", "experiment.json", "planning.json", "timing.json"})
    if (fs::exists(from / f)) fs::copy_file(from / f, dir / f);
  const ReportInfo info = WriteReport(dir.string());
  EXPECT_TRUE(info.missing.empty());
  const std::string t1 = Slurp(dir / "table1.md");
  EXPECT_NE(t1.find("| paper, Example 1, cell 1 |"), std::string::npos) << t1;
  EXPECT_EQ(t1.find("| paper, Example 2"), std::string::npos) << t1;
  EXPECT_NE(t1.find("Note: blob223: the paper's Example 2"), std::string::npos) << t1;
  const std::string t2 = Slurp(dir / "table2.tex");
  EXPECT_NE(t2.find("seed 1998; box2d 2.4.1, bullet 3.24, mujoco 2.2.2."), std::string::npos) << t2;
  fs::remove_all(dir);
}

TEST(Summary, MalformedTrialsAreNamed) {
  EXPECT_THROW(SummarizeTrials("nonsense\n", "t.csv"), InputError);
  const std::string header =
      "object,mu,method,position_error,magnitude,engine,trial,seed,s1,s2,s3,status,analytic_fc,held,"
      "held_directions,directions,max_displacement,max_rotation_deg,note\n";
  try {
    SummarizeTrials(header + "a,1,regions,region,0.05,box2d,1,5,1,2,3,ok,1,2,26,26,0,0,\n", "t.csv");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:2"), std::string::npos) << e.what();
  }
  const auto rows = SummarizeTrials(header + "a,1,regions,region,0.05,box2d,1,5,1,2,3,ok,1,1,26,26,0,0,\n" +
                                        "a,1,regions,region,0.05,box2d,2,6,1,2,3,ok,1,0,20,26,0,0,\n" +
                                        "a,1,regions,region,0.05,box2d,3,7,,,,no_grasp,,,,,,,\n",
                                    "t.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].trials, 3);
  EXPECT_EQ(rows[0].valid, 2);
  EXPECT_EQ(rows[0].held, 1);
  EXPECT_EQ(rows[0].no_grasp, 1);
  EXPECT_DOUBLE_EQ(rows[0].rate, 0.5);
  EXPECT_LT(rows[0].ci_low, 0.5);
  EXPECT_GT(rows[0].ci_high, 0.5);
}

}  // namespace
}  // namespace trigrasp::experiment
