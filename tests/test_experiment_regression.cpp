// CI regression on held rates: the one-sided two-proportion z-test and the
// baseline check, whose failure message names the row and both rates.

#include "trigrasp/experiment/regression.hpp"

#include "trigrasp/planner/object.hpp"

#include <gtest/gtest.h>

#include <filesystem>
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

TEST(Regression, ZTestPValues) {
  // 30/30 vs 21/30: pooled 0.85, z = 0.3 / sqrt(0.85 0.15 / 15) = 3.254.
  EXPECT_NEAR(OneSidedDropPValue(30, 30, 21, 30), 0.5 * std::erfc(3.2540 / std::sqrt(2.0)), 1e-4);
  // No drop, or a rise: no evidence.
  EXPECT_NEAR(OneSidedDropPValue(15, 30, 15, 30), 0.5, 1e-12);
  EXPECT_GT(OneSidedDropPValue(10, 30, 25, 30), 0.99);
  EXPECT_EQ(OneSidedDropPValue(30, 30, 30, 30), 1.0);
  EXPECT_EQ(OneSidedDropPValue(0, 0, 0, 30), 1.0);
  // Monotone in the new count.
  double last = 0.0;
  for (int h = 0; h <= 30; ++h) {
    const double p = OneSidedDropPValue(24, 30, h, 30);
    EXPECT_GE(p, last);
    last = p;
  }
}

TEST(Regression, BaselineCheckNamesRowAndRates) {
  const fs::path path = fs::temp_directory_path() / ("trigrasp_baseline_" + std::to_string(::getpid()) + ".json");
  WriteBaseline({Row("centres", 28, 30), Row("regions", 30, 30), Row("random_fc", 12, 30)}, path.string());
  // Same counts, small noise, a rise: pass.
  EXPECT_TRUE(CheckBaseline({Row("centres", 28, 30), Row("regions", 29, 30), Row("random_fc", 20, 30)}, path.string())
                  .empty());
  // A significant drop and a missing row: two messages.
  const auto f = CheckBaseline({Row("centres", 15, 30), Row("regions", 30, 30)}, path.string());
  ASSERT_EQ(f.size(), 2u);
  EXPECT_TRUE(std::regex_search(
      f[0], std::regex(R"(row 'ellipse40 mu=0\.5 centres error=0\.02 magnitude=0\.05 box2d': baseline 0\.933 \(28/30\), now 0\.500 \(15/30\))")))
      << f[0];
  EXPECT_TRUE(std::regex_search(f[1], std::regex("random_fc.*not run"))) << f[1];
  fs::remove(path);
  EXPECT_THROW(CheckBaseline({}, path.string()), InputError);
}

}  // namespace
}  // namespace trigrasp::experiment
