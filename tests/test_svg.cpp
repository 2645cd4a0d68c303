#include "trigrasp/planner_report/plan_figures.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <vector>

namespace trigrasp {
namespace {

// Every element opened is closed, in order (a small well-formedness check).
bool TagsBalance(const std::string& svg) {
  std::vector<std::string> stack;
  const std::regex tag(R"(<(/?)([A-Za-z][A-Za-z0-9]*)[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tag); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    if (m[1] == "/") {
      if (stack.empty() || stack.back() != m[2].str()) return false;
      stack.pop_back();
    } else if (m[3] != "/") {
      stack.push_back(m[2]);
    }
  }
  return stack.empty();
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

TEST(RunLengthRows, CoversEveryEntryOnceWithMaximalRuns) {
  std::mt19937_64 rng(20261213);
  for (int n : {1, 2, 7, 40}) {
    std::uniform_int_distribution<int> value(0, 2);
    std::vector<int> m(static_cast<size_t>(n) * n);
    for (int& v : m) v = value(rng) == 0 ? value(rng) : 1;  // some long runs
    const auto spans = RunLengthRows(m, n);
    std::vector<int> covered(m.size(), 0);
    for (size_t s = 0; s < spans.size(); ++s) {
      const MatrixSpan& sp = spans[s];
      ASSERT_GE(sp.length, 1);
      ASSERT_LE(sp.col + sp.length, n);
      for (int c = sp.col; c < sp.col + sp.length; ++c) {
        EXPECT_EQ(m[static_cast<size_t>(sp.row) * n + c], sp.value);
        ++covered[static_cast<size_t>(sp.row) * n + c];
      }
      if (s > 0 && spans[s - 1].row == sp.row) {
        EXPECT_NE(spans[s - 1].value, sp.value);
      }
    }
    for (int c : covered) EXPECT_EQ(c, 1);
  }
}

TEST(RunLengthRows, RejectsAMatrixOfTheWrongSize) {
  EXPECT_THROW(RunLengthRows(std::vector<int>(5), 2), InputError);
  EXPECT_THROW(RunLengthRows({}, 0), InputError);
}

TEST(TpnGrey, BlackToWhiteAndRejectsOutOfRange) {
  EXPECT_EQ(TpnGrey(0), "#000000");
  EXPECT_EQ(TpnGrey(4), "#ffffff");
  for (int c = 1; c <= 4; ++c) EXPECT_GT(TpnGrey(c), TpnGrey(c - 1));  // lighter as C grows
  EXPECT_THROW(TpnGrey(5), InputError);
  EXPECT_THROW(TpnGrey(-1), InputError);
}

class Example1Figures : public ::testing::Test {
 protected:
  void SetUp() override {
    object_ = MakeEllipse(40, 1, 3);
    partition_ = ComputePartition(object_, mu_);
    grasps_ = FindIndependentRegions(object_, mu_, partition_);
    ASSERT_FALSE(grasps_.empty());
  }
  const double mu_ = 0.3;
  Object object_;
  Partition partition_;
  std::vector<IndependentRegions> grasps_;
};

TEST_F(Example1Figures, TpnFillsEveryPairWithItsGreyAndOutlinesEachGraspCell) {
  const auto dense = ComputeDenseC(object_, partition_);
  const std::string svg = RenderTpnSvg(dense, partition_, grasps_, "T_pn <ellipse>");
  EXPECT_TRUE(TagsBalance(svg));
  EXPECT_NE(svg.find("T_pn &lt;ellipse&gt;"), std::string::npos);
  // The area painted in each grey is the number of pairs with that C.
  std::map<std::string, int> pairs_of_grey;
  for (auto c : dense) ++pairs_of_grey[TpnGrey(c)];
  std::map<std::string, double> height_of_grey;
  const std::regex rect(
      R"re(<rect x="[-0-9.]+" y="[-0-9.]+" width="([0-9.]+)" height="([0-9.]+)" fill="(#[0-9a-f]{6})"/>)re");
  const size_t g0 = svg.find("<g shape-rendering=\"crispEdges\"");
  ASSERT_NE(g0, std::string::npos);
  const std::string matrix = svg.substr(g0, svg.find("</g>", g0) - g0);
  double cell = -1;
  for (auto it = std::sregex_iterator(matrix.begin(), matrix.end(), rect); it != std::sregex_iterator(); ++it) {
    const double w = std::stod((*it)[1]);
    if (cell < 0) cell = w;
    EXPECT_DOUBLE_EQ(w, cell);
    height_of_grey[(*it)[3]] += std::stod((*it)[2]);
  }
  ASSERT_GT(cell, 0);
  for (const auto& [grey, count] : pairs_of_grey) {
    EXPECT_NEAR(height_of_grey[grey] / cell, count, 0.01) << grey;
  }
  // One solid outline per grasp cell (the cells of Example 1 do not wrap) and its I x J dashed.
  for (size_t r = 0; r < grasps_.size(); ++r) {
    const std::string color = GraspColor(static_cast<int>(r));
    EXPECT_GE(Count(svg, "stroke=\"" + color + "\" stroke-width=\"2.5\"/>"), 1);
    EXPECT_GE(Count(svg, "stroke=\"" + color + "\" stroke-width=\"1.5\" stroke-dasharray"), 1);
    EXPECT_NE(svg.find("Grasp " + std::to_string(r + 1)), std::string::npos);
  }
  // 1-based ticks on both axes: "1" and "40" appear as labels.
  EXPECT_GE(Count(svg, ">1</text>"), 2);
  EXPECT_GE(Count(svg, ">40</text>"), 2);
}

TEST_F(Example1Figures, TpnRejectsABadCellIndex) {
  const auto dense = ComputeDenseC(object_, partition_);
  std::vector<IndependentRegions> bad = grasps_;
  bad[0].cell_index = static_cast<int>(partition_.cells.size());
  EXPECT_THROW(RenderTpnSvg(dense, partition_, bad, "t"), InputError);
  EXPECT_THROW(RenderTpnSvg({}, partition_, grasps_, "t"), InputError);
}

TEST_F(Example1Figures, PpnHasFourPanelsInThreeShades) {
  const std::array<std::array<Primitive, 2>, 4> prims{{{Primitive::kRight, Primitive::kRight},
                                                       {Primitive::kRight, Primitive::kLeft},
                                                       {Primitive::kLeft, Primitive::kRight},
                                                       {Primitive::kLeft, Primitive::kLeft}}};
  std::array<std::vector<PairClass>, 4> classes;
  for (size_t m = 0; m < 4; ++m) classes[m] = ComputeDenseClasses(object_, partition_, prims[m][0], prims[m][1]);
  const std::string svg = RenderPpnSvg(classes, prims, object_.size(), "P_pn");
  EXPECT_TRUE(TagsBalance(svg));
  for (const char* panel :
       {"(a) P_pn1: f_i^r, f_j^r", "(b) P_pn2: f_i^r, f_j^l", "(c) P_pn3: f_i^l, f_j^r", "(d) P_pn4: f_i^l, f_j^l"}) {
    EXPECT_NE(svg.find(panel), std::string::npos) << panel;
  }
  EXPECT_GT(Count(svg, "fill=\"#ffffff\"/>"), 4);  // odd
  EXPECT_GT(Count(svg, "fill=\"#000000\"/>"), 4);  // even
  classes[2].pop_back();
  EXPECT_THROW(RenderPpnSvg(classes, prims, object_.size(), "P_pn"), InputError);
}

// The cone polygon of one region: apex, then the two side ends.
std::vector<Eigen::Vector2d> ConePoints(const std::string& svg, const std::string& name) {
  const std::regex cone("<polygon id=\"cone-" + name + "\"[^>]*points=\"([^\"]+)\"");
  std::smatch m;
  if (!std::regex_search(svg, m, cone)) return {};
  std::vector<Eigen::Vector2d> pts;
  const std::string list = m[1];
  const std::regex pair(R"(([-0-9.]+),([-0-9.]+))");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), pair); it != std::sregex_iterator(); ++it) {
    pts.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return pts;
}

TEST_F(Example1Figures, RegionsDrawConesOfHalfAngleAtanMuAroundTheInwardNormal) {
  for (double mu : {0.3, 0.8}) {
    const IndependentRegions& g = grasps_.front();
    const std::string svg = RenderRegionsSvg(object_, mu, g, "regions");
    EXPECT_TRUE(TagsBalance(svg));
    const int n = object_.size();
    const std::array<const CyclicInterval*, 3> runs{&g.I, &g.J, &g.K};
    const char* names[] = {"I", "J", "K"};
    for (int r = 0; r < 3; ++r) {
      const auto pts = ConePoints(svg, names[r]);
      ASSERT_EQ(pts.size(), 3u) << names[r];
      // Screen y points down: flip it to compare with object angles.
      const Eigen::Vector2d a = pts[1] - pts[0], b = pts[2] - pts[0];
      const Eigen::Vector2d a_up(a.x(), -a.y()), b_up(b.x(), -b.y());
      const double half = 0.5 * std::acos(a_up.normalized().dot(b_up.normalized()));
      EXPECT_NEAR(half, std::atan(mu), 0.02) << names[r];  // two-decimal coordinates
      const Eigen::Vector2d bisector = (a_up.normalized() + b_up.normalized()).normalized();
      EXPECT_GT(bisector.dot(object_.normal(runs[static_cast<size_t>(r)]->middle(n))), 0.999) << names[r];
      // Every sample of the region is drawn in the region's color.
      const std::string group = "<g id=\"region-" + std::string(names[r]) + "\"";
      const size_t start = svg.find(group), end = svg.find("</g>", start);
      ASSERT_NE(start, std::string::npos);
      EXPECT_EQ(Count(svg.substr(start, end - start), "<circle"), runs[static_cast<size_t>(r)]->count);
      EXPECT_NE(svg.find(std::string(names[r]) + " = " + FormatInterval(*runs[static_cast<size_t>(r)], n)),
                std::string::npos);
    }
  }
}

TEST_F(Example1Figures, SameInputSameBytes) {
  const auto dense = ComputeDenseC(object_, partition_);
  EXPECT_EQ(RenderTpnSvg(dense, partition_, grasps_, "t"), RenderTpnSvg(dense, partition_, grasps_, "t"));
  EXPECT_EQ(RenderRegionsSvg(object_, mu_, grasps_[0], "r"), RenderRegionsSvg(object_, mu_, grasps_[0], "r"));
}

TEST_F(Example1Figures, RegionsDrawTheCertifiedArcsOnlyWhenCertified) {
  IndependentRegions g = grasps_[0];
  g.arcs_certified = false;
  const std::string none = RenderRegionsSvg(object_, mu_, g, "r");
  EXPECT_EQ(Count(none, "id=\"arc-"), 0);
  EXPECT_NE(none.find("no certified arcs"), std::string::npos);
  g.arcs_certified = true;
  g.arcs = {PositionArc{24.5, 4.0}, PositionArc{13.0, 5.0}, PositionArc{39.25, 3.5}};
  const std::string svg = RenderRegionsSvg(object_, mu_, g, "r");
  EXPECT_TRUE(TagsBalance(svg));
  EXPECT_EQ(Count(svg, "id=\"arc-I\""), 1);
  EXPECT_EQ(Count(svg, "id=\"arc-J\""), 1);
  EXPECT_EQ(Count(svg, "id=\"arc-K\""), 1);
  // K runs 39.25 .. 42.75, wrapping: its end is position 2.75.
  EXPECT_NE(svg.find("K = [39.25, 2.75]"), std::string::npos) << svg.substr(0, 600);
}

TEST_F(Example1Figures, RegionsRejectBadMuAndEmptyRegions) {
  EXPECT_THROW(RenderRegionsSvg(object_, 0.0, grasps_[0], "r"), InputError);
  EXPECT_THROW(RenderRegionsSvg(object_, std::nan(""), grasps_[0], "r"), InputError);
  IndependentRegions empty = grasps_[0];
  empty.K.count = 0;
  EXPECT_THROW(RenderRegionsSvg(object_, mu_, empty, "r"), InputError);
}

}  // namespace
}  // namespace trigrasp
