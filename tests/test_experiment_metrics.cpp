// The trial metrics and their ROC analysis: the AUC against a brute-force
// oracle over every (held, not held) pair, its invariances, the cluster
// bootstrap, the ROC curve's area, quantile bins, the signed distance to a
// certified arc's end, the metric columns of a real (Box2D) run and the
// report they give, and committed folders written before those columns
// re-rendering to their bytes.

#include "../cli/experiment/src/json_text.hpp"  // the one CSV splitter
#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/roc.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/experiment/trial_metrics.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/text.hpp"

#include "support/files.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

namespace trigrasp::experiment {
namespace {

using trigrasp::testing::Slurp;

namespace fs = std::filesystem;

// The oracle: every (positive, negative) pair, 1 when the positive is
// higher, 1/2 for a tie.
double BruteForceAuc(const std::vector<double>& pos, const std::vector<double>& neg) {
  double wins = 0.0;
  for (double p : pos)
    for (double n : neg) wins += p > n ? 1.0 : p == n ? 0.5 : 0.0;
  return wins / (static_cast<double>(pos.size()) * static_cast<double>(neg.size()));
}

// Scores with many ties (a few distinct values), positives shifted up.
std::vector<ScoredTrial> RandomTrials(std::mt19937_64& rng, int n, int clusters) {
  std::vector<ScoredTrial> t;
  std::uniform_int_distribution<int> level(0, 7), cluster(0, clusters - 1);
  std::bernoulli_distribution held(0.6);
  for (int i = 0; i < n; ++i) {
    const bool h = held(rng);
    t.push_back({0.25 * level(rng) + (h ? 0.5 : 0.0), h, cluster(rng)});
  }
  return t;
}

void SplitByOutcome(const std::vector<ScoredTrial>& t, std::vector<double>& pos, std::vector<double>& neg) {
  pos.clear();
  neg.clear();
  for (const auto& x : t) (x.positive ? pos : neg).push_back(x.score);
}

TEST(Roc, AucMatchesTheBruteForceOracleWithTies) {
  std::mt19937_64 rng(5);
  for (int rep = 0; rep < 30; ++rep) {
    const auto t = RandomTrials(rng, 5 + rep * 7, 4);
    std::vector<double> pos, neg;
    SplitByOutcome(t, pos, neg);
    if (pos.empty() || neg.empty()) continue;
    EXPECT_NEAR(RocAuc(pos, neg), BruteForceAuc(pos, neg), 1e-15) << rep;
    EXPECT_NEAR(BootstrapAuc(t, 10, 1).auc, BruteForceAuc(pos, neg), 1e-15) << rep;
  }
  EXPECT_EQ(RocAuc({1.0, 2.0}, {0.0}), 1.0);
  EXPECT_EQ(RocAuc({1.0}, {1.0}), 0.5);
  EXPECT_EQ(RocAuc({-INFINITY}, {0.0, -INFINITY}), 0.25);
  EXPECT_TRUE(std::isnan(RocAuc({}, {1.0})));
}

// Spearman's rho against the oracle: ranks by counting (each value's rank
// is 1 + the values below it + half the other values equal to it), then
// Pearson's formula; invariant under a monotone transform of either side,
// negated by a reversal of one.
TEST(Roc, SpearmanMatchesTheRankCountingOracleWithTies) {
  const auto ranks = [](const std::vector<double>& v) {
    std::vector<double> r;
    for (const double a : v) {
      double below = 0, equal = 0;
      for (const double b : v) {
        below += b < a;
        equal += b == a;
      }
      r.push_back(1.0 + below + 0.5 * (equal - 1.0));
    }
    return r;
  };
  const auto pearson = [](const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0, mb = 0;
    for (size_t i = 0; i < a.size(); ++i) ma += a[i] / static_cast<double>(a.size());
    for (size_t i = 0; i < b.size(); ++i) mb += b[i] / static_cast<double>(b.size());
    double ab = 0, aa = 0, bb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      ab += (a[i] - ma) * (b[i] - mb);
      aa += (a[i] - ma) * (a[i] - ma);
      bb += (b[i] - mb) * (b[i] - mb);
    }
    return ab / std::sqrt(aa * bb);
  };
  std::mt19937_64 rng(13);
  std::uniform_int_distribution<int> level(0, 6);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int rep = 0; rep < 20; ++rep) {
    std::vector<double> x, y;
    for (int i = 0; i < 10 + 9 * rep; ++i) {
      x.push_back(level(rng));  // few levels: many ties
      y.push_back(x.back() + 2.0 * noise(rng));
    }
    const double rho = SpearmanRho(x, y);
    EXPECT_NEAR(rho, pearson(ranks(x), ranks(y)), 1e-12) << rep;
    std::vector<double> ex = x, neg = y;
    for (double& v : ex) v = std::exp(v);
    for (double& v : neg) v = -v;
    EXPECT_NEAR(SpearmanRho(ex, y), rho, 1e-12);
    EXPECT_NEAR(SpearmanRho(x, neg), -rho, 1e-12);
  }
  EXPECT_NEAR(SpearmanRho({1, 2, 3}, {10, 20, 30}), 1.0, 1e-15);
  EXPECT_TRUE(std::isnan(SpearmanRho({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(SpearmanRho({1}, {1})));
}

TEST(Roc, AucIsInvariantUnderAMonotoneTransformAndComplementedByNegation) {
  std::mt19937_64 rng(8);
  const auto t = RandomTrials(rng, 300, 6);
  std::vector<double> pos, neg;
  SplitByOutcome(t, pos, neg);
  const double auc = RocAuc(pos, neg);
  ASSERT_GT(auc, 0.6);
  const auto map = [](std::vector<double> v, double (*f)(double)) {
    for (double& x : v) x = f(x);
    return v;
  };
  const auto grow = [](double x) { return std::exp(3.0 * x) + x * x * x; };
  EXPECT_EQ(RocAuc(map(pos, grow), map(neg, grow)), auc);
  const auto negate = [](double x) { return -x; };
  EXPECT_NEAR(RocAuc(map(pos, negate), map(neg, negate)), 1.0 - auc, 1e-15);
}

TEST(Roc, BootstrapIsSeededAndItsIntervalHoldsTheEstimate) {
  std::mt19937_64 rng(13);
  const auto t = RandomTrials(rng, 400, 8);
  const AucInterval a = BootstrapAuc(t, 500, 77), b = BootstrapAuc(t, 500, 77), c = BootstrapAuc(t, 500, 78);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_NE(std::make_pair(a.low, a.high), std::make_pair(c.low, c.high));
  EXPECT_EQ(a.replicates, 500);
  EXPECT_EQ(a.clusters, 8);
  EXPECT_EQ(a.positives + a.negatives, 400);
  EXPECT_LT(a.low, a.auc);
  EXPECT_GT(a.high, a.auc);
  EXPECT_LT(a.high - a.low, 0.3);
  // One cluster: every resample is the sample itself.
  std::vector<ScoredTrial> one = t;
  for (auto& x : one) x.cluster = 3;
  const AucInterval o = BootstrapAuc(one, 50, 1);
  EXPECT_EQ(o.clusters, 1);
  EXPECT_NEAR(o.low, o.auc, 1e-15);
  EXPECT_NEAR(o.high, o.auc, 1e-15);
  // Clusters each of one outcome: resamples of a single cluster are left out.
  const std::vector<ScoredTrial> apart{{1.0, true, 0}, {0.0, false, 1}};
  const AucInterval s = BootstrapAuc(apart, 200, 4);
  EXPECT_EQ(s.auc, 1.0);
  EXPECT_LT(s.replicates, 200);
  EXPECT_GT(s.replicates, 50);
}

TEST(Roc, CurveRunsFromOriginToOneAndItsAreaIsTheAuc) {
  std::mt19937_64 rng(21);
  const auto t = RandomTrials(rng, 500, 3);
  std::vector<double> pos, neg;
  SplitByOutcome(t, pos, neg);
  const auto curve = RocCurve(t, 1000000);  // unthinned: every vertex
  ASSERT_GE(curve.size(), 3u);
  EXPECT_EQ(curve.front(), std::make_pair(0.0, 0.0));
  EXPECT_EQ(curve.back(), std::make_pair(1.0, 1.0));
  double area = 0.0;
  for (size_t k = 1; k < curve.size(); ++k) {
    EXPECT_GE(curve[k].first, curve[k - 1].first);
    EXPECT_GE(curve[k].second, curve[k - 1].second);
    area += (curve[k].first - curve[k - 1].first) * 0.5 * (curve[k].second + curve[k - 1].second);
  }
  EXPECT_NEAR(area, RocAuc(pos, neg), 1e-12);
  EXPECT_LE(RocCurve(t, 20).size(), 23u);
  EXPECT_TRUE(RocCurve({{1.0, true, 0}}, 10).empty());
}

TEST(Roc, QuantileBinsSplitByRankAndKeepTiesTogether) {
  std::vector<ScoredTrial> t;
  for (int i = 0; i < 100; ++i) t.push_back({static_cast<double>((i * 37) % 100), i % 2 == 0, 0});
  const auto bins = QuantileBins(t, 10);
  ASSERT_EQ(bins.size(), 10u);
  for (const auto& b : bins) EXPECT_EQ(b.trials, 10);
  std::vector<ScoredTrial> flat(30, ScoredTrial{2.0, true, 0});
  flat[0].positive = false;
  const auto f = QuantileBins(flat, 10);
  long long total = 0;
  for (size_t b = 0; b + 1 < f.size(); ++b) total += f[b].trials;
  EXPECT_EQ(total, 0);
  EXPECT_EQ(f.back().trials, 30);
  EXPECT_EQ(f.back().positives, 29);
}

TEST(TrialMetrics, ArcEndDistanceIsSignedAndWraps) {
  const sim::SimObject o = sim::PrepareObject(MakeEllipse(40, 1.0, 1.0));  // a circle: equal edges
  const double p = o.arc_engine.back();
  const double edge = p / 40.0;
  const sim::RegionArc a = sim::MakeRegionArc(o, PositionArc{11.0, 4.0});  // samples 11 to 15
  EXPECT_NEAR(ArcEndDistance(o, a, 13.0), 2.0 * edge / p, 1e-12);
  EXPECT_NEAR(ArcEndDistance(o, a, 11.0), 0.0, 1e-12);
  EXPECT_NEAR(ArcEndDistance(o, a, 14.5), 0.5 * edge / p, 1e-12);
  EXPECT_NEAR(ArcEndDistance(o, a, 16.0), -1.0 * edge / p, 1e-12);
  EXPECT_NEAR(ArcEndDistance(o, a, 8.0), -3.0 * edge / p, 1e-12);
  const sim::RegionArc w = sim::MakeRegionArc(o, PositionArc{39.0, 4.0});  // 39 to 3, across sample 1
  EXPECT_NEAR(ArcEndDistance(o, w, 1.0), 2.0 * edge / p, 1e-12);
  EXPECT_NEAR(ArcEndDistance(o, w, 4.0), -1.0 * edge / p, 1e-12);
}

// A trials.csv read whole: its header and its rows, fields by column name.
struct TrialTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  size_t Col(const char* name) const {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

// The fields of a row joined again, for messages.
std::string RowText(const std::vector<std::string>& f) {
  std::string out;
  for (const auto& x : f) out += (out.empty() ? "" : ",") + x;
  return out;
}

TrialTable ReadTrialTable(const fs::path& path) {
  TrialTable t;
  std::istringstream in(Slurp(path));
  std::string line;
  std::getline(in, line);
  t.header = Split(line, ',');
  while (std::getline(in, line)) t.rows.push_back(Split(line, ','));
  return t;
}

class MetricsRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trigrasp_metrics_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    WriteFileAtomic((dir_ / "ellipse.csv").string(), FormatObjectCsv(MakeEllipse(40, 1.0, 3.0)));
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// With [sweep], the first trials of each cell carry each direction's
// breaking magnitude, consistent with the held outcome at the cell's
// magnitude; the others carry none. The sweep is part of the fingerprint:
// a folder run without it runs again with it.
TEST_F(MetricsRun, SweptTrialsCarryTheirBreakingMagnitudes) {
  const std::string text = R"(seed = 3
trials = 3
[[objects]]
file = "ellipse.csv"
[matrix]
mu = [0.5]
methods = ["regions", "random_fc"]
position_error = [0.02]
magnitude = [0.3]
engines = ["box2d"]
)";
  RunOptions options;
  options.out_dir = (dir_ / "out").string();
  options.threads = 2;
  options.quiet = true;
  const ExperimentSpec plain = ParseSpec(text, "sweep.toml", dir_.string());
  RunExperiment(plain, MakeProtocolBackend(plain, 2), options);
  const ExperimentSpec swept = ParseSpec(text + "[sweep]\nbisections = 3\ntrials = 2\n", "sweep.toml", dir_.string());
  options.force = true;
  const RunStats stats = RunExperiment(swept, MakeProtocolBackend(swept, 2), options);
  EXPECT_EQ(stats.cells_resumed, 0);
  const TrialTable table = ReadTrialTable(dir_ / "out" / "trials.csv");
  const auto col = [&](const char* name) { return table.Col(name); };
  int swept_rows = 0, held = 0, broken = 0;
  for (const auto& f : table.rows) {
    const std::string line = RowText(f);
    ASSERT_EQ(f.size(), table.header.size()) << line;
    const int trial = std::stoi(f[col("trial")]);
    if (f[col("status")] != "ok" || trial > 2) {
      EXPECT_EQ(f[col("breaking_magnitude")], "") << line;
      EXPECT_EQ(f[col("breaking_by_direction")], "") << line;
      continue;
    }
    ++swept_rows;
    const auto by = Split(f[col("breaking_by_direction")], ';');
    const std::string& outcome = f[col("held_by_direction")];
    ASSERT_EQ(by.size(), outcome.size()) << line;
    double weakest = 1e300;
    for (size_t d = 0; d < by.size(); ++d) {
      const double b = std::stod(by[d]);
      weakest = std::min(weakest, b);
      // Held at 0.3 F exactly when it breaks at 0.3 F or above.
      EXPECT_EQ(outcome[d] == 'H', b >= 0.3) << "direction " << d + 1 << ": " << line;
      (b >= 0.3 ? held : broken) += 1;
    }
    EXPECT_EQ(std::stod(f[col("breaking_magnitude")]), weakest) << line;
  }
  EXPECT_GE(swept_rows, 3);
  EXPECT_GT(held, 0);  // both sides of 0.3 F are seen
  EXPECT_GT(broken, 0);
  // metrics.md ranks the metrics against the continuous outcome too.
  const std::string md = Slurp(dir_ / "out" / "metrics.md");
  EXPECT_NE(md.find("Rank correlation with the breaking magnitude"), std::string::npos) << md;
  EXPECT_NE(md.find("over the " + std::to_string(swept_rows) + " swept trials"), std::string::npos) << md;
}

// Every trial row of a real Box2D run carries its metrics, consistent with
// its analytic verdict and its plan.
TEST_F(MetricsRun, TrialRowsCarryTheirMetricsAndTheReportRanksThem) {
  const ExperimentSpec spec = ParseSpec(R"(seed = 3
trials = 4
[[objects]]
file = "ellipse.csv"
[matrix]
mu = [0.5]
methods = ["regions", "random_fc"]
position_error = [0.0, 0.05]
magnitude = [0.05]
engines = ["box2d"]
[planner]
min_quality = 0.02
)",
                                        "metrics.toml", dir_.string());
  RunOptions options;
  options.out_dir = (dir_ / "out").string();
  options.threads = 2;
  options.quiet = true;
  RunExperiment(spec, MakeProtocolBackend(spec, 2), options);
  const TrialTable table = ReadTrialTable(dir_ / "out" / "trials.csv");
  ASSERT_EQ(table.header.size(), 34u);
  const auto col = [&](const char* name) { return table.Col(name); };
  int rows = 0, fc = 0, outside = 0;
  for (const auto& f : table.rows) {
    const std::string line = RowText(f);
    ASSERT_EQ(f.size(), table.header.size()) << line;
    if (f[col("status")] != "ok") continue;
    ++rows;
    const bool analytic = f[col("analytic_fc")] == "1";
    fc += analytic;
    const double l1 = std::stod(f[col("quality_l1")]), linf = std::stod(f[col("quality_linf")]);
    const double mu_star = std::stod(f[col("critical_mu")]), ratio = std::stod(f[col("mu_ratio")]);
    EXPECT_EQ(l1 > 0.0, analytic) << line;
    EXPECT_GE(linf, l1 - 1e-6) << line;
    EXPECT_LE(linf, 3.0 * l1 + 1e-6) << line;
    EXPECT_EQ(ratio > 1.0, analytic) << line;  // force closure at mu exactly when mu > mu*
    if (std::isfinite(mu_star)) {
      EXPECT_NEAR(ratio * mu_star, 0.5, 1e-4) << line;
    }
    if (f[col("method")] == "regions") {
      EXPECT_EQ(f[col("margin_q")], "0.02");
      EXPECT_GE(std::stod(f[col("plan_margin")]), 0.02) << line;
      EXPECT_GE(std::stoi(f[col("shortest_region")]), 1) << line;
      EXPECT_GT(std::stod(f[col("shortest_arc")]), 0.0) << line;
      for (const char* d : {"arc_distance_1", "arc_distance_2", "arc_distance_3"}) {
        const double v = std::stod(f[col(d)]);
        if (f[col("position_error")] == "0") {
          EXPECT_GE(v, 0.0) << line;  // on the certified arc
          EXPECT_TRUE(analytic) << line;
        }
        EXPECT_LE(v, 0.5 * std::stod(f[col("shortest_arc")]) + 0.5) << line;
        outside += v < 0.0;
      }
    } else {
      for (const char* c : {"arc_distance_1", "margin_q", "plan_margin", "shortest_region", "shortest_arc"})
        EXPECT_EQ(f[col(c)], "") << line;
    }
  }
  EXPECT_EQ(rows, 16);
  EXPECT_GT(fc, 0);
  EXPECT_GT(outside, 0);  // the positioning error moves contacts off their arcs
  const std::string md = Slurp(dir_ / "out" / "metrics.md");
  EXPECT_NE(md.find("| 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("quality_linf"), std::string::npos) << md;
  EXPECT_NE(md.find("box2d, mu = 0.5"), std::string::npos) << md;
  EXPECT_NE(md.find("AUC by positioning error"), std::string::npos) << md;
  EXPECT_NE(Slurp(dir_ / "out" / "plots" / "metrics_roc.svg").find("series-quality_l1"), std::string::npos);
  EXPECT_NE(Slurp(dir_ / "out" / "plots" / "metrics_calibration.svg").find("<svg"), std::string::npos);
  EXPECT_NE(Slurp(dir_ / "out" / "README.md").find("`metrics.md`"), std::string::npos);
  // trigrasp table's re-render from trials.csv gives the same bytes.
  const std::string roc = Slurp(dir_ / "out" / "plots" / "metrics_roc.svg");
  fs::remove(dir_ / "out" / "metrics.md");
  WriteReport((dir_ / "out").string());
  EXPECT_EQ(Slurp(dir_ / "out" / "metrics.md"), md);
  EXPECT_EQ(Slurp(dir_ / "out" / "plots" / "metrics_roc.svg"), roc);
}

// A committed folder written before the metric columns re-renders to the
// bytes it holds, without a metrics report.
TEST_F(MetricsRun, AFolderWithoutMetricColumnsRerendersToItsBytes) {
  const fs::path from = fs::path(TRIGRASP_SOURCE_DIR) / "results" / "paper";
  const fs::path dir = dir_ / "paper";
  fs::create_directories(dir);
  for (const char* f : {"trials.csv", "experiment.json", "planning.json", "timing.json"})
    if (fs::exists(from / f)) fs::copy_file(from / f, dir / f);
  WriteReport(dir.string());
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir);
    ASSERT_TRUE(fs::exists(from / rel)) << rel;
    EXPECT_EQ(Slurp(e.path()), Slurp(from / rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 10);
  EXPECT_FALSE(fs::exists(dir / "metrics.md"));
}

}  // namespace
}  // namespace trigrasp::experiment
