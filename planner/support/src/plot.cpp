#include "trigrasp/support/plot.hpp"

#include <cmath>
#include <vector>

namespace trigrasp {

const std::string& PaletteColor(Palette palette, std::size_t k) {
  static const std::vector<std::string> kDark2 = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                                  "#66a61e", "#e6ab02", "#a6761d", "#666666"};
  static const std::vector<std::string> kTableau10 = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                                      "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  const std::vector<std::string>& colors = palette == Palette::kMethods ? kDark2 : kTableau10;
  return colors[k % colors.size()];
}

void BeginPlotPage(SvgWriter& o, double width, double height, bool view_box) {
  o.Begin(width, height, view_box, "font-family=\"sans-serif\" font-size=\"12\"");
  if (view_box) {
    o.Element("rect", {{"width", o.Num(width)}, {"height", o.Num(height)}}, "fill=\"white\"");
  } else {
    o.Element("rect", {{"width", "100%"}, {"height", "100%"}}, "fill=\"white\"");
  }
}

double PlotArea::X(double x) const {
  const double v = x_log ? std::log10(x) : x;
  return left + (v - x_min) / (x_max - x_min) * width;
}

double PlotArea::Y(double y) const {
  const double v = y_log ? std::log10(y) : y;
  return top + (y_max - v) / (y_max - y_min) * height;
}

void DrawPlotFrame(SvgWriter& o, const PlotArea& area) {
  o.Rect(area.left, area.top, area.width, area.height, "fill=\"none\" stroke=\"black\"");
}

void DrawHorizontalGrid(SvgWriter& o, const PlotArea& area, double y, std::string_view label, std::string_view stroke) {
  o.Line(area.left, y, area.Right(), y, "stroke=\"" + std::string(stroke) + "\"");
  o.Text(area.left - 8, y + 4, label, "text-anchor=\"end\"");
}

void DrawLegendEntry(SvgWriter& o, double x0, double x1, double y, std::string_view color, std::string_view dash_array,
                     std::string_view label) {
  std::string style = "stroke=\"" + std::string(color) + "\" stroke-width=\"2\"";
  if (!dash_array.empty()) style += " stroke-dasharray=\"" + std::string(dash_array) + "\"";
  o.Line(x0, y, x1, y, style);
  o.Text(x1 + 6, y + 4, label);
}

}  // namespace trigrasp
