#pragma once
/// @file input.hpp
/// Command-line values checked the same way by every subcommand: the
/// friction coefficient as text (so "abc", "nan" and "0" get a message that
/// names them) and the object file.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/object_io.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>

namespace trigrasp::cli {

/// Parses --mu. Throws InputError unless the whole text is a finite number > 0.
inline double ParseMu(const std::string& text) {
  std::string digits = text;
  if (!digits.empty() && digits[0] == '+') digits.erase(0, 1);
  double mu = 0.0;
  const char* begin = digits.data();
  const char* end = begin + digits.size();
  const auto [ptr, ec] = std::from_chars(begin, end, mu);
  if (digits.empty() || ec != std::errc() || ptr != end) {
    throw InputError("--mu '" + text + "' is not a number");
  }
  if (!std::isfinite(mu)) throw InputError("--mu '" + text + "' is not finite");
  if (!(mu > 0.0)) throw InputError("--mu '" + text + "' must be greater than 0");
  return mu;
}

/// Reads an object CSV (ReadObjectCsv), first rejecting a directory, which
/// std::ifstream would open and read as empty.
inline Object LoadObject(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a directory, not an object file");
  }
  return ReadObjectCsv(path);
}

}  // namespace trigrasp::cli
