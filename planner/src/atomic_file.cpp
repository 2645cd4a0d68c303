#include "trigrasp/planner/atomic_file.hpp"

#include "trigrasp/planner/object.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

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

}  // namespace trigrasp
