#include "trigrasp/support/input_error.hpp"

namespace trigrasp {

std::string EscapeNonPrintable(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    }
  }
  return out;
}

InputError::InputError(const std::string& what) : std::runtime_error(EscapeNonPrintable(what)) {}

}  // namespace trigrasp
