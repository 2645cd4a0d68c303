#pragma once
/// @file option_values.hpp
/// The values of a run's options, checked the same way by every command:
/// a number read from its text (so "abc", "nan" and "0" get a message that
/// names them), a count within its documented range, a thread count. Each
/// failure is an InputError naming the option and the value as given.

#include <string>

namespace trigrasp {

/// Parses the whole of @p text (an optional leading '+', then what
/// std::from_chars reads) as a finite number. Throws InputError
/// "OPTION 'TEXT' is not a number" or "OPTION 'TEXT' is not finite".
double ParseNumber(const std::string& option, const std::string& text);

/// ParseNumber, and the number must be > 0 (--mu, --magnitude). Throws
/// InputError "OPTION 'TEXT' must be greater than 0" otherwise.
double ParsePositiveNumber(const std::string& option, const std::string& text);

/// Checks a count option against its documented range before any work:
/// "--trials 0 must be at least 1", "--triples 200000 must be at most 100000".
void CheckCount(const std::string& option, long long value, long long least, long long most);

/// Checks a --threads option of the commands where 0 means every core:
/// "--threads -1 must be >= 0 (0: all cores)".
void CheckThreads(long long threads);

}  // namespace trigrasp
