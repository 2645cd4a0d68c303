#include "trigrasp/support/svg_writer.hpp"

#include "trigrasp/support/text.hpp"

namespace trigrasp {

double EstimateTextWidth(std::string_view text, double font_size, bool bold) {
  // DejaVu Sans advances (em), rounded up: narrow punctuation, digits,
  // lower and upper case; anything else as the widest lower case.
  double em = 0.0;
  for (const char c : text) {
    if (c == ' ' || c == '.' || c == ',' || c == ':' || c == ';' || c == '\'' || c == '|' || c == '!') {
      em += 0.34;
    } else if (c == '[' || c == ']' || c == '(' || c == ')' || c == 'i' || c == 'j' || c == 'l' || c == 'I' ||
               c == 'f' || c == 't' || c == 'r' || c == '-' || c == '/') {
      em += 0.42;
    } else if ((c >= '0' && c <= '9') || c == '=' || c == '+' || c == '_' || c == '^' || c == '*') {
      em += 0.84 * (c >= '0' && c <= '9' ? 0.76 : 1.0);
    } else if (c >= 'A' && c <= 'Z') {
      em += c == 'M' || c == 'W' ? 1.0 : 0.79;
    } else if (c == 'm' || c == 'w') {
      em += 0.98;
    } else {
      em += 0.64;
    }
  }
  return em * font_size * (bold ? 1.1 : 1.0);
}

TextBox EstimateTextBox(double x, double y, std::string_view text, double font_size, std::string_view anchor,
                        bool bold) {
  const double w = EstimateTextWidth(text, font_size, bold);
  const double left = anchor == "middle" ? x - w / 2 : anchor == "end" ? x - w : x;
  return TextBox{left, y - 0.8 * font_size, left + w, y + 0.25 * font_size};
}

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

void SvgWriter::Begin(double x0, double y0, double width, double height, std::string_view extra) {
  const std::string w = Num(width), h = Num(height);
  Open("svg",
       {{"xmlns", "http://www.w3.org/2000/svg"},
        {"width", w},
        {"height", h},
        {"viewBox", Num(x0) + " " + Num(y0) + " " + w + " " + h}},
       extra);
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
