#include "trigrasp/planner/atomic_file.hpp"

#include "trigrasp/planner/object.hpp"

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace trigrasp {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  if (path == "-") {
    std::cout << content << std::flush;
    return;
  }
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(path + ": cannot create its directory: " + ec.message());
  }
  const fs::path tmp = target.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot be written");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError(path + ": write failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw InputError(path + ": cannot be replaced: " + ec.message());
  }
}

void WriteFilesAtomic(std::vector<std::pair<std::string, std::string>> files) {
  std::stable_partition(files.begin(), files.end(), [](const auto& f) { return f.first != "-"; });
  std::vector<std::string> written;
  try {
    for (const auto& [path, content] : files) {
      WriteFileAtomic(path, content);
      if (path != "-") written.push_back(path);
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& p : written) std::filesystem::remove(p, ec);
    throw;
  }
}

std::string ReadFileText(const std::string& path, const std::string& action) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot " + action);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace {

// The entries of @p dir named *@p ext, of every kind or only regular files.
std::vector<std::string> ListWithExtension(const std::string& dir, const std::string& ext, bool regular_only) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if ((!regular_only || e.is_regular_file()) && e.path().extension() == ext) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<std::string> EntriesWithExtension(const std::string& dir, const std::string& ext) {
  return ListWithExtension(dir, ext, false);
}

std::vector<std::string> FilesWithExtension(const std::string& dir, const std::string& ext) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw InputError(dir + ": not a directory");
  std::vector<std::string> out = ListWithExtension(dir, ext, true);
  if (out.empty()) throw InputError(dir + ": no " + ext + " files");
  return out;
}

}  // namespace trigrasp
