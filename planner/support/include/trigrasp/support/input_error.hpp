#pragma once
/// @file input_error.hpp
/// The one exception for misuse and bad input, which every library throws
/// and every command turns into a message and exit status 2.

#include <stdexcept>
#include <string>
#include <string_view>

namespace trigrasp {

/// Misuse or bad input: the message names the offending value (and file and
/// line where there is one). Expected outcomes ("not force closure", "no
/// region") are values, never this exception.
class InputError : public std::runtime_error {
 public:
  /// Every message quoting input passes through here, so bytes outside
  /// printable ASCII (a NUL, a newline, binary from a file) are escaped as
  /// \xNN: what() is always one printable line, cut at no NUL.
  explicit InputError(const std::string& what);
  explicit InputError(const char* what) : InputError(std::string(what)) {}
};

/// @p text with every byte outside printable ASCII (0x20..0x7e) written as
/// \xNN (two lower-case hex digits).
std::string EscapeNonPrintable(std::string_view text);

}  // namespace trigrasp
