#include "report_parts.hpp"

#include "trigrasp/support/plot.hpp"
#include "trigrasp/support/svg_writer.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

// The report's SVG plots: held rates with their Wilson 95% intervals.
namespace trigrasp::experiment::report_parts {

namespace {

std::string F2(double v) { return SvgWriter::TwoDecimals(v); }

// One plot panel in the rectangle (left, top, pw, ph): grid, ticks, axes
// labels, the series with Wilson interval bars, dodged sideways so bars do
// not hide each other, and the legend to the right when @p legend. A
// horizontal dotted line marks @p reference when it is in [0, 1];
// @p tick_labels, when given, label the x ticks.
void DrawPanel(SvgWriter& o, double left, double top, double pw, double ph, const std::string& title,
               const std::string& xlabel, const std::vector<double>& xticks, const std::vector<PlotSeries>& series,
               bool legend, double reference = -1.0, const std::vector<std::string>& tick_labels = {},
               const std::string& ylabel = "held rate (Wilson 95% interval)", bool diagonal = false) {
  double xmin = xticks.empty() ? 0.0 : *std::min_element(xticks.begin(), xticks.end());
  double xmax = xticks.empty() ? 1.0 : *std::max_element(xticks.begin(), xticks.end());
  if (!(xmax > xmin)) {
    xmin -= 0.5 * (std::abs(xmin) > 0 ? std::abs(xmin) : 1.0);
    xmax += 0.5 * (std::abs(xmax) > 0 ? std::abs(xmax) : 1.0);
  }
  const double pad = 0.06 * (xmax - xmin);
  xmin -= pad;
  xmax += pad;
  const PlotArea area{.left = left, .top = top, .width = pw, .height = ph, .x_min = xmin, .x_max = xmax};
  auto X = [&](double x) { return area.X(x); };
  auto Y = [&](double y) { return area.Y(y); };
  o.Text(left + pw / 2, top - 26, title, "text-anchor=\"middle\" font-size=\"14\"");
  // Axes, grid and ticks.
  for (int k = 0; k <= 5; ++k) {
    const double y = k / 5.0;
    DrawHorizontalGrid(o, area, Y(y), Fixed(y, 1), "#dddddd");
  }
  if (reference >= 0.0 && reference <= 1.0) {
    o.Line(left, Y(reference), left + pw, Y(reference), "stroke=\"#888888\" stroke-dasharray=\"2 3\"");
  }
  for (size_t k = 0; k < xticks.size(); ++k) {
    const double x = xticks[k];
    o.Line(X(x), top + ph, X(x), top + ph + 5, "stroke=\"black\"");
    o.Text(X(x), top + ph + 20, k < tick_labels.size() ? tick_labels[k] : Significant(x, 6), "text-anchor=\"middle\"");
  }
  DrawPlotFrame(o, area);
  o.Text(left + pw / 2, top + ph + 45, xlabel, "text-anchor=\"middle\"");
  if (diagonal && xticks.size() > 1) {
    o.Line(X(xticks.front()), Y(0.0), X(xticks.back()), Y(1.0), "stroke=\"#888888\" stroke-dasharray=\"2 3\"");
  }
  o.Text(left - 52, top + ph / 2, ylabel,
         "text-anchor=\"middle\" transform=\"rotate(-90 " + F2(left - 52) + " " + F2(top + ph / 2) + ")\"");
  const double dodge = 6.0;
  int drawn = 0;
  for (size_t si = 0; si < series.size(); ++si) {
    const PlotSeries& s = series[si];
    o.Open("g", {{"id", EscapeXml("series-" + s.name)}, {"stroke", s.color}, {"fill", s.color}});
    if (s.band && !s.points.empty()) {
      const PlotPoint& p = s.points.front();
      o.Rect(left, Y(p.hi), pw, Y(p.lo) - Y(p.hi), "fill-opacity=\"0.15\" stroke=\"none\"");
      o.Line(left, Y(p.rate), left + pw, Y(p.rate), "stroke-width=\"2\" stroke-dasharray=\"6 4\"");
    } else {
      // A curve without markers is drawn where it is, not dodged.
      const double off =
          s.markers ? (static_cast<double>(drawn) - 0.5 * static_cast<double>(series.size() - 1)) * dodge : 0.0;
      ++drawn;
      std::string path;
      for (size_t k = 0; k < s.points.size(); ++k) {
        const PlotPoint& p = s.points[k];
        path += (k ? " L " : "M ") + F2(X(p.x) + off) + " " + F2(Y(p.rate));
      }
      if (s.points.size() > 1) o.Element("path", {{"d", path}}, "fill=\"none\" stroke-width=\"2\"");
      for (const PlotPoint& p : s.points) {
        if (!s.markers) break;
        const double x = X(p.x) + off;
        o.Line(x, Y(p.lo), x, Y(p.hi), "stroke-width=\"1.5\"");
        o.Line(x - 4, Y(p.lo), x + 4, Y(p.lo));
        o.Line(x - 4, Y(p.hi), x + 4, Y(p.hi));
        o.Circle(x, Y(p.rate), "r=\"3.5\"");
      }
    }
    o.Close("g");
    if (!legend) continue;
    const double ly = top + 10 + 22.0 * static_cast<double>(si);
    DrawLegendEntry(o, left + pw + 15, left + pw + 40, ly, s.color, s.band ? "6 4" : "", s.name);
  }
}

}  // namespace

std::string MethodColor(const std::vector<std::string>& methods, const std::string& m) {
  const size_t k = static_cast<size_t>(std::find(methods.begin(), methods.end(), m) - methods.begin());
  return PaletteColor(Palette::kMethods, k);
}

std::string LinePlotSvg(const std::string& title, const std::string& xlabel, const std::vector<double>& xticks,
                        const std::vector<PlotSeries>& series) {
  const double W = 720, H = 440, left = 70, right = 200, top = 50, bottom = 60;
  SvgWriter o;
  BeginPlotPage(o, W, H, true);
  DrawPanel(o, left, top, W - left - right, H - top - bottom, title, xlabel, xticks, series, true);
  o.Close("svg");
  return o.str();
}

std::string PanelPlotSvg(const std::string& title, const std::string& xlabel, const std::vector<double>& xticks,
                         const std::vector<Panel>& panels, int columns, double reference,
                         const std::vector<std::string>& tick_labels, const std::string& ylabel, bool diagonal) {
  const double pw = 300, ph = 240, left = 80, gap_x = 90, gap_y = 110, top = 90, legend = 200;
  const int rows = static_cast<int>((panels.size() + static_cast<size_t>(columns) - 1) / static_cast<size_t>(columns));
  const double W = left + columns * pw + (columns - 1) * gap_x + legend;
  const double H = top + rows * ph + (rows - 1) * gap_y + 70;
  SvgWriter o;
  BeginPlotPage(o, W, H, true);
  o.Text(W / 2, 26, title, "text-anchor=\"middle\" font-size=\"15\"");
  for (size_t k = 0; k < panels.size(); ++k) {
    const int r = static_cast<int>(k) / columns, c = static_cast<int>(k) % columns;
    const double x0 = left + c * (pw + gap_x), y0 = top + r * (ph + gap_y);
    DrawPanel(o, x0, y0, pw, ph, panels[k].title, xlabel, xticks, panels[k].series,
              k + 1 == static_cast<size_t>(std::min<int>(columns, static_cast<int>(panels.size()))), reference,
              tick_labels, ylabel, diagonal);
  }
  o.Close("svg");
  return o.str();
}

}  // namespace trigrasp::experiment::report_parts
