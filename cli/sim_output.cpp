#include "sim_output.hpp"

#include "trigrasp/planner/object.hpp"

#include <charconv>
#include <cmath>
#include <system_error>
#include <vector>

namespace trigrasp::cli {

double ParseNumber(const std::string& option, const std::string& text) {
  std::string t = text;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
    throw InputError(option + " '" + text + "' is not a number");
  }
  if (!std::isfinite(v)) throw InputError(option + " '" + text + "' is not finite");
  return v;
}

double ParseMagnitude(const std::string& text) {
  const double v = ParseNumber("--magnitude", text);
  if (!(v > 0)) throw InputError("--magnitude '" + text + "' must be greater than 0");
  return v;
}

std::array<double, 3> ParseContacts(const std::string& text) {
  // Split on every comma ourselves: std::getline would drop a trailing empty
  // field and accept "12.5,27,34,".
  std::vector<std::string> fields(1);
  for (const char c : text) {
    if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (fields.size() != 3) throw InputError("--contacts '" + text + "': need exactly three positions s1,s2,s3");
  std::array<double, 3> s{};
  for (size_t k = 0; k < 3; ++k) s[k] = ParseNumber("--contacts position " + std::to_string(k + 1), fields[k]);
  return s;
}

}  // namespace trigrasp::cli
