#include "trigrasp/support/text.hpp"

#include <charconv>
#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace trigrasp {

std::string Printf(const char* format, ...) {
  char small[128];
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(small, sizeof small, format, args);
  va_end(args);
  std::string out;
  if (n < 0) {
    out.clear();
  } else if (static_cast<size_t>(n) < sizeof small) {
    out.assign(small, static_cast<size_t>(n));
  } else {
    std::vector<char> big(static_cast<size_t>(n) + 1);
    std::vsnprintf(big.data(), big.size(), format, again);
    out.assign(big.data(), static_cast<size_t>(n));
  }
  va_end(again);
  return out;
}

std::string Fixed(double v, int decimals) { return Printf("%.*f", decimals, v); }

std::string FixedNonNegativeZero(double v, int decimals) {
  std::string s = Fixed(v, decimals);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string Significant(double v, int digits) { return Printf("%.*g", digits, v); }

std::string RoundTrip(double v) { return Printf("%.17g", v); }

std::string Shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Percent(double share, int decimals) { return Printf("%.*f %%", decimals, 100.0 * share); }

std::string Hex64(std::uint64_t v) { return Printf("%016llx", static_cast<unsigned long long>(v)); }

std::string EscapeXml(std::string_view text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

namespace {

// The rule cell of a column aligned @p a ('l', 'r' or '-').
const char* RuleCell(char a, TextTable::Rule rule) {
  const bool spaced = rule == TextTable::Rule::kSpaced;
  switch (a) {
    case 'l': return spaced ? " :-- |" : ":---|";
    case 'r': return spaced ? " --: |" : "---:|";
    case '-': return spaced ? " --- |" : "---|";
  }
  throw std::invalid_argument(std::string("MarkdownTable: alignment '") + a + "' is not l, r or -");
}

}  // namespace

std::string MarkdownTable(const TextTable& t) {
  if (!t.align.empty() && t.align.size() != t.header.size()) {
    throw std::invalid_argument("MarkdownTable: " + std::to_string(t.align.size()) + " alignments for " +
                                std::to_string(t.header.size()) + " columns");
  }
  std::ostringstream o;
  if (!t.caption.empty()) o << "**" << t.caption << "**\n\n";
  o << "|";
  for (const auto& h : t.header) o << ' ' << h << " |";
  o << "\n|";
  for (size_t i = 0; i < t.header.size(); ++i)
    o << RuleCell(t.align.empty() ? (i == 0 ? 'l' : 'r') : t.align[i], t.rule);
  o << "\n";
  for (const auto& r : t.rows) {
    o << "|";
    for (const auto& c : r) o << ' ' << c << " |";
    o << "\n";
  }
  o << "\n";
  return o.str();
}

}  // namespace trigrasp
