// Tests of fc_space_report.hpp: the table and JSON of `trigrasp fcspace`
// carry ComputeFcSpace's counts and shares.

#include "trigrasp/planner_report/fc_space_report.hpp"

#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace trigrasp {
namespace {

TEST(FcSpaceReport, TableAndJsonCarryTheCounts) {
  const FcSpace space = ComputeFcSpace(MakeEllipse(40, 1, 3), 0.3, 2);
  const FcSpaceRequest request{"ellipse40", "objects/ellipse40.csv", 2};
  const std::string text = FormatFcSpaceReport(space, request);
  EXPECT_EQ(
      text.rfind("trigrasp fcspace: ellipse40 (objects/ellipse40.csv), N = 40 points, mu = 0.3, threads = 2\n", 0), 0u)
      << text;
  EXPECT_NE(text.find("  triples                      9880\n"), std::string::npos) << text;  // 40 choose 3
  EXPECT_NE(text.find("  pairs                        780\n"), std::string::npos);
  EXPECT_NE(text.find("  force-closure triples        " + std::to_string(space.fc_triples) + " ("), std::string::npos);
  EXPECT_NE(text.find(" ms\n"), std::string::npos);

  const auto j = nlohmann::json::parse(FormatFcSpaceJson(space, request));
  EXPECT_EQ(j["object"], "ellipse40");
  EXPECT_EQ(j["points"], 40);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["triples"], 9880);
  EXPECT_EQ(j["fc_triples"], space.fc_triples);
  EXPECT_DOUBLE_EQ(j["fc_triple_share"].get<double>(), static_cast<double>(space.fc_triples) / 9880.0);
  EXPECT_DOUBLE_EQ(j["pairs_admitting_share"].get<double>(), static_cast<double>(space.pairs_admitting) / 780.0);
}

}  // namespace
}  // namespace trigrasp
