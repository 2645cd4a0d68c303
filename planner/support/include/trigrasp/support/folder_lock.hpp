#pragma once
/// @file folder_lock.hpp
/// One process per output folder: the lock the experiment, merge and table
/// commands take on the folder they write.

#include <functional>
#include <string>
#include <vector>

namespace trigrasp {

/// While alive, holds the lock on the folder @p dir: the file
/// DIR/.trigrasp.lock, locked with flock(2) and holding the holder's pid.
/// The folder is created when missing (and removed again on release when
/// nothing was written into it). A lock file whose holder died (a
/// killed run leaves it) is taken over, and @p warn receives a line naming
/// the dead holder's pid (empty @p warn: the line goes to stderr). Released (the file removed) on destruction.
/// Throws InputError "DIR is in use by process PID (lock DIR/.trigrasp.lock)"
/// when a live process holds it, and IoError (the OS's reason) when the
/// folder or the lock file cannot be created, so an unwritable folder is
/// found before any work.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir, const std::function<void(const std::string&)>& warn = {});
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// The lock file's name inside the folder, ".trigrasp.lock".
  static const char* FileName();

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<std::string> created_;  // folders the lock created, deepest first
};

}  // namespace trigrasp
