#include "trigrasp/silhouette/png.hpp"

#include "trigrasp/planner/object.hpp"

#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace trigrasp {
namespace {

constexpr std::int64_t kMaxPixels = std::int64_t{1} << 26;

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

std::uint32_t ReadU32(const std::string& b, size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at])} << 24) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 2])} << 8) |
         std::uint32_t{static_cast<unsigned char>(b[at + 3])};
}

int Paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

std::uint8_t Luma(int r, int g, int b) {
  return static_cast<std::uint8_t>((299 * r + 587 * g + 114 * b + 500) / 1000);
}

std::uint8_t OverBlack(int grey, int alpha) { return static_cast<std::uint8_t>((grey * alpha + 127) / 255); }

std::string Inflate(const std::string& data, size_t expected, const std::string& source) {
  std::string out(expected, '\0');
  z_stream z{};
  if (inflateInit(&z) != Z_OK) Fail(source, "cannot initialise zlib");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&z, Z_FINISH);
  const size_t produced = out.size() - z.avail_out;
  inflateEnd(&z);
  if (rc != Z_STREAM_END || produced != expected) {
    std::ostringstream m;
    m << "corrupt or truncated image data (zlib status " << rc << ", " << produced << " of " << expected
      << " bytes)";
    Fail(source, m.str());
  }
  return out;
}

}  // namespace

GreyImage DecodePng(const std::string& bytes, const std::string& source) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 8 || bytes.compare(0, 8, kSignature, 8) != 0) Fail(source, "not a PNG file (bad signature)");
  int width = 0, height = 0, depth = 0, colour = -1, interlace = 0;
  bool have_header = false, have_end = false;
  std::string idat;
  std::vector<std::array<int, 4>> palette;  // r, g, b, alpha
  std::string trns;
  size_t at = 8;
  while (at < bytes.size() && !have_end) {
    if (at + 12 > bytes.size()) Fail(source, "truncated chunk at byte " + std::to_string(at));
    const std::uint32_t length = ReadU32(bytes, at);
    if (length > bytes.size() - at - 12) Fail(source, "truncated chunk at byte " + std::to_string(at));
    const std::string type = bytes.substr(at + 4, 4);
    const std::string data = bytes.substr(at + 8, length);
    const std::uint32_t crc = ReadU32(bytes, at + 8 + length);
    const uLong computed = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data() + at + 4),
                                 static_cast<uInt>(length + 4));
    if (computed != crc) Fail(source, "bad CRC in chunk " + type);
    at += 12 + length;
    if (!have_header && type != "IHDR") Fail(source, "the first chunk is " + type + ", not IHDR");
    if (type == "IHDR") {
      if (length != 13) Fail(source, "IHDR has length " + std::to_string(length) + ", expected 13");
      const std::uint32_t w = ReadU32(data, 0), h = ReadU32(data, 4);
      depth = static_cast<unsigned char>(data[8]);
      colour = static_cast<unsigned char>(data[9]);
      interlace = static_cast<unsigned char>(data[12]);
      if (w == 0 || h == 0 || static_cast<std::int64_t>(w) * h > kMaxPixels) {
        Fail(source, "unsupported image size " + std::to_string(w) + " x " + std::to_string(h));
      }
      width = static_cast<int>(w);
      height = static_cast<int>(h);
      if (data[10] != 0 || data[11] != 0) Fail(source, "unknown compression or filter method");
      if (depth != 8) Fail(source, "bit depth " + std::to_string(depth) + " is not supported (only 8)");
      if (interlace != 0) Fail(source, "interlaced PNGs are not supported");
      if (colour != 0 && colour != 2 && colour != 3 && colour != 4 && colour != 6) {
        Fail(source, "unknown colour type " + std::to_string(colour));
      }
      have_header = true;
    } else if (type == "PLTE") {
      if (length % 3 != 0 || length == 0 || length > 768) Fail(source, "bad palette length " + std::to_string(length));
      for (size_t k = 0; k < length; k += 3) {
        palette.push_back({static_cast<unsigned char>(data[k]), static_cast<unsigned char>(data[k + 1]),
                           static_cast<unsigned char>(data[k + 2]), 255});
      }
    } else if (type == "tRNS") {
      trns = data;
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      have_end = true;
    } else if (!(type[0] & 0x20)) {
      Fail(source, "unknown critical chunk " + type);
    }
  }
  if (!have_header) Fail(source, "no IHDR chunk");
  if (!have_end) Fail(source, "no IEND chunk (truncated file)");
  if (idat.empty()) Fail(source, "no image data (IDAT)");
  if (colour == 3) {
    if (palette.empty()) Fail(source, "palette image without a PLTE chunk");
    for (size_t k = 0; k < trns.size() && k < palette.size(); ++k) palette[k][3] = static_cast<unsigned char>(trns[k]);
  }
  const int channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 3 ? 1 : colour == 4 ? 2 : 4;
  const size_t stride = static_cast<size_t>(width) * channels;
  const std::string raw = Inflate(idat, static_cast<size_t>(height) * (stride + 1), source);

  // Undo the per-row filters (PNG spec, section 9).
  std::vector<std::uint8_t> rows(static_cast<size_t>(height) * stride, 0);
  for (int y = 0; y < height; ++y) {
    const int filter = static_cast<unsigned char>(raw[static_cast<size_t>(y) * (stride + 1)]);
    const auto* in = reinterpret_cast<const std::uint8_t*>(raw.data()) + static_cast<size_t>(y) * (stride + 1) + 1;
    std::uint8_t* cur = rows.data() + static_cast<size_t>(y) * stride;
    const std::uint8_t* up = y > 0 ? cur - stride : nullptr;
    for (size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<size_t>(channels) ? cur[x - channels] : 0;
      const int b = up ? up[x] : 0;
      const int c = (up && x >= static_cast<size_t>(channels)) ? up[x - channels] : 0;
      int v = in[x];
      switch (filter) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: v += Paeth(a, b, c); break;
        default: Fail(source, "unknown filter type " + std::to_string(filter) + " in row " + std::to_string(y + 1));
      }
      cur[x] = static_cast<std::uint8_t>(v & 0xff);
    }
  }

  GreyImage image;
  image.width = width;
  image.height = height;
  image.pixels.resize(static_cast<size_t>(width) * height);
  const bool key = (colour == 0 && trns.size() >= 2) || (colour == 2 && trns.size() >= 6);
  // tRNS colour keys are 16-bit big-endian samples.
  auto key_sample = [&](int k) {
    return (static_cast<unsigned char>(trns[static_cast<size_t>(2 * k)]) << 8) |
           static_cast<unsigned char>(trns[static_cast<size_t>(2 * k + 1)]);
  };
  for (size_t p = 0; p < image.pixels.size(); ++p) {
    const std::uint8_t* s = rows.data() + p * channels;
    std::uint8_t g = 0;
    switch (colour) {
      case 0: g = (key && s[0] == key_sample(0)) ? 0 : s[0]; break;
      case 2:
        g = (key && s[0] == key_sample(0) && s[1] == key_sample(1) && s[2] == key_sample(2)) ? 0
                                                                                            : Luma(s[0], s[1], s[2]);
        break;
      case 3: {
        if (s[0] >= palette.size()) Fail(source, "palette index " + std::to_string(s[0]) + " out of range");
        const auto& e = palette[s[0]];
        g = OverBlack(Luma(e[0], e[1], e[2]), e[3]);
        break;
      }
      case 4: g = OverBlack(s[0], s[1]); break;
      default: g = OverBlack(Luma(s[0], s[1], s[2]), s[3]); break;
    }
    image.pixels[p] = g;
  }
  return image;
}

GreyImage ReadPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open PNG file (" + std::string(std::strerror(errno)) + ")");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return DecodePng(buffer.str(), path);
}

}  // namespace trigrasp
