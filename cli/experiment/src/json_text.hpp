#pragma once
/// @file json_text.hpp
/// Reading the JSON files of an experiment folder (experiment.json,
/// planning.json, a baseline): a file that is not JSON, or lacks a field or
/// holds one of the wrong type, is an InputError naming the file and the
/// problem, never one of nlohmann's exceptions (which the CLI would report
/// as an internal error). And the one splitter of their CSV lines.

#include "trigrasp/planner/object.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <climits>
#include <stdexcept>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// The fields of one CSV line (no quoting: the experiment's files never quote).
inline std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

/// A field that is present but unusable (ReadJsonFields names the file).
class JsonFieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// nlohmann's message without its "[json.exception.NAME.ID] " prefix.
inline std::string JsonProblem(const nlohmann::json::exception& e) {
  const std::string what = e.what();
  const size_t end = what.rfind("] ", what.find(' '));
  return what.rfind("[json.exception.", 0) == 0 && end != std::string::npos ? what.substr(end + 2) : what;
}

/// Parses @p text; throws InputError "SOURCE: not valid JSON (...)".
inline nlohmann::ordered_json ParseJsonText(const std::string& text, const std::string& source) {
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": not valid JSON (" + JsonProblem(e) + ")");
  }
}

/// @p value as an int. nlohmann's get<int>() would convert a float such as
/// 1e300 with undefined behaviour; this refuses anything but an integer in
/// int's range.
inline int JsonInt(const nlohmann::ordered_json& value, const std::string& what) {
  if (!value.is_number_integer()) {
    throw JsonFieldError(what + " must be an integer, got " + std::string(value.type_name()));
  }
  // An unsigned value beyond LLONG_MAX reads as negative here, and is refused.
  const long long v = value.get<long long>();
  if (v < INT_MIN || v > INT_MAX) throw JsonFieldError(what + " " + value.dump() + " is out of range");
  return static_cast<int>(v);
}

/// A value that becomes (part of) a file name in an output folder: not
/// empty, ".", "..", and free of '/' and control bytes.
inline std::string FileNamePart(const std::string& value, const std::string& what) {
  const bool control =
      std::any_of(value.begin(), value.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  if (value.empty() || value == "." || value == ".." || value.find('/') != std::string::npos || control) {
    throw JsonFieldError(what + " '" + value + "' cannot be a file name");
  }
  return value;
}

/// Runs @p read, which takes fields out of the JSON of @p source; a missing
/// field or one of the wrong type becomes InputError "SOURCE: problem".
template <class Read>
auto ReadJsonFields(const std::string& source, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": " + JsonProblem(e));
  } catch (const JsonFieldError& e) {
    throw InputError(source + ": " + e.what());
  }
}

}  // namespace trigrasp::experiment
