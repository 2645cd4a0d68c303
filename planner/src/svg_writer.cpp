#include "trigrasp/planner/svg_writer.hpp"

#include "trigrasp/planner/text.hpp"

namespace trigrasp {

std::string SvgWriter::TwoDecimals(double v) { return FixedNonNegativeZero(v, 2); }

std::string SvgWriter::Points(const std::vector<Eigen::Vector2d>& points) const {
  std::string s;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i) s += ' ';
    s += Num(points[i].x()) + "," + Num(points[i].y());
  }
  return s;
}

void SvgWriter::Start(std::string_view tag, SvgAttributes attributes, std::string_view extra) {
  out_ += '<';
  out_ += tag;
  for (const auto& [name, value] : attributes) {
    out_ += ' ';
    out_ += name;
    out_ += "=\"";
    out_ += value;
    out_ += '"';
  }
  if (!extra.empty()) {
    out_ += ' ';
    out_ += extra;
  }
}

void SvgWriter::Begin(double width, double height, bool view_box, std::string_view extra) {
  const std::string w = Num(width), h = Num(height);
  if (view_box) {
    Open("svg",
         {{"xmlns", "http://www.w3.org/2000/svg"}, {"width", w}, {"height", h}, {"viewBox", "0 0 " + w + " " + h}},
         extra);
  } else {
    Open("svg", {{"xmlns", "http://www.w3.org/2000/svg"}, {"width", w}, {"height", h}}, extra);
  }
}

void SvgWriter::Element(std::string_view tag, SvgAttributes attributes, std::string_view extra) {
  Start(tag, attributes, extra);
  out_ += "/>\n";
}

void SvgWriter::Open(std::string_view tag, SvgAttributes attributes, std::string_view extra) {
  Start(tag, attributes, extra);
  out_ += ">\n";
}

void SvgWriter::Close(std::string_view tag) {
  out_ += "</";
  out_ += tag;
  out_ += ">\n";
}

void SvgWriter::Line(double x1, double y1, double x2, double y2, std::string_view extra) {
  Element("line", {{"x1", Num(x1)}, {"y1", Num(y1)}, {"x2", Num(x2)}, {"y2", Num(y2)}}, extra);
}

void SvgWriter::Rect(double x, double y, double width, double height, std::string_view extra) {
  Element("rect", {{"x", Num(x)}, {"y", Num(y)}, {"width", Num(width)}, {"height", Num(height)}}, extra);
}

void SvgWriter::Circle(double cx, double cy, std::string_view extra) {
  Element("circle", {{"cx", Num(cx)}, {"cy", Num(cy)}}, extra);
}

void SvgWriter::Text(double x, double y, std::string_view text, std::string_view extra) {
  Text(Num(x), Num(y), text, extra);
}

void SvgWriter::Text(std::string_view x, std::string_view y, std::string_view text, std::string_view extra) {
  Start("text", {{"x", std::string(x)}, {"y", std::string(y)}}, extra);
  out_ += '>';
  out_ += EscapeXml(text);
  out_ += "</text>\n";
}

}  // namespace trigrasp
