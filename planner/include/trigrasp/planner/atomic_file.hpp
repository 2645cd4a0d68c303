#pragma once
/// @file atomic_file.hpp
/// Whole files: output appears whole or not at all; input is read whole;
/// a folder's inputs are listed in one order.

#include <string>
#include <utility>
#include <vector>

namespace trigrasp {

/// Writes @p content to a temporary file beside @p path, flushes it and
/// renames it over @p path, so readers never see a partial file. Creates
/// missing parent directories. Throws InputError naming the path on failure.
/// The path "-" writes to standard output.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Writes every (path, content) of @p files with WriteFileAtomic, all or
/// nothing: when one fails, the files this call already wrote are removed
/// and the error is rethrown, so a failed run leaves no output behind.
/// Standard output ("-") is written last, after every file succeeded.
void WriteFilesAtomic(std::vector<std::pair<std::string, std::string>> files);

/// The bytes of the file at @p path. Throws InputError "PATH: cannot
/// ACTION" when it cannot be opened (@p action default "read", e.g.
/// "read the baseline").
std::string ReadFileText(const std::string& path, const std::string& action = "read");

/// The entries directly in the folder @p dir whose extension is @p ext
/// (".csv"), sorted by path; none when @p dir is not a folder. Entries of
/// every kind are listed, so one that is not a readable file is refused by
/// whoever reads it (the judge's --objects-dir, read when present).
std::vector<std::string> EntriesWithExtension(const std::string& dir, const std::string& ext);

/// The regular files (or links to them) directly in the folder @p dir whose
/// extension is @p ext, sorted by path. Throws InputError "DIR: not a
/// directory" or "DIR: no EXT files" (quality's --objects and --silhouettes).
std::vector<std::string> FilesWithExtension(const std::string& dir, const std::string& ext);

}  // namespace trigrasp
