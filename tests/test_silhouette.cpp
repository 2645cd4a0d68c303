// Tests of png.hpp and silhouette.hpp: decoding, tracing, and the MPEG-7
// silhouettes (skipped when the data set is absent).

#include "trigrasp/silhouette/png.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include "trigrasp/planner/generators.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

namespace trigrasp {
namespace {

const std::string kMpeg7 = std::string(TRIGRASP_SOURCE_DIR) + "/../shared/datasets/mpeg7";

// A PNG writer for the tests (filter 0 or 1 on every row).
void PutU32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

std::string Chunk(const std::string& type, const std::string& data) {
  std::string c;
  PutU32(c, static_cast<std::uint32_t>(data.size()));
  const std::string body = type + data;
  c += body;
  PutU32(c, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
  return c;
}

std::string EncodePng(int w, int h, int colour, int channels, const std::vector<std::uint8_t>& samples,
                      int depth = 8, int interlace = 0, const std::string& extra = "", int filter = 1) {
  std::string ihdr;
  PutU32(ihdr, static_cast<std::uint32_t>(w));
  PutU32(ihdr, static_cast<std::uint32_t>(h));
  ihdr += {static_cast<char>(depth), static_cast<char>(colour), 0, 0, static_cast<char>(interlace)};
  std::string raw;
  const size_t stride = static_cast<size_t>(w) * channels;
  for (int y = 0; y < h; ++y) {
    raw.push_back(static_cast<char>(filter));
    for (size_t x = 0; x < stride; ++x) {
      const int v = samples[y * stride + x];
      const int left = (filter == 1 && x >= static_cast<size_t>(channels)) ? samples[y * stride + x - channels] : 0;
      raw.push_back(static_cast<char>((v - left) & 0xff));
    }
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
           static_cast<uLong>(raw.size()));
  z.resize(size);
  return std::string("\x89PNG\r\n\x1a\n", 8) + Chunk("IHDR", ihdr) + extra + Chunk("IDAT", z) + Chunk("IEND", "");
}

// A filled disc of radius r (pixels) centred in a w x w image.
std::vector<std::uint8_t> Disc(int w, double r) {
  std::vector<std::uint8_t> px(static_cast<size_t>(w) * w, 0);
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dx = x + 0.5 - w / 2.0, dy = y + 0.5 - w / 2.0;
      if (dx * dx + dy * dy <= r * r) px[static_cast<size_t>(y) * w + x] = 255;
    }
  }
  return px;
}

TEST(Png, DecodesGreyRgbRgbaAndPaletteAlike) {
  const int w = 5, h = 3;
  std::vector<std::uint8_t> grey(w * h);
  for (int i = 0; i < w * h; ++i) grey[static_cast<size_t>(i)] = static_cast<std::uint8_t>(17 * i);
  std::vector<std::uint8_t> rgb, rgba, index;
  for (auto g : grey) {
    rgb.insert(rgb.end(), {g, g, g});
    rgba.insert(rgba.end(), {g, g, g, 255});
  }
  std::string plte;
  for (int i = 0; i < w * h; ++i) {
    plte += {static_cast<char>(grey[static_cast<size_t>(i)]), static_cast<char>(grey[static_cast<size_t>(i)]),
             static_cast<char>(grey[static_cast<size_t>(i)])};
    index.push_back(static_cast<std::uint8_t>(i));
  }
  for (const auto& bytes : {EncodePng(w, h, 0, 1, grey), EncodePng(w, h, 2, 3, rgb), EncodePng(w, h, 6, 4, rgba),
                            EncodePng(w, h, 3, 1, index, 8, 0, Chunk("PLTE", plte)), EncodePng(w, h, 0, 1, grey, 8, 0, "", 0)}) {
    const GreyImage img = DecodePng(bytes, "test.png");
    ASSERT_EQ(img.width, w);
    ASSERT_EQ(img.height, h);
    EXPECT_EQ(img.pixels, grey);
  }
  // Transparency composites over black.
  const GreyImage half = DecodePng(EncodePng(1, 1, 6, 4, {255, 255, 255, 128}), "a.png");
  EXPECT_EQ(half.pixels[0], 128);
}

TEST(Png, RejectsWhatItCannotReadWithAClearMessage) {
  const std::vector<std::uint8_t> px(16, 0);
  auto expect_error = [](const std::string& bytes, const std::string& pattern) {
    try {
      DecodePng(bytes, "img.png");
      ADD_FAILURE() << "no error for " << pattern;
    } catch (const InputError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex("^img\\.png: .*" + pattern))) << e.what();
    }
  };
  expect_error("not a png at all", "not a PNG");
  expect_error(EncodePng(4, 4, 0, 1, px, 16), "bit depth 16");
  expect_error(EncodePng(4, 4, 0, 1, px, 8, 1), "interlaced");
  expect_error(EncodePng(4, 4, 5, 1, px), "colour type 5");
  expect_error(EncodePng(4, 4, 3, 1, px), "without a PLTE");
  std::string bad_crc = EncodePng(4, 4, 0, 1, px);
  bad_crc[30] ^= 1;  // inside IHDR's CRC
  expect_error(bad_crc, "CRC");
  const std::string full = EncodePng(4, 4, 0, 1, px);
  expect_error(full.substr(0, full.size() - 20), "truncated|no IEND");
  EXPECT_THROW(ReadPng("/nonexistent/silhouette.png"), InputError);
}

TEST(Silhouette, ADiscTracesToACircleOfTheRightSize) {
  const int w = 120;
  const double r = 40.0;
  GreyImage img{w, w, Disc(w, r)};
  const Silhouette s = TraceSilhouette(img, SilhouetteOptions{}, "disc");
  EXPECT_EQ(s.components, 1);
  EXPECT_NEAR(std::abs(SignedArea(s.contour)), std::numbers::pi * r * r, 0.01 * std::numbers::pi * r * r);
  EXPECT_NEAR(Perimeter(s.contour), 2 * std::numbers::pi * r, 0.01 * 2 * std::numbers::pi * r);
  EXPECT_GT(SignedArea(s.contour), 0);  // counter-clockwise with y up
  for (const auto& p : s.contour) EXPECT_NEAR((p - Eigen::Vector2d(w / 2.0, w / 2.0)).norm(), r, 1.0);
  // The first point is the rightmost.
  for (const auto& p : s.contour) EXPECT_LE(p.x(), s.contour[0].x());
}

TEST(Silhouette, KeepsTheLargestComponentAndFillsItsHoles) {
  const int w = 100;
  std::vector<std::uint8_t> px = Disc(w, 30);
  for (int y = 45; y < 55; ++y) {
    for (int x = 45; x < 55; ++x) px[static_cast<size_t>(y) * w + x] = 0;  // a hole
  }
  for (int y = 2; y < 6; ++y) {
    for (int x = 2; x < 6; ++x) px[static_cast<size_t>(y) * w + x] = 255;  // a speck
  }
  const Silhouette s = TraceSilhouette(GreyImage{w, w, px}, SilhouetteOptions{}, "holed");
  EXPECT_EQ(s.components, 2);
  EXPECT_EQ(s.holes_filled, 100);
  EXPECT_NEAR(std::abs(SignedArea(s.contour)), static_cast<double>(s.pixels), 0.01 * s.pixels);
  for (const auto& p : s.contour) EXPECT_GT(p.x(), 10.0);
}

TEST(Silhouette, BadOptionsAndEmptyImagesThrow) {
  const GreyImage black{10, 10, std::vector<std::uint8_t>(100, 0)};
  EXPECT_THROW(TraceSilhouette(black, SilhouetteOptions{}, "black"), InputError);
  SilhouetteOptions bad;
  bad.threshold = 0;
  EXPECT_THROW(TraceSilhouette(GreyImage{10, 10, Disc(10, 3)}, bad, "x"), InputError);
  bad = SilhouetteOptions{};
  bad.sigma = std::nan("");
  EXPECT_THROW(TraceSilhouette(GreyImage{10, 10, Disc(10, 3)}, bad, "x"), InputError);
}

double ConvexHullArea(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> hull;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  for (int pass = 0; pass < 2; ++pass) {
    const size_t base = hull.size();
    for (const auto& q : p) {
      while (hull.size() >= base + 2 && cross(hull[hull.size() - 2], hull.back(), q) <= 0) hull.pop_back();
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(p.begin(), p.end());
  }
  return SignedArea(hull);
}

TEST(Mpeg7, EverySilhouetteImportsIntoAValidObjectOfTheRightSize) {
  if (!std::filesystem::is_directory(kMpeg7)) GTEST_SKIP() << "no MPEG-7 silhouettes at " << kMpeg7;
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(kMpeg7)) {
    if (e.path().extension() != ".png") continue;
    SCOPED_TRACE(e.path().filename().string());
    ++count;
    SilhouetteOptions options;
    options.points = 200;
    const Object o = ImportSilhouette(e.path().string(), options);  // MakeObject validated it
    EXPECT_EQ(o.size(), 200);
    EXPECT_TRUE(o.counter_clockwise);
    const Silhouette s = TraceSilhouette(ReadPng(e.path().string()), options, e.path().string());
    // Area: the contour encloses the object's pixels, within 1 %.
    EXPECT_NEAR(std::abs(SignedArea(s.contour)), static_cast<double>(s.pixels), 0.01 * s.pixels);
    EXPECT_NEAR(std::abs(SignedArea(o.points)), static_cast<double>(s.pixels), 0.01 * s.pixels);
    // Perimeter: between the count of boundary pixels (an 8-connected chain
    // counting diagonal steps as 1) and the count of pixel edges (crack
    // length), the classic lower and upper pixel estimates.
    const double perimeter = Perimeter(s.contour);
    EXPECT_GE(perimeter, static_cast<double>(s.boundary_pixels));
    EXPECT_LE(perimeter, static_cast<double>(s.crack_edges));
    EXPECT_NEAR(Perimeter(o.points), perimeter, 0.03 * perimeter);
  }
  EXPECT_EQ(count, 12);
}

TEST(Mpeg7, TheHorseshoeIsStronglyConcave) {
  const std::string path = kMpeg7 + "/horseshoe-2.png";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  SilhouetteOptions options;
  options.points = 200;
  const Object o = ImportSilhouette(path, options);
  EXPECT_GT(CountReflexVertices(o.points), 20);
  EXPECT_LT(std::abs(SignedArea(o.points)) / ConvexHullArea(o.points), 0.6);
  // The apple, by contrast, fills most of its hull.
  const std::string apple = kMpeg7 + "/apple-1.png";
  if (std::filesystem::exists(apple)) {
    const Object a = ImportSilhouette(apple, options);
    EXPECT_GT(std::abs(SignedArea(a.points)) / ConvexHullArea(a.points), 0.9);
  }
}

}  // namespace
}  // namespace trigrasp
