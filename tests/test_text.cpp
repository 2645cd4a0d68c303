// The one Markdown table writer (text.hpp): each alignment and rule
// spelling, and the misuse it refuses.
#include "trigrasp/support/text.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace trigrasp {
namespace {

TextTable TwoByTwo() {
  TextTable t;
  t.header = {"name", "count"};
  t.rows = {{"a", "1"}, {"b", "22"}};
  return t;
}

TEST(MarkdownTable, DefaultsToTheFirstColumnLeftAndTheOthersRight) {
  TextTable t = TwoByTwo();
  t.caption = "Counts";
  EXPECT_EQ(MarkdownTable(t), "**Counts**\n\n| name | count |\n| :-- | --: |\n| a | 1 |\n| b | 22 |\n\n");
}

TEST(MarkdownTable, SpellsEachColumnsAlignmentInEitherRule) {
  TextTable t = TwoByTwo();
  t.header.push_back("note");
  t.rows[0].push_back("x");
  t.rows[1].push_back("y");
  t.align = "-rl";
  EXPECT_EQ(MarkdownTable(t), "| name | count | note |\n| --- | --: | :-- |\n| a | 1 | x |\n| b | 22 | y |\n\n");
  t.rule = TextTable::Rule::kCompact;
  EXPECT_EQ(MarkdownTable(t), "| name | count | note |\n|---|---:|:---|\n| a | 1 | x |\n| b | 22 | y |\n\n");
  t.rows.clear();  // no rows: the header and the rule
  EXPECT_EQ(MarkdownTable(t), "| name | count | note |\n|---|---:|:---|\n\n");
}

TEST(MarkdownTable, RefusesAnAlignmentThatDoesNotFitTheColumns) {
  TextTable t = TwoByTwo();
  t.align = "l";
  EXPECT_THROW(MarkdownTable(t), std::invalid_argument);
  t.align = "lc";
  EXPECT_THROW(MarkdownTable(t), std::invalid_argument);
}

}  // namespace
}  // namespace trigrasp
