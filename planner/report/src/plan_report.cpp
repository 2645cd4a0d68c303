#include "trigrasp/planner_report/plan_report.hpp"

#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner_report/plan_figures.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

namespace trigrasp {
namespace {

using Json = nlohmann::ordered_json;

const Partition& PartitionOf(const Plan& plan) {
  if (!plan.partition) throw InputError("plan report: the plan has no T_pn partition (plan with with_partition)");
  return *plan.partition;
}

// Seconds to microseconds, rounded to a nanosecond so the JSON carries no
// meaningless digits.
double RoundMicros(double seconds) { return std::round(seconds * 1e9) / 1000.0; }

// Two-space indent at the top level, one element per line in arrays of
// objects (cells, grasps), everything else compact.
std::string DumpJson(const Json& j) {
  std::string out = "{\n";
  size_t k = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++k) {
    out += "  " + Json(it.key()).dump() + ": ";
    const Json& v = it.value();
    if (v.is_array() && !v.empty() && v.front().is_object()) {
      out += "[\n";
      for (size_t e = 0; e < v.size(); ++e) out += "    " + v[e].dump() + (e + 1 < v.size() ? ",\n" : "\n");
      out += "  ]";
    } else {
      out += v.dump();
    }
    out += k + 1 < j.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

// 1-based inclusive [a, b], a > b when the run wraps; [a, a] for one sample.
Json IntervalJson(const CyclicInterval& run, int n) {
  if (run.count == 0) return Json::array();
  return Json::array({run.first + 1, run.last(n) + 1});
}

std::string Pad(const std::string& s, size_t width, bool right = false) {
  if (s.size() >= width) return s;
  return right ? std::string(width - s.size(), ' ') + s : s + std::string(width - s.size(), ' ');
}

// "[begin, end]" of an arc, 1-based positions to three decimals.
std::string ArcText(const PositionArc& arc, int n) {
  return "[" + Fixed(arc.begin, 3) + ", " + Fixed(arc.end(n), 3) + "]";
}

// The length along the polygon of an arc of positions (position s lies a
// fraction s - u of the way along edge u, 1-based).
double ArcBoundaryLength(const std::vector<Eigen::Vector2d>& points, const PositionArc& arc) {
  const int n = static_cast<int>(points.size());
  double length = 0.0;
  for (double s = arc.begin, left = arc.length; left > 0.0;) {
    const double edge_start = std::floor(s);
    const double step = std::min(left, edge_start + 1.0 - s);
    const int u = (static_cast<int>(edge_start) - 1) % n;
    length += step * (points[static_cast<size_t>((u + 1) % n)] - points[static_cast<size_t>(u)]).norm();
    left -= step;
    s = WrapPosition(s + step, n);
  }
  return length;
}

// "8.5, 9, 7 samples (3.1%, 3.3%, 2.6% of P)": each certified arc's length
// in positions and as a share of the perimeter.
std::string ArcLengthsText(const Object& object, const std::array<PositionArc, 3>& arcs) {
  const double perimeter = Perimeter(object.points);
  std::string samples, shares;
  for (size_t k = 0; k < 3; ++k) {
    if (k > 0) {
      samples += ", ";
      shares += ", ";
    }
    samples += Shortest(std::round(arcs[k].length * 100.0) / 100.0);
    shares += Fixed(100.0 * ArcBoundaryLength(object.points, arcs[k]) / perimeter, 1);
    shares += '%';
  }
  return samples + " samples (" + shares + " of P)";
}

// The cells of maximum C (indices into partition.cells, in partition order)
// and their 1-based numbers in the printed table.
struct MaxCells {
  int max_c = 0;
  std::vector<int> cells;
  explicit MaxCells(const Partition& partition) {
    for (const Cell& c : partition.cells) max_c = std::max(max_c, c.c);
    if (max_c > 0) {
      for (size_t x = 0; x < partition.cells.size(); ++x)
        if (partition.cells[x].c == max_c) cells.push_back(static_cast<int>(x));
    }
  }
  int Number(int cell_index) const {
    const auto it = std::find(cells.begin(), cells.end(), cell_index);
    return it == cells.end() ? 0 : static_cast<int>(it - cells.begin()) + 1;
  }
};

}  // namespace

std::string FormatPlanReport(const Object& object, const Plan& plan, const PlanRequest& request) {
  const Partition& partition = PartitionOf(plan);
  const std::vector<IndependentRegions>& grasps = plan.grasps;
  const int n = object.size();
  const bool paper = plan.method == "paper";
  const MaxCells max(partition);

  std::ostringstream table;
  table << "trigrasp plan: " << request.label << " (" << request.source << "), N = " << n << " points, mu = " << plan.mu
        << " (phi = " << Fixed(partition.phi * 180.0 / std::numbers::pi, 3) << " deg), method " << plan.method;
  table << ", minimum quality Q = " << plan.min_quality
        << (plan.min_quality > 0.0 ? " (Ferrari-Canny, every triple of a grasp)" : " (plain force closure)") << "\n";
  table << "T_pn: " << partition.runs.size() << " runs per axis, " << partition.cells.size()
        << " cells with i >= j, maximum C = " << max.max_c << " in " << max.cells.size() << " cells\n\n";
  table << "Cells of maximum C (1-based, inclusive)\n";
  table << "  " << Pad("cell", 5, true) << "  " << Pad("i", 12) << Pad("j", 12) << "C\n";
  // Long lists (noisy boundaries) show the first cells and those the grasps grew from; --json has all.
  constexpr size_t kShownCells = 12;
  auto used = [&](int cell_index) {
    return std::any_of(grasps.begin(), grasps.end(),
                       [&](const IndependentRegions& g) { return g.cell_index == cell_index; });
  };
  size_t hidden = 0;
  for (size_t r = 0; r < max.cells.size(); ++r) {
    if (r >= kShownCells && !used(max.cells[r])) {
      ++hidden;
      continue;
    }
    const Cell& c = partition.cells[static_cast<size_t>(max.cells[r])];
    table << "  " << Pad(std::to_string(r + 1), 5, true) << "  " << Pad(FormatCellRun(c.i, n), 12)
          << Pad(FormatCellRun(c.j, n), 12) << c.c << "\n";
  }
  if (max.cells.empty()) table << "  (none: no pair has C > 0)\n";
  if (hidden > 0) table << "  (" << hidden << " more cells of maximum C not shown; all cells are in --json)\n";

  if (request.grasps > 0) {
    table << "\nIndependent regions ("
          << (paper ? "Algorithm 2 on up to " + std::to_string(request.cells) + " of these cells"
                    : std::string("largest certified regions, no cell boundaries"))
          << ", best first)\n";
    table << "  " << Pad("grasp", 5, true) << "  " << Pad("cell", 4, true) << "  " << Pad("I", 11) << Pad("J", 11)
          << Pad("K", 11) << Pad("shortest", 8, true) << "  " << Pad("verified", 9) << Pad("triples", 9, true) << "\n";
    for (size_t r = 0; r < grasps.size(); ++r) {
      const IndependentRegions& g = grasps[r];
      const std::string cell = g.cell_index >= 0 ? std::to_string(max.Number(g.cell_index)) : "-";
      table << "  " << Pad(std::to_string(r + 1), 5, true) << "  " << Pad(cell, 4, true) << "  "
            << Pad(FormatInterval(g.I, n), 11) << Pad(FormatInterval(g.J, n), 11) << Pad(FormatInterval(g.K, n), 11)
            << Pad(std::to_string(g.min_region), 8, true) << "  " << Pad(g.verified ? "yes" : "no", 9)
            << Pad(std::to_string(g.checked_triples), 9, true) << "\n";
    }
    if (grasps.empty()) {
      table << "  (none found)\n";
    } else {
      const IndependentRegions& g = grasps.front();
      table << "Best: I = " << FormatInterval(g.I, n) << ", J = " << FormatInterval(g.J, n)
            << ", K = " << FormatInterval(g.K, n) << " (shortest region " << g.min_region << " samples, "
            << (g.verified ? "verified" : "not verified") << "; certified arcs "
            << (g.arcs_certified ? ArcLengthsText(object, g.arcs) : std::string("none")) << ")\n";
      table << "\nCertified arcs (1-based boundary positions, as simulate --contacts reads them): every contact on\n"
               "the polygon arc, with the edge normal inside an edge and every normal of a vertex's cone, passes\n";
      for (size_t r = 0; r < grasps.size(); ++r) {
        const IndependentRegions& a = grasps[r];
        table << "  " << Pad(std::to_string(r + 1), 5, true) << "  ";
        if (!a.arcs_certified) {
          table << "none: the certificate fails on every trimming of the sample arcs\n";
          continue;
        }
        for (const PositionArc& arc : a.arcs) table << Pad(ArcText(arc, n), 20);
        table << " " << ArcLengthsText(object, a.arcs) << "\n";
      }
      if (!paper) {
        const int gap = plan.upper_bound - g.min_region;
        table << (gap == 0 ? "Optimal: no grasp has a longer shortest region (proven)\n"
                           : "Not proven optimal (search budget, or an object above the exact search's size): "
                             "the optimum's shortest region is at most " +
                                 std::to_string(plan.upper_bound) + " (gap " + std::to_string(gap) + " samples)\n");
      }
    }
  }

  table << "\nTiming (microseconds)\n";
  auto time_row = [&](const std::string& what, double seconds) {
    table << "  " << Pad(what, 34) << Pad(Fixed(seconds * 1e6, 1), 10, true) << "\n";
  };
  time_row("partition (Algorithm 1, T_pn)", plan.timings.partition);
  if (request.grasps > 0) {
    time_row(paper ? "Algorithm 2 and certification" : "optimal regions, certified", plan.timings.regions);
    time_row("arc certificate", plan.timings.arcs);
  }
  return table.str();
}

std::string FormatPlanJson(const Object& object, const Plan& plan, const PlanRequest& request) {
  const Partition& partition = PartitionOf(plan);
  const int n = object.size();
  Json j;
  j["object"] = request.label;
  j["source"] = request.source;
  j["points"] = n;
  j["mu"] = plan.mu;
  j["phi"] = partition.phi;
  j["runs"] = partition.runs.size();
  j["max_c"] = MaxCells(partition).max_c;
  j["method"] = plan.method;
  j["min_quality"] = plan.min_quality;
  j["options"] = {{"grasps", request.grasps}, {"cells", request.cells}, {"budget", request.budget}};
  j["cells"] = Json::array();
  for (const Cell& c : partition.cells) {
    j["cells"].push_back({{"i", IntervalJson(c.i, n)}, {"j", IntervalJson(c.j, n)}, {"c", c.c}});
  }
  j["grasps"] = Json::array();
  for (size_t r = 0; r < plan.grasps.size(); ++r) {
    const IndependentRegions& g = plan.grasps[r];
    Json row = {{"rank", r + 1},
                {"I", IntervalJson(g.I, n)},
                {"J", IntervalJson(g.J, n)},
                {"K", IntervalJson(g.K, n)},
                {"sizes", {g.I.count, g.J.count, g.K.count}},
                {"min_region", g.min_region},
                {"verified", g.verified},
                {"checked_triples", g.checked_triples},
                {"arcs_certified", g.arcs_certified}};
    if (g.arcs_certified) {
      row["arcs"] = Json::array();
      for (const PositionArc& arc : g.arcs) {
        row["arcs"].push_back({{"begin", arc.begin}, {"end", arc.end(n)}, {"length", arc.length}});
      }
    }
    if (g.cell_index >= 0) {
      const Cell& c = partition.cells[static_cast<size_t>(g.cell_index)];
      row["cell"] = {{"i", IntervalJson(c.i, n)}, {"j", IntervalJson(c.j, n)}, {"c", c.c}};
    }
    j["grasps"].push_back(row);
  }
  if (plan.method != "paper" && request.grasps > 0) {
    j["upper_bound"] = plan.upper_bound;
    j["boxes"] = plan.nodes;
  }
  j["timings_us"] = {{"partition", RoundMicros(plan.timings.partition)},
                     {"regions", RoundMicros(plan.timings.regions)},
                     {"arcs", RoundMicros(plan.timings.arcs)},
                     {"total", RoundMicros(plan.timings.total)}};
  return DumpJson(j);
}

std::vector<std::pair<std::string, std::string>> RenderPlanFigures(const Object& object, const Plan& plan,
                                                                   const PlanRequest& request, const std::string& dir) {
  const Partition& partition = PartitionOf(plan);
  const int n = object.size();
  const MaxCells max(partition);
  const std::filesystem::path folder(dir);
  std::ostringstream head;
  head << request.label << ", N = " << n << ", mu = " << plan.mu;
  const std::array<std::array<Primitive, 2>, 4> prims{{{Primitive::kRight, Primitive::kRight},
                                                       {Primitive::kRight, Primitive::kLeft},
                                                       {Primitive::kLeft, Primitive::kRight},
                                                       {Primitive::kLeft, Primitive::kLeft}}};
  std::array<std::vector<PairClass>, 4> classes;
  for (size_t m = 0; m < 4; ++m) classes[m] = ComputeDenseClasses(object, partition, prims[m][0], prims[m][1]);
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back((folder / "ppn.svg").string(), RenderPpnSvg(classes, prims, n, "P_pn partitions: " + head.str()));
  files.emplace_back((folder / "tpn.svg").string(),
                     RenderTpnSvg(ComputeDenseC(object, partition), partition, plan.grasps, "T_pn: " + head.str()));
  for (size_t r = 0; r < plan.grasps.size(); ++r) {
    const std::string from = plan.grasps[r].cell_index >= 0
                                 ? " (cell " + std::to_string(max.Number(plan.grasps[r].cell_index)) + ")"
                                 : " (" + plan.method + ")";
    const std::string title = "Independent regions, grasp " + std::to_string(r + 1) + from + ": " + head.str();
    files.emplace_back((folder / ("regions-" + std::to_string(r + 1) + ".svg")).string(),
                       RenderRegionsSvg(object, plan.mu, plan.grasps[r], title));
  }
  return files;
}

}  // namespace trigrasp
