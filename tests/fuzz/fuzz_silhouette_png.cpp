/// @file fuzz_silhouette_png.cpp
/// libFuzzer harness for the silhouette import path on untrusted bytes:
/// DecodePng, then TraceSilhouette of the decoded image. Each either
/// succeeds or throws InputError.
///
/// Two modes, by the first byte. Odd (as the PNG signature's 0x89): the bytes are the PNG file itself
/// (header and chunk handling). Even: the bytes describe an image (size,
/// color type, depth, interlacing, samples) that libpng writes as a valid
/// PNG first; random file bytes rarely survive libpng's CRC and zlib
/// checks, so without this mode tracing would only ever see the seeds.

#include "support/png_writer.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/silhouette/png.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

// The PNG of the image the bytes describe: width and height 1..64, one of
// the five color types with a depth it allows, samples cycled from the
// rest of the bytes.
std::string DescribedPng(const std::uint8_t* data, std::size_t size) {
  trigrasp::testing::PngSpec spec;
  auto byte = [&](std::size_t i) { return i < size ? data[i] : std::uint8_t{0}; };
  spec.width = 1 + byte(1) % 64;
  spec.height = 1 + byte(2) % 64;
  static constexpr int kColors[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                    PNG_COLOR_TYPE_RGBA, PNG_COLOR_TYPE_PALETTE};
  spec.color = kColors[byte(3) % 5];
  const bool grey = spec.color == PNG_COLOR_TYPE_GRAY, palette = spec.color == PNG_COLOR_TYPE_PALETTE;
  static constexpr int kDepths[] = {1, 2, 4, 8, 16};
  spec.depth = grey ? kDepths[byte(4) % 5] : palette ? kDepths[byte(4) % 4] : (byte(4) & 1 ? 16 : 8);
  spec.interlaced = (byte(5) & 1) != 0;
  const int channels = spec.color == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                       : spec.color == PNG_COLOR_TYPE_RGB      ? 3
                       : spec.color == PNG_COLOR_TYPE_RGBA     ? 4
                                                               : 1;
  const int max = (1 << spec.depth) - 1;
  const std::size_t count = static_cast<std::size_t>(spec.width) * spec.height * channels;
  spec.samples.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t at = size > 6 ? 6 + i % (size - 6) : 0;
    const int v = byte(at) | (spec.depth == 16 ? byte(at + 1) << 8 : 0);
    spec.samples[i] = static_cast<std::uint16_t>(v % (max + 1));
  }
  if (palette) {
    for (int c = 0; c <= max; ++c) {
      const auto v = static_cast<png_byte>(byte(6 + static_cast<std::size_t>(c)));
      spec.palette.push_back(png_color{v, v, static_cast<png_byte>(255 - v)});
    }
    if (byte(5) & 2) spec.alpha.assign(spec.palette.size() / 2 + 1, static_cast<png_byte>(byte(7)));
  }
  return trigrasp::testing::WritePng(spec);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string bytes;
  if (data[0] & 1) {
    bytes.assign(reinterpret_cast<const char*>(data), size);  // 0x89, the PNG signature, is odd
  } else {
    try {
      bytes = DescribedPng(data, size);
    } catch (const std::runtime_error&) {
      return 0;  // a description libpng will not write
    }
  }
  try {
    const trigrasp::GreyImage image = trigrasp::DecodePng(bytes, "fuzz.png");
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height)) {
      std::abort();
    }
    // Tracing is linear in the pixels; a huge, highly compressible image is
    // valid input but would only slow the search down.
    if (image.pixels.size() > (size_t{1} << 20)) return 0;
    trigrasp::SilhouetteOptions options;
    options.points = 24;
    const trigrasp::Silhouette s = trigrasp::TraceSilhouette(image, options, "fuzz.png");
    if (s.contour.empty() || s.pixels <= 0) std::abort();
  } catch (const trigrasp::InputError&) {
    // Rejected with a message: the expected outcome for bad input.
  }
  return 0;
}
