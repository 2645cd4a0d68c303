// The plan figures (plan_report.hpp's RenderPlanFigures: ppn.svg, tpn.svg,
// regions-R.svg) laid out on the scenario objects and the MPEG-7
// silhouettes (skipped when the data set is absent) at mu 0.3 and 0.8: every
// text box, measured as the writer lays it out (EstimateTextBox from its
// font size, anchor and string), lies inside the canvas and overlaps no
// other; the canvas has no empty band; every friction cone ends inside the
// outline.

#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner_report/plan_report.hpp"
#include "trigrasp/silhouette/silhouette.hpp"
#include "trigrasp/support/svg_writer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace trigrasp {
namespace {

const std::string kMpeg7 = std::string(TRIGRASP_SOURCE_DIR) + "/../shared/datasets/mpeg7";

// The value of attribute @p name in one element's line, or "".
std::string Attribute(const std::string& line, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = line.find(key);
  if (at == std::string::npos) return "";
  const size_t from = at + key.size();
  return line.substr(from, line.find('"', from) - from);
}

std::string Unescape(std::string s) {
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}}) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
      s.replace(at, from.size(), to);
    }
  }
  return s;
}

std::vector<Eigen::Vector2d> PointsOf(const std::string& line) {
  std::vector<Eigen::Vector2d> points;
  std::istringstream in(Attribute(line, "points"));
  std::string pair;
  while (in >> pair) {
    const size_t comma = pair.find(',');
    points.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
  }
  return points;
}

// What a figure's layout is checked on: its canvas, each text with its box,
// the extent of everything drawn, the outline and the cones.
struct Layout {
  TextBox canvas;
  std::vector<std::pair<std::string, TextBox>> texts;
  TextBox drawn{1e300, 1e300, -1e300, -1e300};
  std::vector<Eigen::Vector2d> outline;
  std::vector<std::vector<Eigen::Vector2d>> cones;
};

void Grow(TextBox& box, const TextBox& b) {
  box = {std::min(box.x0, b.x0), std::min(box.y0, b.y0), std::max(box.x1, b.x1), std::max(box.y1, b.y1)};
}

// Reads the one-element-a-line SVG of SvgWriter: font size, anchor and
// weight inherited through <svg> and <g>, as a renderer would.
Layout ReadLayout(const std::string& svg) {
  struct Style {
    double size = 16;
    std::string anchor = "start";
    bool bold = false;
  };
  std::vector<Style> stack{Style{}};
  Layout layout;
  std::istringstream in(svg);
  std::string line;
  while (std::getline(in, line)) {
    const auto styled = [&](Style s) {
      if (const std::string v = Attribute(line, "font-size"); !v.empty()) s.size = std::stod(v);
      if (const std::string v = Attribute(line, "text-anchor"); !v.empty()) s.anchor = v;
      if (const std::string v = Attribute(line, "font-weight"); !v.empty()) s.bold = v == "bold";
      return s;
    };
    if (line.rfind("<svg ", 0) == 0) {
      std::istringstream box(Attribute(line, "viewBox"));
      double x = 0, y = 0, w = 0, h = 0;
      box >> x >> y >> w >> h;
      layout.canvas = {x, y, x + w, y + h};
      stack.push_back(styled(stack.back()));
    } else if (line.rfind("<g", 0) == 0) {
      stack.push_back(styled(stack.back()));
    } else if (line == "</g>" || line == "</svg>") {
      stack.pop_back();
    } else if (line.rfind("<text ", 0) == 0) {
      const Style s = styled(stack.back());
      const size_t open = line.find('>') + 1;
      const std::string text = Unescape(line.substr(open, line.rfind("</text>") - open));
      const TextBox box = EstimateTextBox(std::stod(Attribute(line, "x")), std::stod(Attribute(line, "y")), text,
                                          s.size, s.anchor, s.bold);
      layout.texts.emplace_back(text, box);
      Grow(layout.drawn, box);
    } else if (line.rfind("<polygon", 0) == 0 || line.rfind("<polyline", 0) == 0) {
      const auto points = PointsOf(line);
      for (const auto& p : points) Grow(layout.drawn, {p.x(), p.y(), p.x(), p.y()});
      if (Attribute(line, "fill") == "#f4f4f4") layout.outline = points;
      if (Attribute(line, "id").rfind("cone-", 0) == 0) layout.cones.push_back(points);
    } else if (line.rfind("<rect ", 0) == 0 && line.find("fill=\"#ffffff\"") == std::string::npos) {
      const double x = std::stod(Attribute(line, "x")), y = std::stod(Attribute(line, "y"));
      Grow(layout.drawn, {x, y, x + std::stod(Attribute(line, "width")), y + std::stod(Attribute(line, "height"))});
    }
  }
  return layout;
}

// Even-odd point in polygon.
bool Inside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

std::string BoxText(const TextBox& b) {
  std::ostringstream o;
  o << "[" << b.x0 << ", " << b.y0 << "] - [" << b.x1 << ", " << b.y1 << "]";
  return o.str();
}

// Every check on one figure: what fails, one line each.
std::vector<std::string> FigureProblems(const std::string& svg) {
  const Layout layout = ReadLayout(svg);
  std::vector<std::string> problems;
  for (const auto& [text, box] : layout.texts) {
    if (!box.Inside(layout.canvas)) {
      problems.push_back("'" + text + "' " + BoxText(box) + " clipped by the canvas " + BoxText(layout.canvas));
    }
  }
  for (size_t a = 0; a < layout.texts.size(); ++a) {
    for (size_t b = a + 1; b < layout.texts.size(); ++b) {
      if (layout.texts[a].second.Overlaps(layout.texts[b].second)) {
        problems.push_back("'" + layout.texts[a].first + "' " + BoxText(layout.texts[a].second) + " overlaps '" +
                           layout.texts[b].first + "' " + BoxText(layout.texts[b].second));
      }
    }
  }
  // No empty band: what is drawn reaches within 40 px of every side.
  const TextBox& c = layout.canvas;
  const TextBox& d = layout.drawn;
  if (d.x0 - c.x0 > 40 || c.x1 - d.x1 > 40 || d.y0 - c.y0 > 40 || c.y1 - d.y1 > 40) {
    problems.push_back("empty band: drawn " + BoxText(d) + " in the canvas " + BoxText(c));
  }
  // Each cone ends inside the outline: its far edge, sampled.
  for (const auto& cone : layout.cones) {
    if (cone.size() != 3 || layout.outline.empty()) {
      problems.push_back("cone or outline not found");
      continue;
    }
    for (int k = 0; k <= 10; ++k) {
      const Eigen::Vector2d q = cone[1] + (cone[2] - cone[1]) * (k / 10.0);
      if (!Inside(layout.outline, q)) {
        std::ostringstream o;
        o << "a cone from (" << cone[0].transpose() << ") ends outside the outline at (" << q.transpose() << ")";
        problems.push_back(o.str());
        break;
      }
    }
  }
  return problems;
}

// The checks can fail: a figure with each fault is caught.
TEST(FigureLayout, TheChecksCatchAClipAnOverlapAnEmptyBandAndAConeOutside) {
  const std::string svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\" height=\"300\" viewBox=\"0 0 400 300\" "
      "font-size=\"12\">\n"
      "<polygon fill=\"#f4f4f4\" points=\"10,10 100,10 100,100 10,100\"/>\n"
      "<polygon id=\"cone-I\" points=\"10,50 60,40 160,60\"/>\n"
      "<text x=\"395\" y=\"20\">K = [171, 12]</text>\n"
      "<g font-size=\"9\" text-anchor=\"middle\">\n"
      "<text x=\"50\" y=\"50\">Grasp 2</text>\n"
      "<text x=\"60\" y=\"52\">Grasp 3</text>\n"
      "</g>\n"
      "</svg>\n";
  const std::vector<std::string> problems = FigureProblems(svg);
  const auto has = [&](const std::string& what) {
    return std::any_of(problems.begin(), problems.end(),
                       [&](const std::string& p) { return p.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(has("'K = [171, 12]' ")) << "clip";
  EXPECT_TRUE(has("clipped by the canvas"));
  EXPECT_TRUE(has("'Grasp 2' [")) << "overlap";
  EXPECT_TRUE(has(" overlaps 'Grasp 3'"));
  EXPECT_TRUE(has("empty band"));  // nothing below y = 100 on a canvas 300 high
  EXPECT_TRUE(has("ends outside the outline"));
  EXPECT_EQ(problems.size(), 4u);
}

struct Named {
  std::string name;
  Object object;
};

std::vector<Named> FigureObjects() {
  std::vector<Named> objects;
  for (const ScenarioObject& s : MakeScenarioObjects()) objects.push_back({s.file, s.object});
  if (std::filesystem::is_directory(kMpeg7)) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(kMpeg7)) {
      if (e.path().extension() == ".png") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    SilhouetteOptions options;
    options.allow_border = true;  // four are tight crops
    for (const auto& f : files) objects.push_back({f.filename().string(), ImportSilhouette(f.string(), options)});
  }
  return objects;
}

TEST(FigureLayout, EveryLabelFitsTheCanvasOverlapsNoneAndEveryConeEndsInside) {
  const std::vector<Named> objects = FigureObjects();
  if (objects.size() < 18) std::cout << "no MPEG-7 silhouettes at " << kMpeg7 << ": the scenario objects only\n";
  int figures = 0, failures = 0;
  for (const Named& o : objects) {
    for (const double mu : {0.3, 0.8}) {
      for (const char* method : {"optimal", "paper"}) {
        PlannerOptions options;
        options.with_partition = true;
        options.threads = 1;
        const Plan plan = MakeRegionPlanner(method)->Run(o.object, mu, options);
        const PlanRequest request{o.name, o.name, options.max_grasps, options.max_cells, options.node_budget};
        for (const auto& [file, svg] : RenderPlanFigures(o.object, plan, request, "figs")) {
          // ppn.svg depends on the object and mu only: once per pair.
          if (std::string(method) == "paper" && file.find("ppn.svg") != std::string::npos) continue;
          ++figures;
          std::ostringstream name;
          name << o.name << " mu " << mu << " " << method << " " << file;
          for (const std::string& problem : FigureProblems(svg)) {
            ADD_FAILURE() << name.str() << ": " << problem;
            ++failures;
          }
        }
      }
    }
  }
  std::cout << figures << " figures of " << objects.size() << " objects checked, " << failures << " failures\n";
  EXPECT_GT(figures, 6 * 2 * 3);
}

}  // namespace
}  // namespace trigrasp
