/// @file fuzz_silhouette_png.cpp
/// libFuzzer harness for the silhouette import path on untrusted bytes:
/// DecodePng, then TraceSilhouette of the decoded image. Each either
/// succeeds or throws InputError.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/silhouette/png.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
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
