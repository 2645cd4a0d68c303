#include "trigrasp/support/folder_lock.hpp"

#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/input_error.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

namespace trigrasp {
namespace {

// The pid a lock file holds; empty when none is written yet.
std::string ReadPid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string pid;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pid += buf[i];
  return pid;
}

}  // namespace

const char* FolderLock::FileName() { return ".trigrasp.lock"; }

FolderLock::FolderLock(const std::string& dir, const std::function<void(const std::string&)>& warn)
    : path_((std::filesystem::path(dir) / FileName()).string()) {
  std::error_code ec;
  // The folders this lock creates, deepest first: removed again on release
  // when nothing was written into them, so a command refused before its
  // first output leaves no empty folder behind.
  for (std::filesystem::path p = std::filesystem::absolute(dir, ec); !ec && !p.empty() && p != p.root_path();
       p = p.parent_path()) {
    if (std::filesystem::exists(p, ec)) break;
    created_.push_back(p.string());
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) ThrowIoError(dir, "cannot create the folder", ec.value());
  // The file locked must be the one at the path: a holder that releases
  // removes it, and a process that opened it before then retries.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) ThrowIoError(dir, "cannot be written (its lock file)", errno);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string pid = ReadPid(fd_);
      ::close(fd_);
      fd_ = -1;
      if (error != EWOULDBLOCK) ThrowIoError(path_, "cannot be locked", error);
      throw InputError(dir + " is in use by process " + (pid.empty() ? "(pid not yet written)" : pid) + " (lock " +
                       path_ + "); wait for it to end or write elsewhere");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      break;
    ::close(fd_);
  }
  const std::string stale = ReadPid(fd_);
  if (!stale.empty()) {
    const std::string line = "trigrasp: warning: took over the lock " + path_ + " of process " + stale +
                             ", which ended without releasing it (killed)";
    if (warn) {
      warn(line);
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno;
    ::unlink(path_.c_str());
    ::close(fd_);
    fd_ = -1;
    ThrowIoError(path_, "cannot be written", error);
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
  std::error_code ec;
  for (const std::string& d : created_) {
    if (!std::filesystem::is_empty(d, ec) || ec || !std::filesystem::remove(d, ec)) break;
  }
}

}  // namespace trigrasp
