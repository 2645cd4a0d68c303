#pragma once
/// @file object_io.hpp
/// Reading objects from CSV and writing them back.

#include "trigrasp/planner/object.hpp"

#include <string>

namespace trigrasp {

/// Largest object file ReadObjectCsv reads (bytes): room for kMaxObjectPoints
/// full-precision x,y,theta lines and comments.
inline constexpr long long kMaxObjectFileBytes = 256LL << 20;

/// Reads an object from CSV: an optional run of `#` comment or blank lines, a
/// header `x,y` or `x,y,theta`, then one point per line in boundary order
/// (`theta` is the inward normal angle in radians). Throws InputError with
/// "FILE:LINE: problem" for an unreadable file, a file over
/// kMaxObjectFileBytes, a bad header, an unparsable or non-finite value, a
/// wrong field count, a point beyond kMaxObjectPoints (named at its line,
/// before the rest is parsed), a PNG image (saying how to read one), and
/// everything MakeObject rejects.
Object ReadObjectCsv(const std::string& path);

/// Parses CSV text; @p source names it in messages.
Object ParseObjectCsv(const std::string& text, const std::string& source);

/// The name outputs give the object read from @p path: the file's stem
/// ("blob223" for "scenarios/objects/blob223.csv"), or the path when it has none.
std::string ObjectFileLabel(const std::string& path);

/// ReadObjectCsv(@p path), the object named ObjectFileLabel(@p path).
Object ReadNamedObjectCsv(const std::string& path);

/// CSV text with header `x,y,theta`, full double precision, round-trippable.
std::string FormatObjectCsv(const Object& object, const std::string& comment = "");

}  // namespace trigrasp
