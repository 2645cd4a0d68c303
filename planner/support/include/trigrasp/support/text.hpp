#pragma once
/// @file text.hpp
/// The one number-formatting layer: every number a command, report, table or
/// figure prints goes through these, so one value has one spelling
/// everywhere. They are printf's conversions (exact and correctly rounded in
/// glibc, so the bytes do not depend on the optimiser) and std::to_chars;
/// no library does these better, and libfmt would only rename them.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp {

/// printf into a string of any length.
[[gnu::format(printf, 1, 2)]] std::string Printf(const char* format, ...);

/// @p v with @p decimals digits after the point ("%.*f").
std::string Fixed(double v, int decimals);

/// Fixed(@p v, @p decimals), but never a negative zero ("-0.00" is "0.00"),
/// so figure coordinates do not depend on rounding noise around 0.
std::string FixedNonNegativeZero(double v, int decimals);

/// @p v with @p digits significant digits ("%.*g").
std::string Significant(double v, int digits);

/// 17 significant digits ("%.17g"): reads back as the same double.
std::string RoundTrip(double v);

/// The shortest text that reads back as the same double (std::to_chars).
std::string Shortest(double v);

/// A share in [0, 1] as a percentage with @p decimals decimals: "12.50 %".
std::string Percent(double share, int decimals);

/// 16 lower-case hex digits ("%016llx").
std::string Hex64(std::uint64_t v);

/// @p text with &, <, > and " written as XML entities: safe in SVG text and
/// in double-quoted attributes.
std::string EscapeXml(std::string_view text);

/// A table as rows of cells, the one table writer of reports: rendered to
/// Markdown (MarkdownTable); LaTeX floats group such rows (the experiment
/// report's LatexFloat).
struct TextTable {
  /// How the rule under the header is spelled: "| :-- | --: |" (the
  /// experiment's tables) or "|---|---:|" (the physics and planner reports).
  /// Both read the same; each keeps the bytes of the files written so far.
  enum class Rule { kSpaced, kCompact };

  std::string caption;                         ///< Printed bold above the Markdown table; "" for none.
  std::vector<std::string> header;             ///< Column titles.
  std::vector<std::vector<std::string>> rows;  ///< Cells, as printed.
  /// One letter a column: 'l' left, 'r' right, '-' unaligned (the
  /// renderer's default, left). Empty: the first column 'l', the others 'r'.
  std::string align;
  Rule rule = Rule::kSpaced;  ///< The rule's spelling.
};

/// @p table in Markdown: the caption in bold, the header, the rule with each
/// column's alignment, the rows, then a blank line. Throws
/// std::invalid_argument when align is neither empty nor one of l, r, - per
/// column of the header.
std::string MarkdownTable(const TextTable& table);

}  // namespace trigrasp
