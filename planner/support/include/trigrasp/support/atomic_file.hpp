#pragma once
/// @file atomic_file.hpp
/// Whole files: output appears whole or not at all; input is read whole;
/// a folder's inputs are listed in one order.

#include "trigrasp/support/input_error.hpp"

#include <string>
#include <utility>
#include <vector>

namespace trigrasp {

/// A file or folder that could not be written, created or replaced: the
/// message names the path and the operating system's reason ("No space left
/// on device", "Read-only file system"). Not bad input: the CLI exits with
/// its own status (kIoErrorExitStatus) for it.
class IoError : public InputError {
 public:
  using InputError::InputError;
};

/// The exit status of a command that stopped on an IoError (2 is bad input).
inline constexpr int kIoErrorExitStatus = 4;

/// Throws IoError "PATH: WHAT: REASON", REASON the text of the errno value @p error.
[[noreturn]] void ThrowIoError(const std::string& path, const std::string& what, int error);

/// Writes @p content to a temporary file beside @p path (TempFilePath),
/// and renames it over @p path, so readers never see a partial file. Creates
/// missing parent directories. Throws IoError naming the path and the OS's
/// reason on failure, and leaves no temporary behind. The path "-" writes to
/// standard output.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Writes every (path, content) of @p files, all or nothing: every file is
/// first written to its temporary; only when all of them were written are
/// they renamed over their paths. When one cannot be written, the
/// temporaries are removed and the error rethrown, so the files that were
/// there before are left as they were. Standard output ("-") is written
/// last, after every file succeeded.
void WriteFilesAtomic(std::vector<std::pair<std::string, std::string>> files);

/// The temporary WriteFileAtomic writes before renaming: "PATH.tmp.PID".
std::string TempFilePath(const std::string& path);

/// Whether @p name (a file name, no folder) is a temporary of
/// WriteFileAtomic ("NAME.tmp.DIGITS"), which only a killed process leaves.
bool IsTempFileName(const std::string& name);

/// Removes every temporary of WriteFileAtomic (IsTempFileName) in the
/// folder @p dir and its subfolders, as a process that holds the folder's
/// FolderLock may (no other process writes there): the orphans of a killed
/// run. Returns how many were removed; none when @p dir is not a folder.
int RemoveOrphanTempFiles(const std::string& dir);

/// The bytes of the file at @p path. Throws InputError "PATH: cannot
/// ACTION: REASON" when it cannot be opened (@p action default "read", e.g.
/// "read the baseline").
std::string ReadFileText(const std::string& path, const std::string& action = "read");

/// The entries directly in the folder @p dir whose extension is @p ext
/// (".csv"), sorted by path; none when @p dir is not a folder. Entries of
/// every kind are listed, so one that is not a readable file is refused by
/// whoever reads it (the judge's --objects-dir, read when present).
std::vector<std::string> EntriesWithExtension(const std::string& dir, const std::string& ext);

/// The regular files (or links to them) directly in the folder @p dir whose
/// extension is @p ext, sorted by path. Throws InputError "DIR: not a
/// directory" or "DIR: no EXT files" (quality's --objects-dir and --silhouettes).
std::vector<std::string> FilesWithExtension(const std::string& dir, const std::string& ext);

}  // namespace trigrasp
