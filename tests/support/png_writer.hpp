#pragma once
// PNG fixtures for the tests, written by libpng (never by hand), and the
// one edit the hostile-input tests need: a header that claims another size.

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace trigrasp::testing {

/// What to write: @p samples holds height rows of width * channels samples
/// (channels from the color type), each 0..2^depth - 1 (16-bit samples
/// as one value per sample, written big-endian by libpng).
struct PngSpec {
  int width = 1;                       ///< Pixels per row.
  int height = 1;                      ///< Rows.
  int color = PNG_COLOR_TYPE_GRAY;     ///< PNG_COLOR_TYPE_*.
  int depth = 8;                       ///< Bits per sample.
  bool interlaced = false;             ///< Adam7.
  std::vector<std::uint16_t> samples;  ///< Row-major samples.
  std::vector<png_color> palette;      ///< PLTE entries (palette images).
  std::vector<png_byte> alpha;         ///< tRNS alpha per palette entry.
};

namespace detail {
inline void Append(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), size);
}
inline void Flush(png_structp) {}
}  // namespace detail

/// The PNG bytes of @p spec. Throws std::runtime_error when libpng refuses it.
inline std::string WritePng(const PngSpec& spec) {
  const int channels = spec.color == PNG_COLOR_TYPE_GRAY         ? 1
                       : spec.color == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                       : spec.color == PNG_COLOR_TYPE_RGB        ? 3
                       : spec.color == PNG_COLOR_TYPE_RGBA       ? 4
                                                                 : 1;
  // Pack the rows before libpng's setjmp: nothing below it owns memory.
  const size_t row_bytes = spec.depth >= 8 ? static_cast<size_t>(spec.width) * channels * (spec.depth / 8)
                                           : (static_cast<size_t>(spec.width) * spec.depth + 7) / 8;
  std::vector<png_byte> packed(row_bytes * spec.height, 0);
  for (int y = 0; y < spec.height; ++y) {
    png_byte* row = packed.data() + row_bytes * y;
    for (int i = 0; i < spec.width * channels; ++i) {
      const std::uint16_t v = spec.samples[static_cast<size_t>(y) * spec.width * channels + i];
      if (spec.depth == 16) {
        row[2 * i] = static_cast<png_byte>(v >> 8);
        row[2 * i + 1] = static_cast<png_byte>(v & 0xff);
      } else if (spec.depth == 8) {
        row[i] = static_cast<png_byte>(v);
      } else {
        const int bit = i * spec.depth;
        row[bit / 8] |= static_cast<png_byte>(v << (8 - spec.depth - bit % 8));
      }
    }
  }
  std::vector<png_bytep> rows(static_cast<size_t>(spec.height));
  for (int y = 0; y < spec.height; ++y) rows[static_cast<size_t>(y)] = packed.data() + row_bytes * y;
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng could not write the test image");
  }
  png_set_write_fn(png, &out, detail::Append, detail::Flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(spec.width), static_cast<png_uint_32>(spec.height), spec.depth,
               spec.color, spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!spec.palette.empty()) png_set_PLTE(png, info, spec.palette.data(), static_cast<int>(spec.palette.size()));
  if (!spec.alpha.empty()) png_set_tRNS(png, info, spec.alpha.data(), static_cast<int>(spec.alpha.size()), nullptr);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

/// An 8-bit grey PNG of the given grey levels (width * height of them).
inline std::string WriteGreyPng(int width, int height, const std::vector<std::uint8_t>& grey) {
  PngSpec spec;
  spec.width = width;
  spec.height = height;
  spec.samples.assign(grey.begin(), grey.end());
  return WritePng(spec);
}

/// @p png with the width and height in its IHDR replaced (and the chunk's
/// CRC recomputed), so the header claims a size the data does not have.
inline std::string WithClaimedSize(std::string png, std::uint32_t width, std::uint32_t height) {
  // Signature (8), IHDR length (4) and type (4), then width and height.
  for (int k = 0; k < 4; ++k) {
    png[16 + k] = static_cast<char>((width >> (24 - 8 * k)) & 0xff);
    png[20 + k] = static_cast<char>((height >> (24 - 8 * k)) & 0xff);
  }
  const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(png.data() + 12), 17);
  for (int k = 0; k < 4; ++k) png[29 + k] = static_cast<char>((crc >> (24 - 8 * k)) & 0xff);
  return png;
}

}  // namespace trigrasp::testing
