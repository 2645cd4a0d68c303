#include "trigrasp/planner_report/plan_figures.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/planar.hpp"
#include "trigrasp/support/svg_writer.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <utility>

namespace trigrasp {
namespace {

// Numbers with two decimals, never "-0.00" (SvgWriter's default).
std::string F(double v) { return SvgWriter::TwoDecimals(v); }

// A white outline behind a label's glyphs, so it reads on any background.
constexpr const char* kHalo = "stroke=\"#ffffff\" stroke-width=\"3\" stroke-opacity=\"0.85\" paint-order=\"stroke\"";

constexpr const char* kFont = "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\"";

void Open(SvgWriter& out, double width, double height) {
  out.Raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  out.Begin(width, height, true, kFont);
  out.Element("rect", {{"x", "0"}, {"y", "0"}, {"width", F(width)}, {"height", F(height)}}, "fill=\"#ffffff\"");
}

// A drawing whose canvas is @p frame (a viewBox from its top-left corner).
void Open(SvgWriter& out, const TextBox& frame) {
  out.Raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  out.Begin(frame.x0, frame.y0, frame.x1 - frame.x0, frame.y1 - frame.y0, kFont);
  out.Rect(frame.x0, frame.y0, frame.x1 - frame.x0, frame.y1 - frame.y0, "fill=\"#ffffff\"");
}

// The labels laid out so far: a new one goes where it overlaps none.
class LabelLayout {
 public:
  void Take(const TextBox& box) { taken_.push_back(box); }
  bool Free(const TextBox& box) const {
    return std::none_of(taken_.begin(), taken_.end(), [&](const TextBox& t) { return t.Overlaps(box); });
  }
  /// The first of @p candidates that is free (taken), else none.
  template <class Candidate>
  std::optional<Candidate> First(const std::vector<Candidate>& candidates) {
    for (const Candidate& c : candidates) {
      if (Free(c.box)) {
        Take(c.box);
        return c;
      }
    }
    return std::nullopt;
  }
  const std::vector<TextBox>& taken() const { return taken_; }

 private:
  std::vector<TextBox> taken_;
};

// A label at a place: its text anchor point and the box it takes.
struct LabelSpot {
  double x = 0.0;
  double y = 0.0;
  const char* anchor = "start";
  TextBox box;
};

// The smallest box holding @p a and @p b.
TextBox Union(const TextBox& a, const TextBox& b) {
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

void Text(SvgWriter& out, double x, double y, const std::string& text, const std::string& extra = "") {
  out.Text(x, y, text, extra);
}

// 1-based tick values: 1 and the multiples of a round step, about ten of them.
std::vector<int> Ticks(int n, int target) {
  static const int kSteps[] = {1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000, 10000};
  int step = kSteps[0];
  for (int s : kSteps) {
    step = s;
    if (n / s <= target) break;
  }
  std::vector<int> ticks{1};
  for (int v = step; v <= n; v += step)
    if (v != 1) ticks.push_back(v);
  return ticks;
}

// The (i, j) square of a matrix figure: pair (i, j) occupies
// [x0 + i s, x0 + (i+1) s] x [y0 + size - (j+1) s, y0 + size - j s], so j runs upwards.
struct MatrixFrame {
  double x0 = 0.0;
  double y0 = 0.0;
  double size = 0.0;
  int n = 1;
  double s() const { return size / n; }
  double X(double i) const { return x0 + i * s(); }
  double Y(double j) const { return y0 + size - j * s(); }
};

template <typename ColorOf>
void DrawMatrix(SvgWriter& out, const MatrixFrame& f, const std::vector<int>& values, ColorOf color_of) {
  out.Open("g", {}, "shape-rendering=\"crispEdges\" stroke=\"none\"");
  for (const MatrixSpan& span : RunLengthRows(values, f.n)) {
    out.Rect(f.X(span.row), f.Y(span.col + span.length), f.s(), span.length * f.s(),
             "fill=\"" + std::string(color_of(span.value)) + "\"");
  }
  out.Close("g");
  out.Rect(f.x0, f.y0, f.size, f.size, "fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"");
  for (int t : Ticks(f.n, 10)) {
    const double x = f.X(t - 0.5), y = f.Y(t - 0.5);
    out.Line(x, f.y0 + f.size, x, f.y0 + f.size + 4, "stroke=\"#000000\"");
    Text(out, x, f.y0 + f.size + 16, std::to_string(t), "text-anchor=\"middle\" font-size=\"10\"");
    out.Line(f.x0 - 4, y, f.x0, y, "stroke=\"#000000\"");
    Text(out, f.x0 - 6, y + 3.5, std::to_string(t), "text-anchor=\"end\" font-size=\"10\"");
  }
  Text(out, f.x0 + f.size / 2, f.y0 + f.size + 32, "i", "text-anchor=\"middle\" font-style=\"italic\"");
  Text(out, f.x0 - 34, f.y0 + f.size / 2, "j", "text-anchor=\"middle\" font-style=\"italic\"");
}

// The linear pieces [begin, end) of a cyclic run of samples.
std::vector<std::pair<int, int>> Pieces(const CyclicInterval& run, int n) {
  if (run.count <= 0) return {};
  const int end = run.first + run.count;
  if (end <= n) return {{run.first, end}};
  return {{run.first, n}, {0, end - n}};
}

void OutlineRect(SvgWriter& out, const MatrixFrame& f, const CyclicInterval& i, const CyclicInterval& j,
                 const std::string& color, bool dashed) {
  for (auto [i0, i1] : Pieces(i, f.n)) {
    for (auto [j0, j1] : Pieces(j, f.n)) {
      out.Rect(f.X(i0), f.Y(j1), (i1 - i0) * f.s(), (j1 - j0) * f.s(),
               "fill=\"none\" stroke=\"" + color + "\" stroke-width=\"" + (dashed ? "1.5" : "2.5") + "\"" +
                   (dashed ? " stroke-dasharray=\"4 3\"" : ""));
    }
  }
}

// How far a friction cone drawn from sample k (inward normal angle th,
// half-angle phi) may reach inside the outline: 0.9 of the nearest boundary
// crossing of nine rays across it (the edges at sample k left out), at most
// @p cap.
double ConeLengthInside(const Object& object, int k, double th, double phi, double cap) {
  const int n = object.size();
  const Eigen::Vector2d p = object.points[static_cast<size_t>(k)];
  double nearest = cap / 0.9;
  for (int ray = 0; ray <= 8; ++ray) {
    const Eigen::Vector2d d = Direction(th - phi + 2 * phi * ray / 8.0);
    for (int u = 0; u < n; ++u) {
      const int w = (u + 1) % n;
      if (u == k || w == k) continue;
      const Eigen::Vector2d a = object.points[static_cast<size_t>(u)], e = object.points[static_cast<size_t>(w)] - a;
      const double den = Cross(d, e);
      if (std::abs(den) < 1e-300) continue;
      const double t = Cross(a - p, e) / den, s = Cross(a - p, d) / den;  // p + t d = a + s e
      if (t > 0 && s >= 0 && s <= 1) nearest = std::min(nearest, t);
    }
  }
  return std::min(cap, 0.9 * nearest);
}

const char* PrimitiveName(Primitive c) { return c == Primitive::kRight ? "r" : "l"; }

}  // namespace

std::vector<MatrixSpan> RunLengthRows(const std::vector<int>& values, int n) {
  if (n < 1 || values.size() != static_cast<size_t>(n) * static_cast<size_t>(n)) {
    throw InputError("RunLengthRows: need an n x n matrix with n >= 1, got " + std::to_string(values.size()) +
                     " values for n = " + std::to_string(n));
  }
  std::vector<MatrixSpan> spans;
  for (int r = 0; r < n; ++r) {
    const int* row = values.data() + static_cast<size_t>(r) * n;
    int c = 0;
    while (c < n) {
      int e = c + 1;
      while (e < n && row[e] == row[c]) ++e;
      spans.push_back({r, c, e - c, row[c]});
      c = e;
    }
  }
  return spans;
}

std::string TpnGrey(int c) {
  if (c < 0 || c > 4) throw InputError("TpnGrey: C must be in 0..4, got " + std::to_string(c));
  static const char* const kGrey[] = {"#000000", "#404040", "#808080", "#bfbfbf", "#ffffff"};
  return kGrey[c];
}

std::string RegionColor(int region) {
  static const char* const kColors[] = {"#d62728", "#1f77b4", "#2ca02c"};
  return kColors[Wrap(region, 3)];
}

std::string GraspColor(int rank) {
  static const char* const kColors[] = {"#e6194b", "#1e90ff", "#3cb44b", "#f58231", "#911eb4", "#f032e6", "#bcbd22"};
  return kColors[Wrap(rank, 7)];
}

std::string RenderPpnSvg(const std::array<std::vector<PairClass>, 4>& classes,
                         const std::array<std::array<Primitive, 2>, 4>& primitives, int n, const std::string& title) {
  const double panel = 260.0, left = 56.0, top = 56.0, gap_x = 80.0, gap_y = 84.0;
  const double width = left + 2 * panel + gap_x + 24.0;
  const double height = top + 2 * panel + gap_y + 86.0;  // the legend below the lower panels' axis label
  SvgWriter out;
  Open(out, width, height);
  Text(out, width / 2, 22, title, "text-anchor=\"middle\" font-size=\"14\"");
  static const char* const kLetters[] = {"(a)", "(b)", "(c)", "(d)"};
  for (int m = 0; m < 4; ++m) {
    const auto& cls = classes[static_cast<size_t>(m)];
    if (cls.size() != static_cast<size_t>(n) * static_cast<size_t>(n)) {
      throw InputError("RenderPpnSvg: partition " + std::to_string(m + 1) + " has " + std::to_string(cls.size()) +
                       " entries, expected n * n for n = " + std::to_string(n));
    }
    std::vector<int> values(cls.size());
    for (size_t x = 0; x < cls.size(); ++x) values[x] = static_cast<int>(cls[x]);
    const int column = m % 2, row = m / 2;  // the four panels in two rows of two
    MatrixFrame f{left + column * (panel + gap_x), top + row * (panel + gap_y), panel, n};
    const auto& pr = primitives[static_cast<size_t>(m)];
    Text(out, f.x0 + panel / 2, f.y0 - 10,
         std::string(kLetters[m]) + " P_pn" + std::to_string(m + 1) + ": f_i^" + PrimitiveName(pr[0]) + ", f_j^" +
             PrimitiveName(pr[1]),
         "text-anchor=\"middle\"");
    DrawMatrix(out, f, values, [](int v) {
      switch (static_cast<PairClass>(v)) {
        case PairClass::kOdd: return "#ffffff";
        case PairClass::kEven: return "#000000";
        default: return "#8c8c8c";
      }
    });
  }
  const double ly = height - 26;
  const std::pair<const char*, const char*> legend[] = {
      {"#ffffff", "odd"}, {"#000000", "even"}, {"#8c8c8c", "uncertain"}};
  double lx = left;
  for (const auto& [color, name] : legend) {
    out.Element("rect", {{"x", F(lx)}, {"y", F(ly - 10)}, {"width", "12"}, {"height", "12"}},
                "fill=\"" + std::string(color) + "\" stroke=\"#000000\"");
    Text(out, lx + 18, ly, name);
    lx += 110;
  }
  out.Close("svg");
  return out.str();
}

std::string RenderTpnSvg(const std::vector<std::uint8_t>& dense_c, const Partition& partition,
                         const std::vector<IndependentRegions>& grasps, const std::string& title) {
  const int n = partition.n;
  if (n < 1 || dense_c.size() != static_cast<size_t>(n) * static_cast<size_t>(n)) {
    throw InputError("RenderTpnSvg: C matrix has " + std::to_string(dense_c.size()) +
                     " entries, expected n * n for n = " + std::to_string(n));
  }
  const MatrixFrame f{56.0, 44.0, 480.0, n};
  const double width = f.x0 + f.size + 240.0, height = f.y0 + f.size + 56.0;
  SvgWriter out;
  Open(out, width, height);
  Text(out, f.x0 + f.size / 2, 24, title, "text-anchor=\"middle\" font-size=\"14\"");
  std::vector<int> values(dense_c.begin(), dense_c.end());
  DrawMatrix(out, f, values, [](int v) { return TpnGrey(v); });
  const double lx = f.x0 + f.size + 24;
  Text(out, lx, f.y0 + 10, "index C");
  for (int c = 0; c <= 4; ++c) {
    const double y = f.y0 + 24 + 20 * c;
    out.Element("rect", {{"x", F(lx)}, {"y", F(y)}, {"width", "14"}, {"height", "14"}},
                "fill=\"" + TpnGrey(c) + "\" stroke=\"#000000\"");
    Text(out, lx + 22, y + 11, "C = " + std::to_string(c));
  }
  LabelLayout matrix_labels;
  for (size_t r = 0; r < grasps.size(); ++r) {
    const IndependentRegions& g = grasps[r];
    // cell_index -1: a grasp of a planner that uses no cells (optimal).
    if (g.cell_index < -1 || g.cell_index >= static_cast<int>(partition.cells.size())) {
      throw InputError("RenderTpnSvg: grasp " + std::to_string(r + 1) + " has cell index " +
                       std::to_string(g.cell_index) + " outside the partition's " +
                       std::to_string(partition.cells.size()) + " cells");
    }
    const Cell* cell = g.cell_index >= 0 ? &partition.cells[static_cast<size_t>(g.cell_index)] : nullptr;
    const std::string color = GraspColor(static_cast<int>(r));
    if (cell) OutlineRect(out, f, cell->i, cell->j, color, false);
    OutlineRect(out, f, g.I, g.J, color, true);
    const std::string label = "Grasp " + std::to_string(r + 1);
    // Inside the matrix, by the first piece of the cell (or of I x J): its
    // top-left corner inside, then its other corners, above and below it,
    // then further down the matrix; the first spot no other label takes.
    const auto ip = Pieces(cell ? cell->i : g.I, n).front();
    const auto jp = Pieces(cell ? cell->j : g.J, n).back();
    const double left = f.X(ip.first), right = f.X(ip.second), top = f.Y(jp.second), bottom = f.Y(jp.first);
    const double w = EstimateTextWidth(label, 11, true);
    std::vector<LabelSpot> spots;
    const auto spot = [&](double x, double y) {
      x = std::clamp(x, f.x0 + 2, f.x0 + f.size - w - 2);
      y = std::clamp(y, f.y0 + 11, f.y0 + f.size - 4);
      spots.push_back({x, y, "start", EstimateTextBox(x, y, label, 11, "start", true)});
    };
    spot(left + 3, top + 12);
    spot(right - w - 3, top + 12);
    spot(left + 3, bottom - 4);
    spot(right - w - 3, bottom - 4);
    spot(left + 3, top - 4);
    spot(left + 3, bottom + 12);
    for (double y = f.y0 + 12; y < f.y0 + f.size; y += 14) spot(left + 3, y);
    const LabelSpot at = matrix_labels.First(spots).value_or(spots.front());
    Text(out, at.x, at.y, label, "fill=\"" + color + "\" font-size=\"11\" font-weight=\"bold\" " + kHalo);
    const double y = f.y0 + 150 + 52 * static_cast<double>(r);
    out.Line(lx, y - 4, lx + 20, y - 4, "stroke=\"" + color + "\" stroke-width=\"2.5\"");
    if (cell) {
      Text(out, lx + 26, y, label + ": cell C = " + std::to_string(cell->c));
      Text(out, lx + 26, y + 14, "i " + FormatInterval(cell->i, n) + " x j " + FormatInterval(cell->j, n),
           "font-size=\"10\"");
    } else {
      Text(out, lx + 26, y, label + ": no cell");
    }
    Text(out, lx + 26, y + 28, "dashed: I " + FormatInterval(g.I, n) + " x J " + FormatInterval(g.J, n),
         "font-size=\"10\"");
  }
  out.Close("svg");
  return out.str();
}

namespace {

constexpr const char* kRegionNames[] = {"I", "J", "K"};

// The regions figure's drawing surface: the object's larger side spans
// 480 px, y upwards as in the paper, and the box of everything drawn so far
// (the canvas is fitted to it once laid out).
struct RegionsCanvas {
  Eigen::Vector2d lo, hi;
  double scale = 1.0, extent = 1.0;
  TextBox drawn;
  explicit RegionsCanvas(const Object& object) : lo(object.points[0]), hi(object.points[0]) {
    for (const auto& p : object.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    scale = 480.0 / std::max(extent, 1e-300);
    drawn = TextBox{0.0, 0.0, scale * (hi.x() - lo.x()), scale * (hi.y() - lo.y())};
  }
  double sx(const Eigen::Vector2d& p) const { return scale * (p.x() - lo.x()); }
  double sy(const Eigen::Vector2d& p) const { return scale * (hi.y() - p.y()); }
  Eigen::Vector2d screen(const Eigen::Vector2d& p) const { return Eigen::Vector2d(sx(p), sy(p)); }
  void grow(const Eigen::Vector2d& q, double r) {
    drawn = Union(drawn, TextBox{q.x() - r, q.y() - r, q.x() + r, q.y() + r});
  }
};

// The certified arc of region @p r: where the finger may land, a solid line
// just outside the boundary beside the sample run.
void DrawCertifiedArc(SvgWriter& body, RegionsCanvas& c, const Object& object, const PositionArc& arc, int r) {
  const int n = object.size();
  const double offset = 7.0 / c.scale;  // object units for 7 px
  auto at = [&](double pos) {           // the point at pos, moved outward
    pos = WrapPosition(pos, n);
    const int u = std::min(static_cast<int>(pos) - 1, n - 1);
    const double t = pos - (u + 1);
    const int w = (u + 1) % n;
    const Eigen::Vector2d p =
        (1 - t) * object.points[static_cast<size_t>(u)] + t * object.points[static_cast<size_t>(w)];
    const Eigen::Vector2d in = ((1 - t) * object.normal(u) + t * object.normal(w)).normalized();
    return Eigen::Vector2d(p - offset * in);
  };
  std::vector<Eigen::Vector2d> line{c.screen(at(arc.begin))};
  for (double v = std::floor(arc.begin) + 1; v < arc.begin + arc.length; v += 1.0) line.push_back(c.screen(at(v)));
  line.push_back(c.screen(at(arc.begin + arc.length)));
  for (const auto& q : line) c.grow(q, 1.5);
  body.Element("polyline", {{"id", std::string("arc-") + kRegionNames[r]}},
               "fill=\"none\" stroke-width=\"3\" stroke-linecap=\"butt\" points=\"" + body.Points(line) + "\"");
}

// Region @p r: its sample run, its samples and (when certified) its arc.
void DrawRegion(SvgWriter& body, RegionsCanvas& c, const Object& object, const IndependentRegions& grasp,
                const CyclicInterval& run, int r) {
  const int n = object.size();
  const std::string color = RegionColor(r);
  body.Open("g", {{"id", std::string("region-") + kRegionNames[r]}, {"fill", color}, {"stroke", color}});
  if (run.count > 1) {
    std::vector<Eigen::Vector2d> samples;
    samples.reserve(static_cast<size_t>(run.count));
    for (int o = 0; o < run.count; ++o) samples.push_back(c.screen(object.points[static_cast<size_t>(run.at(o, n))]));
    body.Element("polyline", {},
                 "fill=\"none\" stroke-width=\"5\" stroke-opacity=\"0.55\" stroke-linecap=\"round\" points=\"" +
                     body.Points(samples) + "\"");
  }
  for (int o = 0; o < run.count; ++o) {
    const auto& p = object.points[static_cast<size_t>(run.at(o, n))];
    body.Circle(c.sx(p), c.sy(p), "r=\"3.5\" stroke=\"none\"");
    c.grow(c.screen(p), 3.5);
  }
  if (grasp.arcs_certified) DrawCertifiedArc(body, c, object, grasp.arcs[static_cast<size_t>(r)], r);
  body.Close("g");
}

// All samples, and every few a 1-based index just outside the boundary
// (one that would overlap an index already placed is left out).
void DrawSampleIndices(SvgWriter& body, RegionsCanvas& c, const Object& object, LabelLayout& labels) {
  body.Open("g", {{"fill", "#000000"}});
  for (const auto& p : object.points) body.Circle(c.sx(p), c.sy(p), "r=\"1.6\"");
  body.Close("g");
  body.Open("g", {{"font-size", "9"}, {"fill", "#555555"}, {"text-anchor", "middle"}});
  for (int t : Ticks(object.size(), 16)) {
    const auto& p = object.points[static_cast<size_t>(t - 1)];
    const Eigen::Vector2d nn = object.normal(t - 1);
    // Outward in screen space: -normal, with y flipped.
    std::vector<LabelSpot> spots;
    for (double d : {11.0, 17.0}) {
      const double x = c.sx(p) - d * nn.x(), y = c.sy(p) + d * nn.y() + 3;
      spots.push_back({x, y, "middle", EstimateTextBox(x, y, std::to_string(t), 9, "middle")});
    }
    if (const auto at = labels.First(spots)) {
      Text(body, at->x, at->y, std::to_string(t));
      c.drawn = Union(c.drawn, at->box);
    }
  }
  body.Close("g");
}

// The friction cone at the middle sample of region @p r, ending inside the
// outline, and the region's label outside the boundary, anchored on the side
// facing away from it, as near as the labels and indices already placed allow.
void DrawConeAndLabel(SvgWriter& body, RegionsCanvas& c, const Object& object, double phi, const CyclicInterval& run,
                      int r, LabelLayout& labels) {
  const int n = object.size();
  const int k = run.middle(n);
  const Eigen::Vector2d p = object.points[static_cast<size_t>(k)];
  const double th = object.theta[static_cast<size_t>(k)];
  // Short of the first boundary point any of the cone's rays meets.
  const double cone_length = ConeLengthInside(object, k, th, phi, 0.22 * c.extent);
  const Eigen::Vector2d a = p + cone_length * Direction(th - phi), b = p + cone_length * Direction(th + phi);
  const Eigen::Vector2d m = p + cone_length * std::cos(phi) * Direction(th);
  const std::string color = RegionColor(r);
  body.Element("polygon", {{"id", std::string("cone-") + kRegionNames[r]},
                           {"fill", color},
                           {"fill-opacity", "0.22"},
                           {"stroke", color},
                           {"stroke-width", "1.2"},
                           {"points", body.Points({c.screen(p), c.screen(a), c.screen(b)})}});
  body.Line(c.sx(p), c.sy(p), c.sx(m), c.sy(m), "stroke=\"" + color + "\" stroke-dasharray=\"3 3\"");
  const Eigen::Vector2d nn = object.normal(k);
  const char* anchor = -nn.x() > 0.35 ? "start" : (-nn.x() < -0.35 ? "end" : "middle");
  const std::string label = std::string(kRegionNames[r]) + " = " + FormatInterval(run, n);
  std::vector<LabelSpot> spots;
  for (double d = 26.0; d <= 200.0; d += 12.0) {
    const double x = c.sx(p) - d * nn.x(), y = c.sy(p) + d * nn.y() + 4;
    spots.push_back({x, y, anchor, EstimateTextBox(x, y, label, 12, anchor, true)});
  }
  const LabelSpot at = labels.First(spots).value_or(spots.front());
  Text(body, at.x, at.y, label,
       std::string("text-anchor=\"") + at.anchor + "\" font-weight=\"bold\" fill=\"" + color + "\" " + kHalo);
  c.drawn = Union(c.drawn, at.box);
}

// The figure: the header (the title, the regions, the certified arcs) above
// @p body, the canvas fitted to what was drawn and to the header's width.
std::string RegionsFigure(const Object& object, const IndependentRegions& grasp, const std::string& title,
                          const TextBox& drawn, const SvgWriter& body) {
  const int n = object.size();
  std::ostringstream legend;
  legend << "I = " << FormatInterval(grasp.I, n) << "  J = " << FormatInterval(grasp.J, n)
         << "  K = " << FormatInterval(grasp.K, n) << "  shortest " << grasp.min_region << "  "
         << (grasp.verified ? "verified (" + std::to_string(grasp.checked_triples) + " triples)" : "not verified");
  std::ostringstream arcs;
  if (grasp.arcs_certified) {
    arcs << "certified arcs (solid):";
    for (int r = 0; r < 3; ++r) {
      const PositionArc& a = grasp.arcs[static_cast<size_t>(r)];
      arcs << "  " << kRegionNames[r] << " = [" << F(a.begin) << ", " << F(a.end(n)) << "]";
    }
  } else {
    arcs << "no certified arcs";
  }
  const double margin = 16.0, header = 70.0;
  const double header_width =
      std::max({EstimateTextWidth(title, 14), EstimateTextWidth(legend.str(), 12), EstimateTextWidth(arcs.str(), 11)}) +
      2 * margin;
  TextBox frame{drawn.x0 - margin, drawn.y0 - margin - header, drawn.x1 + margin, drawn.y1 + margin};
  if (const double extra = header_width - (frame.x1 - frame.x0); extra > 0) {
    frame.x0 -= extra / 2;
    frame.x1 += extra / 2;
  }
  const double cx = (frame.x0 + frame.x1) / 2;
  SvgWriter out;
  Open(out, frame);
  Text(out, cx, frame.y0 + 24, title, "text-anchor=\"middle\" font-size=\"14\"");
  Text(out, cx, frame.y0 + 44, legend.str(), "text-anchor=\"middle\"");
  Text(out, cx, frame.y0 + 60, arcs.str(), "text-anchor=\"middle\" font-size=\"11\"");
  out.Raw(body.str());
  out.Close("svg");
  return out.str();
}

}  // namespace

std::string RenderRegionsSvg(const Object& object, double mu, const IndependentRegions& grasp,
                             const std::string& title) {
  const std::array<const CyclicInterval*, 3> regions{&grasp.I, &grasp.J, &grasp.K};
  for (int r = 0; r < 3; ++r) {
    if (regions[static_cast<size_t>(r)]->count <= 0) {
      throw InputError(std::string("RenderRegionsSvg: region ") + kRegionNames[r] + " has no samples");
    }
  }
  RegionsCanvas c(object);
  SvgWriter body;
  std::vector<Eigen::Vector2d> outline;
  for (const auto& p : object.points) outline.push_back(c.screen(p));
  body.Element("polygon", {},
               "fill=\"#f4f4f4\" stroke=\"#000000\" stroke-width=\"1\" points=\"" + body.Points(outline) + "\"");
  for (int r = 0; r < 3; ++r) DrawRegion(body, c, object, grasp, *regions[static_cast<size_t>(r)], r);
  LabelLayout labels;
  DrawSampleIndices(body, c, object, labels);
  const double phi = FrictionHalfAngle(mu);
  for (int r = 0; r < 3; ++r) DrawConeAndLabel(body, c, object, phi, *regions[static_cast<size_t>(r)], r, labels);
  return RegionsFigure(object, grasp, title, c.drawn, body);
}

}  // namespace trigrasp
