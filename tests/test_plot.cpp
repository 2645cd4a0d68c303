// The plotting layer (plot.hpp): the axes' mapping, the palettes and the
// elements every plot shares.
#include "trigrasp/support/plot.hpp"

#include <gtest/gtest.h>

#include <string>

namespace trigrasp {
namespace {

TEST(PlotArea, MapsTheDataRangeOntoTheAreaWithYUp) {
  const PlotArea a{.left = 80, .top = 40, .width = 200, .height = 100, .x_min = -1, .x_max = 3};
  EXPECT_DOUBLE_EQ(a.X(-1), 80);
  EXPECT_DOUBLE_EQ(a.X(3), a.Right());
  EXPECT_DOUBLE_EQ(a.X(1), 180);
  EXPECT_DOUBLE_EQ(a.Y(0), a.Bottom());
  EXPECT_DOUBLE_EQ(a.Y(1), 40);
  EXPECT_DOUBLE_EQ(a.Y(0.25), 115);
}

TEST(PlotArea, ALogAxisIsEvenInDecades) {
  const PlotArea a{.left = 0,
                   .top = 0,
                   .width = 300,
                   .height = 200,
                   .x_min = 1,
                   .x_max = 4,
                   .y_min = -6,
                   .y_max = -2,
                   .x_log = true,
                   .y_log = true};
  EXPECT_NEAR(a.X(10), 0, 1e-12);
  EXPECT_NEAR(a.X(100) - a.X(10), a.X(1e4) - a.X(1e3), 1e-9);
  EXPECT_NEAR(a.X(1e4), 300, 1e-9);
  EXPECT_NEAR(a.Y(1e-6), 200, 1e-9);
  EXPECT_NEAR(a.Y(1e-2), 0, 1e-9);
  EXPECT_LT(a.Y(1e-3), a.Y(1e-4));  // longer times higher up
}

TEST(Palette, CyclesPastItsLastColour) {
  EXPECT_EQ(PaletteColor(Palette::kMethods, 0), "#1b9e77");
  EXPECT_EQ(PaletteColor(Palette::kMethods, 8), PaletteColor(Palette::kMethods, 0));
  EXPECT_EQ(PaletteColor(Palette::kSeries, 0), "#1f77b4");
  EXPECT_EQ(PaletteColor(Palette::kSeries, 10), PaletteColor(Palette::kSeries, 0));
  EXPECT_NE(PaletteColor(Palette::kSeries, 1), PaletteColor(Palette::kSeries, 0));
}

TEST(PlotElements, PageGridFrameAndLegendAreOneElementALine) {
  SvgWriter o;
  BeginPlotPage(o, 300, 200, true);
  const PlotArea a{.left = 50, .top = 20, .width = 200, .height = 150};
  DrawHorizontalGrid(o, a, a.Y(0.5), "0.5", "#dddddd");
  DrawPlotFrame(o, a);
  DrawLegendEntry(o, 260, 280, 30, "#1b9e77", "6 4", "a & b");
  DrawLegendEntry(o, 260, 280, 50, "#d95f02", "", "c");
  const std::string& svg = o.str();
  EXPECT_NE(svg.find("viewBox=\"0 0 300.00 200.00\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("<rect width=\"300.00\" height=\"200.00\" fill=\"white\"/>"), std::string::npos) << svg;
  EXPECT_NE(svg.find("<line x1=\"50.00\" y1=\"95.00\" x2=\"250.00\" y2=\"95.00\" stroke=\"#dddddd\"/>"),
            std::string::npos)
      << svg;
  EXPECT_NE(svg.find("<text x=\"42.00\" y=\"99.00\" text-anchor=\"end\">0.5</text>"), std::string::npos) << svg;
  EXPECT_NE(svg.find("stroke=\"#1b9e77\" stroke-width=\"2\" stroke-dasharray=\"6 4\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("stroke=\"#d95f02\" stroke-width=\"2\"/>"), std::string::npos) << svg;  // no dash
  EXPECT_NE(svg.find(">a &amp; b</text>"), std::string::npos) << svg;
  SvgWriter page;
  BeginPlotPage(page, 300, 200, false);
  EXPECT_EQ(page.str().find("viewBox"), std::string::npos);
  EXPECT_NE(page.str().find("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>"), std::string::npos);
}

}  // namespace
}  // namespace trigrasp
