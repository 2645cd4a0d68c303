// option_values.hpp: the numbers, counts and thread counts every command
// reads, each failure one message naming the option and the value.
#include "trigrasp/support/option_values.hpp"

#include "support/messages.hpp"

#include <gtest/gtest.h>

#include <string>

namespace trigrasp {
namespace {

using testing::ThrownMessage;

TEST(OptionValues, NumbersAreReadWhole) {
  EXPECT_EQ(ParseNumber("--x", "12.5"), 12.5);
  EXPECT_EQ(ParseNumber("--x", "+3"), 3.0);
  EXPECT_EQ(ParseNumber("--x", "-0.25"), -0.25);
  EXPECT_EQ(ParseNumber("--x", "1e-3"), 1e-3);
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", "abc"); }), "--x 'abc' is not a number");
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", "0.3x"); }), "--x '0.3x' is not a number");
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", ""); }), "--x '' is not a number");
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", "+"); }), "--x '+' is not a number");
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", " 1"); }), "--x ' 1' is not a number");
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", "nan"); }), "--x 'nan' is not finite");
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", "+inf"); }), "--x '+inf' is not finite");
  EXPECT_EQ(ThrownMessage([] { ParseNumber("--x", "1e999"); }), "--x '1e999' is not a number");  // out of range
}

TEST(OptionValues, PositiveNumbersAreGreaterThanZero) {
  EXPECT_EQ(ParsePositiveNumber("--mu", "0.3"), 0.3);
  EXPECT_EQ(ThrownMessage([] { ParsePositiveNumber("--mu", "0"); }), "--mu '0' must be greater than 0");
  EXPECT_EQ(ThrownMessage([] { ParsePositiveNumber("--mu", "-0.5"); }), "--mu '-0.5' must be greater than 0");
  EXPECT_EQ(ThrownMessage([] { ParsePositiveNumber("--magnitude", "x"); }), "--magnitude 'x' is not a number");
}

TEST(OptionValues, CountsAndThreadsStayInTheirRange) {
  EXPECT_NO_THROW(CheckCount("--trials", 1, 1, 10));
  EXPECT_NO_THROW(CheckCount("--trials", 10, 1, 10));
  EXPECT_EQ(ThrownMessage([] { CheckCount("--trials", 0, 1, 10); }), "--trials 0 must be at least 1");
  EXPECT_EQ(ThrownMessage([] { CheckCount("--triples", 200000, 0, 100000); }),
            "--triples 200000 must be at most 100000");
  EXPECT_NO_THROW(CheckThreads(0));
  EXPECT_NO_THROW(CheckThreads(8));
  EXPECT_EQ(ThrownMessage([] { CheckThreads(-1); }), "--threads -1 must be >= 0 (0: all cores)");
}

}  // namespace
}  // namespace trigrasp
