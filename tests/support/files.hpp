#pragma once
// File and shell helpers shared by the tests that run the trigrasp binary.

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace trigrasp::testing {

/// @p s quoted for /bin/sh (single quotes, embedded ones escaped).
inline std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// The whole file, bytes as they are ("" when it cannot be read).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every regular file under @p dir: its path relative to @p dir -> its bytes.
inline std::map<std::string, std::string> Snapshot(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[std::filesystem::relative(e.path(), dir).string()] = Slurp(e.path());
  return files;
}

/// Writes @p text to @p p, replacing it.
inline void Spit(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace trigrasp::testing
