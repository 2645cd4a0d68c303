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

// A disc of radius r centred at (cx, cy) drawn with grey level v into px (w wide).
void DrawDisc(std::vector<std::uint8_t>& px, int w, double cx, double cy, double r, std::uint8_t v) {
  const int h = static_cast<int>(px.size()) / w;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= r * r) px[static_cast<size_t>(y) * w + x] = v;
    }
  }
}

// Throws InputError whose message matches the regex @p pattern.
void ExpectRefused(const GreyImage& img, const SilhouetteOptions& options, const std::string& pattern) {
  try {
    TraceSilhouette(img, options, "img.png");
    ADD_FAILURE() << "no error; expected " << pattern;
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("^img\\.png: " + pattern))) << e.what();
  }
}

TEST(Silhouette, TheObjectIsTheSideAwayFromTheBorderDarkOnLightOrLightOnDark) {
  const int w = 120;
  const std::vector<std::uint8_t> light_on_dark = Disc(w, 40);
  std::vector<std::uint8_t> dark_on_light = light_on_dark;
  for (auto& v : dark_on_light) v = static_cast<std::uint8_t>(255 - v);
  const Silhouette a = TraceSilhouette(GreyImage{w, w, light_on_dark}, SilhouetteOptions{}, "a");
  const Silhouette b = TraceSilhouette(GreyImage{w, w, dark_on_light}, SilhouetteOptions{}, "b");
  EXPECT_FALSE(a.dark_object);
  EXPECT_TRUE(b.dark_object);
  // The same disc either way (the threshold splits 0 and 255 alike), never the frame.
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NEAR(std::abs(SignedArea(b.contour)), std::numbers::pi * 40 * 40, 0.01 * std::numbers::pi * 40 * 40);
  ASSERT_EQ(a.contour.size(), b.contour.size());
  for (size_t i = 0; i < a.contour.size(); ++i) EXPECT_LT((a.contour[i] - b.contour[i]).norm(), 1e-9);
  // --invert takes the other side: here the background, which touches the border.
  SilhouetteOptions invert;
  invert.invert = true;
  ExpectRefused(GreyImage{w, w, dark_on_light}, invert,
                "the light object on a dark background \\(\\d+ pixels\\) touches the image border on 476 pixels "
                "\\(top 120, bottom 120, left 120, right 120\\).*pass no --invert if the object is the dark side");
}

TEST(Silhouette, AShapeTouchingTheBorderIsRefusedUnlessAllowed) {
  const int w = 100;
  std::vector<std::uint8_t> px(static_cast<size_t>(w) * w, 0);
  DrawDisc(px, w, 50, 90, 30, 255);  // runs off the bottom edge
  ExpectRefused(GreyImage{w, w, px}, SilhouetteOptions{},
                "the light object on a dark background \\(\\d+ pixels\\) touches the image border on \\d+ "
                "pixels \\(top 0, bottom \\d+, left 0, right 0\\), so its outline there would be the image's edge; "
                "pad the image with background, pass --invert if the object is the dark side, or --allow-border");
  SilhouetteOptions allow;
  allow.allow_border = true;
  const Silhouette s = TraceSilhouette(GreyImage{w, w, px}, allow, "img.png");
  EXPECT_GT(s.border_contact, 40);
  EXPECT_FALSE(s.dark_object);
}

TEST(Silhouette, AFrameIsRefusedAsFillingTheImage) {
  const int w = 100;
  // A light object on dark inside a light frame along the border: the
  // border is light, so the dark inside would be the object.
  std::vector<std::uint8_t> framed = Disc(w, 30);
  for (int i = 0; i < w; ++i) {
    for (const size_t p : {static_cast<size_t>(i), static_cast<size_t>(w - 1) * w + i, static_cast<size_t>(i) * w,
                           static_cast<size_t>(i) * w + w - 1}) {
      framed[p] = 255;
    }
  }
  ExpectRefused(GreyImage{w, w, framed}, SilhouetteOptions{},
                "the dark object on a light background, its holes filled, covers 96% of the 100 x 100 image \\(more "
                "than 75%\\): a frame or the background, not an object; crop the image.*or pass --invert");
  // A frame drawn inside a dark margin, larger than the disc: the light
  // ring, filled, is most of the image.
  std::vector<std::uint8_t> ring = Disc(w, 30);
  for (int y = 3; y < w - 3; ++y) {
    for (int x = 3; x < w - 3; ++x) {
      if (x < 13 || y < 13 || x >= w - 13 || y >= w - 13) ring[static_cast<size_t>(y) * w + x] = 255;
    }
  }
  ExpectRefused(GreyImage{w, w, ring}, SilhouetteOptions{},
                "the light object on a dark background, its holes filled, covers 88% of the 100 x 100 image");
}

TEST(Silhouette, OfTwoShapesTheLargestIsTakenAndTheSummarySaysSo) {
  const int w = 160, h = 100;
  std::vector<std::uint8_t> px(static_cast<size_t>(w) * h, 0);
  DrawDisc(px, w, 50, 50, 30, 255);
  DrawDisc(px, w, 125, 50, 20, 255);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "trigrasp_two_shapes.png";
  {
    std::ofstream out(path, std::ios::binary);
    out << testing::WriteGreyPng(w, h, px);
  }
  SilhouetteOptions options;
  options.points = 60;
  const ImportedSilhouette imported = ImportSilhouetteTrace(path.string(), options);
  std::filesystem::remove(path);
  EXPECT_EQ(imported.trace.components, 2);
  for (const auto& p : imported.object.points) EXPECT_LT(p.x(), 85.0);  // the disc of radius 30
  EXPECT_NEAR(std::abs(SignedArea(imported.trace.contour)), std::numbers::pi * 30 * 30, 0.01 * std::numbers::pi * 900);
  const std::string summary = SilhouetteSummary(imported);
  EXPECT_TRUE(std::regex_search(summary, std::regex("^60 points from \\d+ pixels of the light object on a dark "
                                                    "background, the largest of 2 shapes \\(the other 1: \\d+ "
                                                    "pixels in all\\), area ")))
      << summary;
  EXPECT_NEAR(static_cast<double>(imported.trace.other_pixels), std::numbers::pi * 20 * 20,
              0.02 * std::numbers::pi * 400);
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
    // Four are tight crops that touch the border: refused unless allowed.
    options.allow_border = true;
    const ImportedSilhouette imported = ImportSilhouetteTrace(e.path().string(), options);
    EXPECT_FALSE(imported.trace.dark_object);
    if (imported.trace.border_contact > 0) {
      SilhouetteOptions strict = options;
      strict.allow_border = false;
      EXPECT_THROW(ImportSilhouette(e.path().string(), strict), InputError);
    }
    const Object& o = imported.object;  // MakeObject validated it
    EXPECT_EQ(o.size(), 200);
    EXPECT_TRUE(o.counter_clockwise);
    const Silhouette& s = imported.trace;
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
  options.allow_border = true;  // its ends touch the bottom edge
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
