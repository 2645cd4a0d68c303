/// @file test_fuzz_regressions.cpp
/// Inputs the libFuzzer harnesses (tests/fuzz/) found to break a reader, fed
/// to the same reader as ordinary tests, so each fix stays fixed in every
/// build (the harnesses themselves need clang). Each input is a file of the
/// harness's committed corpus, named regress_*.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/object_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace trigrasp {
namespace {

std::string ReadCorpusFile(const std::string& harness, const std::string& name) {
  const std::string path = std::string(TRIGRASP_SOURCE_DIR) + "/tests/fuzz/corpus/" + harness + "/" + name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// An estimated inward normal along -x came out as atan2(-0, -x) = -pi,
// outside the (-pi, pi] of Object's invariant; FormatObjectCsv wrote -pi and
// the reader wrapped the given angle to pi, so the round trip changed theta.
TEST(FuzzRegressions, EstimatedThetaStaysInHalfOpenRangeAndRoundTrips) {
  const Object o = ParseObjectCsv(ReadCorpusFile("fuzz_object_csv", "regress_theta_minus_pi.csv"), "regress.csv");
  ASSERT_EQ(o.size(), 6);
  for (const double t : o.theta) {
    EXPECT_GT(t, -std::numbers::pi);
    EXPECT_LE(t, std::numbers::pi);
  }
  const Object back = ParseObjectCsv(FormatObjectCsv(o), "back.csv");
  EXPECT_EQ(back.points, o.points);
  EXPECT_EQ(back.theta, o.theta);
}

}  // namespace
}  // namespace trigrasp
