// CI regression on held rates: the one-sided Fisher exact test, its exact power, and the
// baseline check, whose failure message names the row and both rates.

#include "trigrasp/experiment/regression.hpp"
#include "trigrasp/experiment/spec.hpp"

#include "trigrasp/planner/object.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

namespace trigrasp::experiment {
namespace {

namespace fs = std::filesystem;

SummaryRow Row(const std::string& method, long long held, long long valid) {
  SummaryRow r;
  r.object = "ellipse40";
  r.mu = "0.5";
  r.method = method;
  r.position_error = "0.02";
  r.magnitude = "0.05";
  r.engine = "box2d";
  r.trials = valid;
  r.valid = valid;
  r.held = held;
  r.rate = valid ? static_cast<double>(held) / static_cast<double>(valid) : 0.0;
  return r;
}

TEST(Regression, FisherPValues) {
  // Fisher's tea tasting table: 3/4 against 1/4, P(X <= 1) = (1 + 16) / 70.
  EXPECT_NEAR(FisherDropPValue(3, 4, 1, 4), 17.0 / 70.0, 1e-12);
  // 30/30 against 25/30: with 55 held of 60 the new count is at least 25, so
  // P(X <= 25) = C(30,25) C(30,30) / C(60,55).
  {
    double p = 0.0;
    auto choose = [](int n, int k) {
      double c = 1.0;
      for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
      return c;
    };
    for (int x = 25; x <= 25; ++x) p += choose(30, x) * choose(30, 55 - x) / choose(60, 55);
    EXPECT_NEAR(FisherDropPValue(30, 30, 25, 30), p, 1e-12);
  }
  // No drop, or a rise: no evidence; everything held on both sides: p = 1.
  EXPECT_GT(FisherDropPValue(15, 30, 15, 30), 0.5);
  EXPECT_GT(FisherDropPValue(10, 30, 25, 30), 0.99);
  EXPECT_DOUBLE_EQ(FisherDropPValue(30, 30, 30, 30), 1.0);
  EXPECT_EQ(FisherDropPValue(0, 0, 0, 30), 1.0);
  EXPECT_THROW(FisherDropPValue(31, 30, 0, 30), InputError);
  // Monotone in the new count, and a p-value.
  double last = 0.0;
  for (int h = 0; h <= 30; ++h) {
    const double p = FisherDropPValue(24, 30, h, 30);
    EXPECT_GE(p, last);
    EXPECT_LE(p, 1.0);
    last = p;
  }
}

// The exact power against a seeded simulation of the same gate.
TEST(Regression, FisherPowerMatchesSimulation) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto draw = [&](int n, double p) {
    int h = 0;
    for (int i = 0; i < n; ++i) h += u(rng) < p;
    return h;
  };
  const int n = 60, reps = 20000;
  int rejected = 0;
  for (int i = 0; i < reps; ++i) rejected += FisherDropPValue(draw(n, 0.95), n, draw(n, 0.8), n) < 0.01;
  const double exact = FisherDropPower(n, 0.95, n, 0.8, 0.01);
  EXPECT_NEAR(exact, static_cast<double>(rejected) / reps, 4.0 * std::sqrt(exact * (1 - exact) / reps));
  // Fisher's test is conservative: no change is flagged less often than alpha.
  EXPECT_LT(FisherDropPower(n, 0.9, n, 0.9, 0.01), 0.01);
  EXPECT_GT(FisherDropPower(200, 0.97, 200, 0.87, 0.01), FisherDropPower(100, 0.97, 100, 0.87, 0.01));
}

// The committed CI gate: its trials per row catch a held rate falling from
// 0.97 to 0.87 with power >= 0.9 at the baseline's alpha (docs/experiments.md).
TEST(Regression, CommittedGateHasItsPower) {
  const ExperimentSpec spec = ReadSpec(std::string(TRIGRASP_SOURCE_DIR) + "/scenarios/experiments/ci.toml");
  std::ifstream in(std::string(TRIGRASP_SOURCE_DIR) + "/results/baselines/ci.json");
  ASSERT_TRUE(in);
  const auto base = nlohmann::json::parse(in);
  const double alpha = base.at("alpha").get<double>();
  EXPECT_LE(alpha, 0.01);
  EXPECT_GE(FisherDropPower(spec.trials, 0.97, spec.trials, 0.87, alpha), 0.9) << spec.trials << " trials per row";
}

TEST(Regression, BaselineCheckNamesRowAndRates) {
  const fs::path path = fs::temp_directory_path() / ("trigrasp_baseline_" + std::to_string(::getpid()) + ".json");
  WriteBaseline({Row("centres", 28, 30), Row("regions", 30, 30), Row("random_fc", 12, 30)}, path.string());
  // Same counts, small noise, a rise: pass.
  EXPECT_TRUE(
      CheckBaseline({Row("centres", 28, 30), Row("regions", 29, 30), Row("random_fc", 20, 30)}, path.string()).empty());
  // A significant drop and a missing row: two messages.
  const auto f = CheckBaseline({Row("centres", 15, 30), Row("regions", 30, 30)}, path.string());
  ASSERT_EQ(f.size(), 2u);
  EXPECT_TRUE(std::regex_search(
      f[0],
      std::regex(
          R"(row 'ellipse40 mu=0\.5 centres error=0\.02 magnitude=0\.05 box2d': baseline 0\.933 \(28/30\), now 0\.500 \(15/30\))")))
      << f[0];
  EXPECT_TRUE(std::regex_search(f[1], std::regex("random_fc.*not run"))) << f[1];
  fs::remove(path);
  EXPECT_THROW(CheckBaseline({}, path.string()), InputError);
}

}  // namespace
}  // namespace trigrasp::experiment
