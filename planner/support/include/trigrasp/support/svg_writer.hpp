#pragma once
/// @file svg_writer.hpp
/// The one SVG writer: the planner's figures (plan_figures.hpp), the experiment plots
/// and the scaling plot are all written through it, one element a line, so
/// an element has one spelling and a number one format per document. SVG is
/// text and no library writes these few elements better; attribute values
/// are written as given (numbers through Num, text through EscapeXml).

#include <Eigen/Core>

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace trigrasp {

/// The box a line of text takes on the page, in the units of the document.
struct TextBox {
  double x0 = 0.0;  ///< Left.
  double y0 = 0.0;  ///< Top (y grows downward, as in SVG).
  double x1 = 0.0;  ///< Right.
  double y1 = 0.0;  ///< Bottom.

  /// Whether the two boxes share more than a boundary.
  bool Overlaps(const TextBox& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  /// Whether this box lies inside [x0, x1] x [y0, y1] of @p frame.
  bool Inside(const TextBox& frame) const {
    return x0 >= frame.x0 && y0 >= frame.y0 && x1 <= frame.x1 && y1 <= frame.y1;
  }
};

/// How the figures' font (DejaVu Sans, the first of their font-family) lays
/// out @p text at @p font_size: the advance of each character from the
/// font's metrics, rounded up (bold a tenth wider), so that a box from it
/// holds the text as a renderer draws it.
double EstimateTextWidth(std::string_view text, double font_size, bool bold = false);

/// The box of <text x y> with @p anchor "start", "middle" or "end": from
/// the baseline, 0.8 of the font size above to 0.25 below.
TextBox EstimateTextBox(double x, double y, std::string_view text, double font_size, std::string_view anchor,
                        bool bold = false);

/// Attributes of one element, in the order written: name and value text.
using SvgAttributes = std::initializer_list<std::pair<std::string_view, std::string>>;

class SvgWriter {
 public:
  /// How numbers are written: @p number (default: two decimals, never "-0.00",
  /// so the bytes do not depend on rounding noise around 0).
  explicit SvgWriter(std::string (*number)(double) = &TwoDecimals) : number_(number) {}

  /// Two decimals, never "-0.00": the default number format.
  static std::string TwoDecimals(double v);

  /// @p v as this writer writes numbers.
  std::string Num(double v) const { return number_(v); }
  /// "x,y x,y ...": a points attribute.
  std::string Points(const std::vector<Eigen::Vector2d>& points) const;

  /// The root: <svg xmlns="http://www.w3.org/2000/svg" width height
  /// [viewBox="0 0 width height"] extra>, closed by Close("svg").
  void Begin(double width, double height, bool view_box, std::string_view extra);
  /// The root of a drawing whose top-left corner is (@p x0, @p y0):
  /// viewBox="x0 y0 width height", width and height the same.
  void Begin(double x0, double y0, double width, double height, std::string_view extra);
  /// <tag a="v" ... extra/> (extra: more attributes as text, may be empty).
  void Element(std::string_view tag, SvgAttributes attributes, std::string_view extra = {});
  /// <tag a="v" ... extra>, to be closed by Close(tag).
  void Open(std::string_view tag, SvgAttributes attributes, std::string_view extra = {});
  /// </tag>
  void Close(std::string_view tag);
  /// <line x1 y1 x2 y2 extra/>
  void Line(double x1, double y1, double x2, double y2, std::string_view extra = {});
  /// <rect x y width height extra/>
  void Rect(double x, double y, double width, double height, std::string_view extra = {});
  /// <circle cx cy extra/> (extra holds r and the paint).
  void Circle(double cx, double cy, std::string_view extra);
  /// <text x y extra>text</text>, the text escaped.
  void Text(double x, double y, std::string_view text, std::string_view extra = {});
  /// The same with coordinates already written (a literal "24", say).
  void Text(std::string_view x, std::string_view y, std::string_view text, std::string_view extra = {});
  /// Text written as given: an XML declaration, a comment.
  void Raw(std::string_view text) { out_ += text; }

  /// The document so far.
  const std::string& str() const { return out_; }

 private:
  void Start(std::string_view tag, SvgAttributes attributes, std::string_view extra);

  std::string (*number_)(double);
  std::string out_;
};

}  // namespace trigrasp
