#pragma once
/// @file atomic_file.hpp
/// Output files appear whole or not at all.

#include <string>

namespace trigrasp {

/// Writes @p content to a temporary file beside @p path, flushes it and
/// renames it over @p path, so readers never see a partial file. Creates
/// missing parent directories. Throws InputError naming the path on failure.
/// The path "-" writes to standard output.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace trigrasp
