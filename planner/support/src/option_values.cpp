#include "trigrasp/support/option_values.hpp"

#include "trigrasp/support/input_error.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace trigrasp {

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

double ParsePositiveNumber(const std::string& option, const std::string& text) {
  const double v = ParseNumber(option, text);
  if (!(v > 0.0)) throw InputError(option + " '" + text + "' must be greater than 0");
  return v;
}

void CheckCount(const std::string& option, long long value, long long least, long long most) {
  if (value < least) {
    throw InputError(option + " " + std::to_string(value) + " must be at least " + std::to_string(least));
  }
  if (value > most) {
    throw InputError(option + " " + std::to_string(value) + " must be at most " + std::to_string(most));
  }
}

void CheckThreads(long long threads) {
  if (threads < 0) throw InputError("--threads " + std::to_string(threads) + " must be >= 0 (0: all cores)");
}

}  // namespace trigrasp
