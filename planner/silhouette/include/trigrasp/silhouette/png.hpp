#pragma once
/// @file png.hpp
/// A small PNG reader for silhouettes: 8-bit, non-interlaced grey, grey +
/// alpha, RGB, RGBA and palette images, decoded to one grey level per pixel.

#include <cstdint>
#include <string>
#include <vector>

namespace trigrasp {

/// A grey image, row-major, y growing downward (pixel rows as stored).
/// Invariant: pixels.size() == width * height.
struct GreyImage {
  int width = 0;                     ///< Pixels per row.
  int height = 0;                    ///< Rows.
  std::vector<std::uint8_t> pixels;  ///< Grey level 0..255 of each pixel.

  std::uint8_t at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

/// Decodes PNG bytes. Colour is reduced to luma (0.299 R + 0.587 G +
/// 0.114 B), and transparency (an alpha channel or a tRNS chunk) composites
/// over black, so a white object on a transparent background reads as white
/// on black. Throws InputError naming @p source and the problem: not a PNG, a
/// bad CRC, a truncated or corrupt stream, a bit depth other than 8,
/// interlacing, an unknown colour type or filter, a missing palette, or an
/// image larger than 2^26 pixels.
GreyImage DecodePng(const std::string& bytes, const std::string& source);

/// Reads and decodes a PNG file. Throws InputError when the file cannot be
/// read, and for everything DecodePng rejects.
GreyImage ReadPng(const std::string& path);

}  // namespace trigrasp
