#pragma once
/// @file input.hpp
/// Command-line values checked the same way by every subcommand: the
/// friction coefficient as text (so "abc", "nan" and "0" get a message that
/// names them) and the object file.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/object_io.hpp"

#include <CLI/CLI.hpp>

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

/// Checks a count option against its documented range before any work:
/// "--trials 0 must be at least 1", "--triples 200000 must be at most 100000".
inline void CheckCount(const std::string& option, long long value, long long least, long long most) {
  if (value < least) {
    throw InputError(option + " " + std::to_string(value) + " must be at least " + std::to_string(least));
  }
  if (value > most) {
    throw InputError(option + " " + std::to_string(value) + " must be at most " + std::to_string(most));
  }
}

/// CLI11 checks of counts and amounts with a message that states the rule
/// and the value ("must be an integer >= 1, got '0'"); CLI11's own
/// PositiveNumber prints its internal range instead.
inline CLI::Validator IntegerAtLeast(long long least) {
  return CLI::Validator(
      [least](std::string& text) -> std::string {
        long long v = 0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || ptr != text.data() + text.size() || v < least) {
          return "must be an integer >= " + std::to_string(least) + ", got '" + text + "'";
        }
        return {};
      },
      "INT>=" + std::to_string(least));
}
inline CLI::Validator PositiveInteger() { return IntegerAtLeast(1); }
inline CLI::Validator NonNegativeInteger() { return IntegerAtLeast(0); }

/// A finite real >= 0.
inline CLI::Validator NonNegativeReal() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v) || !(v >= 0.0)) {
          return "must be a finite number >= 0, got '" + text + "'";
        }
        return {};
      },
      "REAL>=0");
}

}  // namespace trigrasp::cli
