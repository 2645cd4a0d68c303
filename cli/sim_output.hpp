#pragma once
/// @file sim_output.hpp
/// The parsing of the physics commands' numeric options, with messages that
/// name the value (the reports themselves are built in sim/report).

#include <array>
#include <string>

namespace trigrasp::cli {

/// Parses "s1,s2,s3"; throws InputError naming the bad field.
std::array<double, 3> ParseContacts(const std::string& text);
/// Parses a finite number; throws InputError naming @p option.
double ParseNumber(const std::string& option, const std::string& text);
/// Parses --magnitude: a finite number > 0; throws InputError naming the text.
double ParseMagnitude(const std::string& text);

}  // namespace trigrasp::cli
