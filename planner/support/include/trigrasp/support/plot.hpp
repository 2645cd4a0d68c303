#pragma once
/// @file plot.hpp
/// The one plotting layer, over SvgWriter: the page, a plot's area and the
/// mapping of its axes (linear or log10), the frame, grid lines with their
/// labels, legend entries and the palettes. The experiment's plots (held
/// rates against an axis, experiment/report) and the scaling study's log-log
/// plot (planner_report/scaling_study.hpp) are drawn with it; what each
/// draws inside the area (interval bars, polylines) is its own.

#include "trigrasp/support/svg_writer.hpp"

#include <cstddef>
#include <string>
#include <string_view>

namespace trigrasp {

/// The figures' categorical colours.
enum class Palette {
  kMethods,  ///< ColorBrewer Dark2 (8): one colour per method of an experiment.
  kSeries,   ///< Tableau 10 (10): the scaling study's (object, stage) series.
};

/// Colour @p k of @p palette ("#rrggbb"), cycling past its last.
const std::string& PaletteColor(Palette palette, std::size_t k);

/// Opens the root of a plot of @p width x @p height, sans-serif at 12, and
/// paints it white: with a viewBox and a background of the page's size, or
/// (@p view_box false) without a viewBox and a background of 100%.
void BeginPlotPage(SvgWriter& o, double width, double height, bool view_box);

/// A plot's data rectangle on the page (page units, y down) and the data
/// range it shows along each axis, y up. On a log axis the range is of
/// log10 of the data, and X and Y take log10 of their argument.
struct PlotArea {
  double left = 0.0;    ///< Page x of the area's left side.
  double top = 0.0;     ///< Page y of its top side.
  double width = 0.0;   ///< Page width.
  double height = 0.0;  ///< Page height.
  double x_min = 0.0;   ///< Data x at the left side.
  double x_max = 1.0;   ///< Data x at the right side.
  double y_min = 0.0;   ///< Data y at the bottom side.
  double y_max = 1.0;   ///< Data y at the top side.
  bool x_log = false;   ///< Whether x is drawn on a log10 scale.
  bool y_log = false;   ///< Whether y is drawn on a log10 scale.

  /// Page x of data @p x.
  double X(double x) const;
  /// Page y of data @p y.
  double Y(double y) const;
  /// Page x of the right side.
  double Right() const { return left + width; }
  /// Page y of the bottom side.
  double Bottom() const { return top + height; }
};

/// The area's frame: a black rectangle, no fill.
void DrawPlotFrame(SvgWriter& o, const PlotArea& area);

/// A horizontal grid line across @p area at page y @p y in @p stroke, and
/// @p label right-aligned 8 units left of the area, 4 below the line.
void DrawHorizontalGrid(SvgWriter& o, const PlotArea& area, double y, std::string_view label, std::string_view stroke);

/// One legend entry: a line of @p color, 2 wide, from @p x0 to @p x1 at
/// page y @p y (dashed by @p dash_array, a stroke-dasharray, unless
/// empty), and @p label 6 units right of it.
void DrawLegendEntry(SvgWriter& o, double x0, double x1, double y, std::string_view color, std::string_view dash_array,
                     std::string_view label);

}  // namespace trigrasp
