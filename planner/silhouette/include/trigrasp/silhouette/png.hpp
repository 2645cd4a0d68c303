#pragma once
/// @file png.hpp
/// The PNG reader for silhouettes (libpng): every PNG color type, bit depth
/// and interlace method, decoded to one grey level per pixel.

#include <cstdint>
#include <string>
#include <vector>

namespace trigrasp {

/// Largest width or height accepted (pixels).
inline constexpr int kMaxPngSide = 16384;
/// Largest width x height accepted (4096 x 4096), checked from the header
/// before the image is decoded or any pixel buffer is allocated.
inline constexpr std::int64_t kMaxPngPixels = std::int64_t{1} << 24;
/// Largest PNG file ReadPng reads (bytes).
inline constexpr std::int64_t kMaxPngBytes = std::int64_t{256} << 20;

/// A grey image, row-major, y growing downward (pixel rows as stored).
/// Invariant: pixels.size() == width * height.
struct GreyImage {
  int width = 0;                     ///< Pixels per row.
  int height = 0;                    ///< Rows.
  std::vector<std::uint8_t> pixels;  ///< Grey level 0..255 of each pixel.

  std::uint8_t at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

/// Decodes PNG bytes with libpng, as 8-bit sRGB (16-bit samples without
/// gamma information are taken as sRGB too). Color is reduced to luma
/// (0.299 R + 0.587 G + 0.114 B), and transparency (an alpha channel or a
/// tRNS chunk) composites over black, so a white object on a transparent
/// background reads as white on black. Throws InputError naming @p source
/// and the problem (libpng's message): not a PNG, a bad CRC, a truncated or
/// corrupt stream, an invalid header, a missing palette, or an image over
/// kMaxPngSide a side or kMaxPngPixels in all.
GreyImage DecodePng(const std::string& bytes, const std::string& source);

/// Reads and decodes a PNG file. Throws InputError when the file cannot be
/// read, is a directory or is larger than kMaxPngBytes, and for everything
/// DecodePng rejects.
GreyImage ReadPng(const std::string& path);

}  // namespace trigrasp
