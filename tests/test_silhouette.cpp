// Tests of png.hpp and silhouette.hpp: decoding, tracing, and the MPEG-7
// silhouettes (skipped when the data set is absent).

#include "trigrasp/silhouette/png.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include "trigrasp/planner/generators.hpp"

#include "support/png_writer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

namespace trigrasp {
namespace {

const std::string kMpeg7 = std::string(TRIGRASP_SOURCE_DIR) + "/../shared/datasets/mpeg7";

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

using testing::PngSpec;
using testing::WritePng;

PngSpec Spec(int w, int h, int color, std::vector<std::uint16_t> samples, int depth = 8) {
  PngSpec spec;
  spec.width = w;
  spec.height = h;
  spec.color = color;
  spec.depth = depth;
  spec.samples = std::move(samples);
  return spec;
}

TEST(Png, DecodesEveryColorTypeDepthAndInterlaceAlike) {
  const int w = 5, h = 3;
  std::vector<std::uint8_t> grey(w * h);
  for (int i = 0; i < w * h; ++i) grey[static_cast<size_t>(i)] = static_cast<std::uint8_t>(17 * i);
  std::vector<std::uint16_t> g8, rgb, rgba, index, g16;
  PngSpec palette = Spec(w, h, PNG_COLOR_TYPE_PALETTE, {});
  for (int i = 0; i < w * h; ++i) {
    const std::uint16_t g = grey[static_cast<size_t>(i)];
    g8.push_back(g);
    rgb.insert(rgb.end(), {g, g, g});
    rgba.insert(rgba.end(), {g, g, g, 255});
    g16.push_back(static_cast<std::uint16_t>(g * 257));
    palette.palette.push_back({static_cast<png_byte>(g), static_cast<png_byte>(g), static_cast<png_byte>(g)});
    palette.samples.push_back(static_cast<std::uint16_t>(i));
  }
  PngSpec interlaced = Spec(w, h, PNG_COLOR_TYPE_GRAY, g8);
  interlaced.interlaced = true;
  for (const PngSpec& spec :
       {Spec(w, h, PNG_COLOR_TYPE_GRAY, g8), Spec(w, h, PNG_COLOR_TYPE_RGB, rgb), Spec(w, h, PNG_COLOR_TYPE_RGBA, rgba),
        palette, interlaced, Spec(w, h, PNG_COLOR_TYPE_GRAY, g16, 16)}) {
    const GreyImage img = DecodePng(WritePng(spec), "test.png");
    ASSERT_EQ(img.width, w);
    ASSERT_EQ(img.height, h);
    EXPECT_EQ(img.pixels, grey) << "color type " << spec.color << ", depth " << spec.depth;
  }
  // A 1-bit image: 0 and 1 read as black and white.
  const GreyImage bits = DecodePng(WritePng(Spec(4, 1, PNG_COLOR_TYPE_GRAY, {0, 1, 1, 0}, 1)), "bits.png");
  EXPECT_EQ(bits.pixels, (std::vector<std::uint8_t>{0, 255, 255, 0}));
  // Transparency composites over black: an alpha channel and a palette tRNS.
  EXPECT_EQ(DecodePng(WritePng(Spec(1, 1, PNG_COLOR_TYPE_RGBA, {255, 255, 255, 128})), "a.png").pixels[0], 128);
  PngSpec see_through = Spec(2, 1, PNG_COLOR_TYPE_PALETTE, {0, 1});
  see_through.palette = {{255, 255, 255}, {255, 255, 255}};
  see_through.alpha = {0, 255};
  EXPECT_EQ(DecodePng(WritePng(see_through), "t.png").pixels, (std::vector<std::uint8_t>{0, 255}));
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
  const std::string valid = testing::WriteGreyPng(4, 4, px);
  expect_error("not a png at all", "not a readable PNG");
  expect_error("", "not a readable PNG");
  std::string bad_crc = valid;
  bad_crc[30] ^= 1;  // inside IHDR's CRC
  expect_error(bad_crc, "CRC");
  expect_error(valid.substr(0, valid.size() - 20), "corrupt or truncated|not a readable");
  // The size bound is checked from the header, before the data is read.
  expect_error(testing::WithClaimedSize(valid, 4097, 4096), "image size 4097 x 4096 is over the bound");
  expect_error(testing::WithClaimedSize(valid, 16385, 1), "image size 16385 x 1 is over the bound");
  expect_error(testing::WithClaimedSize(valid, 0x7fffffff, 0x7fffffff), "over the bound|not a readable");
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

TEST(Silhouette, ImportKeepsTheTraceAndTheCommentRecordsIt) {
  const int w = 100;
  std::vector<std::uint8_t> px = Disc(w, 30);
  for (int y = 45; y < 55; ++y) {
    for (int x = 45; x < 55; ++x) px[static_cast<size_t>(y) * w + x] = 0;  // a hole
  }
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "trigrasp_import_disc.png";
  {
    std::ofstream out(path, std::ios::binary);
    out << WritePng(Spec(w, w, PNG_COLOR_TYPE_GRAY, std::vector<std::uint16_t>(px.begin(), px.end())));
  }
  SilhouetteOptions options;
  options.points = 60;
  options.sigma = 0.5;
  const ImportedSilhouette imported = ImportSilhouetteTrace(path.string(), options);
  EXPECT_EQ(imported.object.size(), 60);
  EXPECT_EQ(imported.object.name, "trigrasp_import_disc");
  EXPECT_EQ(imported.trace.components, 1);
  EXPECT_EQ(imported.trace.holes_filled, 100);
  EXPECT_EQ(ImportSilhouette(path.string(), options).points, imported.object.points);
  const std::string comment = SilhouetteCsvComment(imported, options, path.string());
  EXPECT_EQ(comment.substr(0, comment.find('\n')),
            "Imported from the silhouette trigrasp_import_disc.png by trigrasp import-silhouette --points 60 "
            "--threshold 128 --sigma 0.5.");
  EXPECT_NE(comment.find("\nLargest 8-connected component (1 found), holes filled (100 pixels), " +
                         std::to_string(imported.trace.pixels) + " pixels;\n"),
            std::string::npos);
  EXPECT_EQ(std::count(comment.begin(), comment.end(), '\n'), 3);
  std::filesystem::remove(path);
}

double ConvexHullArea(const std::vector<Eigen::Vector2d>& p) { return SignedArea(ConvexHull(p)); }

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
