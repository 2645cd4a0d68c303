#include "trigrasp/silhouette/png.hpp"

#include "trigrasp/planner/object.hpp"

#include <png.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace trigrasp {
namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& what) { throw InputError(source + ": " + what); }

std::uint8_t Luma(int r, int g, int b) { return static_cast<std::uint8_t>((299 * r + 587 * g + 114 * b + 500) / 1000); }

std::uint8_t OverBlack(int grey, int alpha) { return static_cast<std::uint8_t>((grey * alpha + 127) / 255); }

// Frees the simplified-API state on every path out (png_image_finish_read
// frees it itself, and png_image_free is then a no-op).
struct ImageGuard {
  png_image* image;
  ~ImageGuard() { png_image_free(image); }
};

}  // namespace

GreyImage DecodePng(const std::string& bytes, const std::string& source) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  const ImageGuard guard{&image};
  // Reads the signature and every chunk up to the image data: the size is
  // known here, before anything the size of the image is allocated.
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    Fail(source, std::string("not a readable PNG (libpng: ") + image.message + ")");
  }
  // Width and height are 31-bit in PNG; their product is taken in 64 bits.
  const std::uint64_t w = image.width, h = image.height;
  if (w == 0 || h == 0 || w > static_cast<std::uint64_t>(kMaxPngSide) || h > static_cast<std::uint64_t>(kMaxPngSide) ||
      w * h > static_cast<std::uint64_t>(kMaxPngPixels)) {
    Fail(source, "image size " + std::to_string(w) + " x " + std::to_string(h) + " is over the bound of " +
                     std::to_string(kMaxPngSide) + " pixels a side and " + std::to_string(kMaxPngPixels) +
                     " pixels in all");
  }
  // 16-bit samples without gamma information are taken as sRGB, like 8-bit
  // ones (libpng would assume linear light), so 65535 reads as 255.
  image.flags |= PNG_IMAGE_FLAG_16BIT_sRGB;
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> rgba(static_cast<size_t>(PNG_IMAGE_SIZE(image)));
  if (!png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr)) {
    Fail(source, std::string("corrupt or truncated PNG (libpng: ") + image.message + ")");
  }
  GreyImage out;
  out.width = static_cast<int>(w);
  out.height = static_cast<int>(h);
  out.pixels.resize(static_cast<size_t>(w * h));
  for (size_t p = 0; p < out.pixels.size(); ++p) {
    const std::uint8_t* s = rgba.data() + 4 * p;
    out.pixels[p] = OverBlack(Luma(s[0], s[1], s[2]), s[3]);
  }
  return out;
}

GreyImage ReadPng(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) Fail(path, "is a directory, not a PNG file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open PNG file (" + std::string(std::strerror(errno)) + ")");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) Fail(path, "cannot tell the file size");
  if (size > kMaxPngBytes) {
    Fail(path, "file of " + std::to_string(size) + " bytes is over the bound of " + std::to_string(kMaxPngBytes));
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  in.read(bytes.data(), size);
  if (in.bad() || in.gcount() != size) Fail(path, "read error");
  return DecodePng(bytes, path);
}

}  // namespace trigrasp
