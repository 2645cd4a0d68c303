#include "trigrasp/support/atomic_file.hpp"

#include "trigrasp/support/input_error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace trigrasp {
namespace {

namespace fs = std::filesystem;

// Creates the folder a file goes into.
void CreateParent(const std::string& path) {
  const fs::path target(path);
  if (!target.has_parent_path()) return;
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) ThrowIoError(target.parent_path().string(), "cannot create the folder", ec.value());
}

// Writes @p content to the temporary of @p path; on failure removes it and
// throws IoError naming @p path and the reason.
void WriteTemp(const std::string& path, const std::string& content) {
  CreateParent(path);
  const std::string tmp = TempFilePath(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowIoError(path, "cannot be written", errno);
  const char* p = content.data();
  size_t left = content.size();
  int error = 0;
  while (left > 0 && error == 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
    } else {
      p += n;
      left -= static_cast<size_t>(n);
    }
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    ThrowIoError(path, "cannot be written", error);
  }
}

// Renames the temporary of @p path over it.
void CommitTemp(const std::string& path) {
  const std::string tmp = TempFilePath(path);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    ThrowIoError(path, "cannot be replaced", error);
  }
}

}  // namespace

void ThrowIoError(const std::string& path, const std::string& what, int error) {
  throw IoError(path + ": " + what + ": " + std::strerror(error));
}

std::string TempFilePath(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

bool IsTempFileName(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0 || at + 5 == name.size()) return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(at + 5), name.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

int RemoveOrphanTempFiles(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::vector<fs::path> orphans;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_directory(ec) && IsTempFileName(it->path().filename().string())) orphans.push_back(it->path());
  }
  int removed = 0;
  for (const auto& p : orphans) removed += fs::remove(p, ec) ? 1 : 0;
  return removed;
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  if (path == "-") {
    std::cout << content << std::flush;
    return;
  }
  WriteTemp(path, content);
  CommitTemp(path);
}

void WriteFilesAtomic(std::vector<std::pair<std::string, std::string>> files) {
  std::stable_partition(files.begin(), files.end(), [](const auto& f) { return f.first != "-"; });
  // Every temporary first: nothing is replaced until all were written.
  std::vector<std::string> temps;
  try {
    for (const auto& [path, content] : files) {
      if (path == "-") continue;
      WriteTemp(path, content);
      temps.push_back(path);
    }
  } catch (...) {
    for (const auto& p : temps) ::unlink(TempFilePath(p).c_str());
    throw;
  }
  // Then the renames, within the folders just written to. Each file they
  // replace is kept under a second name (a hard link, itself a temporary's
  // name, so a killed run's is removed as an orphan) until every rename
  // succeeded; when one fails, the files already renamed are put back.
  std::vector<std::string> backups(temps.size());
  for (size_t i = 0; i < temps.size(); ++i) {
    const std::string backup = TempFilePath(temps[i] + ".old");
    if (::link(temps[i].c_str(), backup.c_str()) == 0) backups[i] = backup;
  }
  for (size_t i = 0; i < temps.size(); ++i) {
    try {
      CommitTemp(temps[i]);
    } catch (...) {
      for (size_t j = i + 1; j < temps.size(); ++j) ::unlink(TempFilePath(temps[j]).c_str());
      for (size_t j = 0; j < i; ++j) {
        if (backups[j].empty() || ::rename(backups[j].c_str(), temps[j].c_str()) != 0) ::unlink(temps[j].c_str());
      }
      for (size_t j = i; j < temps.size(); ++j) {
        if (!backups[j].empty()) ::unlink(backups[j].c_str());
      }
      throw;
    }
  }
  for (const std::string& b : backups) {
    if (!b.empty()) ::unlink(b.c_str());
  }
  for (const auto& [path, content] : files) {
    if (path == "-") std::cout << content << std::flush;
  }
}

std::string ReadFileText(const std::string& path, const std::string& action) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot " + action + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace {

// The entries of @p dir named *@p ext, of every kind or only regular files.
std::vector<std::string> ListWithExtension(const std::string& dir, const std::string& ext, bool regular_only) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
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
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a directory");
  std::vector<std::string> out = ListWithExtension(dir, ext, true);
  if (out.empty()) throw InputError(dir + ": no " + ext + " files");
  return out;
}

}  // namespace trigrasp
