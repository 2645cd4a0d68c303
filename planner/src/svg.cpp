#include "trigrasp/planner/svg.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/planar.hpp"
#include "trigrasp/planner/svg_writer.hpp"
#include "trigrasp/planner/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace trigrasp {
namespace {

// Numbers with two decimals, never "-0.00" (SvgWriter's default).
std::string F(double v) { return SvgWriter::TwoDecimals(v); }

void Open(SvgWriter& out, double width, double height) {
  out.Raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  out.Begin(width, height, true, "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\"");
  out.Element("rect", {{"x", "0"}, {"y", "0"}, {"width", F(width)}, {"height", F(height)}}, "fill=\"#ffffff\"");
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
  const double height = top + 2 * panel + gap_y + 70.0;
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
    // Label inside the first piece of the cell (or of I x J), near its top-left corner.
    const auto ip = Pieces(cell ? cell->i : g.I, n).front();
    const auto jp = Pieces(cell ? cell->j : g.J, n).back();
    Text(out, f.X(ip.first) + 3, f.Y(jp.second) + 12, label,
         "fill=\"" + color + "\" font-size=\"11\" font-weight=\"bold\"");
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

std::string RenderRegionsSvg(const Object& object, double mu, const IndependentRegions& grasp,
                             const std::string& title) {
  const double phi = FrictionHalfAngle(mu);
  const int n = object.size();
  const std::array<const CyclicInterval*, 3> regions{&grasp.I, &grasp.J, &grasp.K};
  static const char* const kNames[] = {"I", "J", "K"};
  for (int r = 0; r < 3; ++r) {
    if (regions[static_cast<size_t>(r)]->count <= 0) {
      throw InputError(std::string("RenderRegionsSvg: region ") + kNames[r] + " has no samples");
    }
  }
  Eigen::Vector2d lo = object.points[0], hi = object.points[0];
  for (const auto& p : object.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double cone_length = 0.22 * extent;
  for (int r = 0; r < 3; ++r) {
    const int k = regions[static_cast<size_t>(r)]->middle(n);
    const Eigen::Vector2d p = object.points[static_cast<size_t>(k)];
    const double th = object.theta[static_cast<size_t>(k)];
    for (double a : {th - phi, th + phi}) {
      lo = lo.cwiseMin(p + cone_length * Direction(a));
      hi = hi.cwiseMax(p + cone_length * Direction(a));
    }
  }
  const double plot = 480.0, pad = 80.0, top = 78.0;
  const double scale = plot / std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-300});
  const double width = plot + 2 * pad, height = top + plot + 2 * pad;
  // Centre the drawing; y upwards as in the paper.
  const double ox = pad + (plot - scale * (hi.x() - lo.x())) / 2;
  const double oy = top + pad + (plot - scale * (hi.y() - lo.y())) / 2;
  auto sx = [&](const Eigen::Vector2d& p) { return ox + scale * (p.x() - lo.x()); };
  auto sy = [&](const Eigen::Vector2d& p) { return oy + scale * (hi.y() - p.y()); };

  SvgWriter out;
  Open(out, width, height);
  Text(out, width / 2, 22, title, "text-anchor=\"middle\" font-size=\"14\"");
  std::ostringstream legend;
  legend << "I = " << FormatInterval(grasp.I, n) << "  J = " << FormatInterval(grasp.J, n)
         << "  K = " << FormatInterval(grasp.K, n) << "  shortest " << grasp.min_region << "  "
         << (grasp.verified ? "verified (" + std::to_string(grasp.checked_triples) + " triples)" : "not verified");
  Text(out, width / 2, 42, legend.str(), "text-anchor=\"middle\"");
  std::ostringstream arcs;
  if (grasp.arcs_certified) {
    arcs << "certified arcs (solid):";
    for (int r = 0; r < 3; ++r) {
      const PositionArc& a = grasp.arcs[static_cast<size_t>(r)];
      arcs << "  " << kNames[r] << " = [" << F(a.begin) << ", " << F(a.end(n)) << "]";
    }
  } else {
    arcs << "no certified arcs";
  }
  Text(out, width / 2, 58, arcs.str(), "text-anchor=\"middle\" font-size=\"11\"");

  auto screen = [&](const Eigen::Vector2d& p) { return Eigen::Vector2d(sx(p), sy(p)); };
  std::vector<Eigen::Vector2d> outline;
  for (const auto& p : object.points) outline.push_back(screen(p));
  out.Element("polygon", {},
              "fill=\"#f4f4f4\" stroke=\"#000000\" stroke-width=\"1\" points=\"" + out.Points(outline) + "\"");

  for (int r = 0; r < 3; ++r) {
    const CyclicInterval& run = *regions[static_cast<size_t>(r)];
    const std::string color = RegionColor(r);
    out.Open("g", {{"id", std::string("region-") + kNames[r]}, {"fill", color}, {"stroke", color}});
    if (run.count > 1) {
      std::vector<Eigen::Vector2d> samples;
      samples.reserve(static_cast<size_t>(run.count));
      for (int o = 0; o < run.count; ++o) samples.push_back(screen(object.points[static_cast<size_t>(run.at(o, n))]));
      out.Element("polyline", {},
                  "fill=\"none\" stroke-width=\"5\" stroke-opacity=\"0.55\" stroke-linecap=\"round\" points=\"" +
                      out.Points(samples) + "\"");
    }
    for (int o = 0; o < run.count; ++o) {
      const auto& p = object.points[static_cast<size_t>(run.at(o, n))];
      out.Circle(sx(p), sy(p), "r=\"3.5\" stroke=\"none\"");
    }
    // The certified arc (IndependentRegions::arcs): where the finger may land, drawn as a
    // solid line just outside the boundary beside the sample run.
    if (grasp.arcs_certified) {
      const PositionArc& arc = grasp.arcs[static_cast<size_t>(r)];
      const double offset = 7.0 / scale;  // object units for 7 px
      auto at = [&](double pos) {         // the point at pos, moved outward
        pos = WrapPosition(pos, n);
        const int u = std::min(static_cast<int>(pos) - 1, n - 1);
        const double t = pos - (u + 1);
        const int w = (u + 1) % n;
        const Eigen::Vector2d p =
            (1 - t) * object.points[static_cast<size_t>(u)] + t * object.points[static_cast<size_t>(w)];
        const Eigen::Vector2d in = ((1 - t) * object.normal(u) + t * object.normal(w)).normalized();
        return Eigen::Vector2d(p - offset * in);
      };
      std::vector<Eigen::Vector2d> line{screen(at(arc.begin))};
      for (double v = std::floor(arc.begin) + 1; v < arc.begin + arc.length; v += 1.0) line.push_back(screen(at(v)));
      line.push_back(screen(at(arc.begin + arc.length)));
      out.Element("polyline", {{"id", std::string("arc-") + kNames[r]}},
                  "fill=\"none\" stroke-width=\"3\" stroke-linecap=\"butt\" points=\"" + out.Points(line) + "\"");
    }
    out.Close("g");
  }

  // All samples, and every few a 1-based index just outside the boundary.
  out.Open("g", {{"fill", "#000000"}});
  for (const auto& p : object.points) out.Circle(sx(p), sy(p), "r=\"1.6\"");
  out.Close("g");
  out.Open("g", {{"font-size", "9"}, {"fill", "#555555"}, {"text-anchor", "middle"}});
  for (int t : Ticks(n, 16)) {
    const auto& p = object.points[static_cast<size_t>(t - 1)];
    const Eigen::Vector2d nn = object.normal(t - 1);
    // Outward in screen space: -normal, with y flipped.
    Text(out, sx(p) - 11 * nn.x(), sy(p) + 11 * nn.y() + 3, std::to_string(t));
  }
  out.Close("g");

  for (int r = 0; r < 3; ++r) {
    const CyclicInterval& run = *regions[static_cast<size_t>(r)];
    const int k = run.middle(n);
    const Eigen::Vector2d p = object.points[static_cast<size_t>(k)];
    const double th = object.theta[static_cast<size_t>(k)];
    const Eigen::Vector2d a = p + cone_length * Direction(th - phi), b = p + cone_length * Direction(th + phi);
    const Eigen::Vector2d m = p + cone_length * std::cos(phi) * Direction(th);
    const std::string color = RegionColor(r);
    out.Element("polygon", {{"id", std::string("cone-") + kNames[r]},
                            {"fill", color},
                            {"fill-opacity", "0.22"},
                            {"stroke", color},
                            {"stroke-width", "1.2"},
                            {"points", out.Points({screen(p), screen(a), screen(b)})}});
    out.Line(sx(p), sy(p), sx(m), sy(m), "stroke=\"" + color + "\" stroke-dasharray=\"3 3\"");
    // The label sits outside the boundary, anchored on the side facing away from it.
    const Eigen::Vector2d nn = object.normal(k);
    const char* anchor = -nn.x() > 0.35 ? "start" : (-nn.x() < -0.35 ? "end" : "middle");
    Text(out, sx(p) - 26 * nn.x(), sy(p) + 26 * nn.y() + 4, std::string(kNames[r]) + " = " + FormatInterval(run, n),
         std::string("text-anchor=\"") + anchor + "\" font-weight=\"bold\" fill=\"" + color + "\"");
  }
  out.Close("svg");
  return out.str();
}

}  // namespace trigrasp
