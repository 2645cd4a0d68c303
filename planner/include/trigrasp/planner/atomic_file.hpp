#pragma once
/// @file atomic_file.hpp
/// Whole files: output appears whole or not at all; input is read whole.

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

}  // namespace trigrasp
