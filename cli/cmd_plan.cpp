/// `trigrasp plan`: T_pn and certified independent regions for one object,
/// printed as a table like the paper's Section IV, optionally as JSON and as
/// figures like Fig. 5, 6/9 and 7/10.

#include "commands.hpp"
#include "input.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner/svg.hpp"
#include "trigrasp/planner/text.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::cli {
namespace {

struct PlanArgs {
  std::string object_path;
  std::string mu_text;
  std::string method = "optimal";
  int grasps = 3;
  int cells = 8;
  double min_quality = 0.0;
  long long budget = PlannerOptions{}.node_budget;
  int threads = 0;
  std::string json_path;
  std::string svg_dir;
};

using Json = nlohmann::ordered_json;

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

// The paper's cell notation i = [12..18].
std::string CellRun(const CyclicInterval& run, int n) {
  if (run.count == 0) return "[]";
  if (run.count == 1) return "[" + std::to_string(run.first + 1) + "]";
  return "[" + std::to_string(run.first + 1) + ".." + std::to_string(run.last(n) + 1) + "]";
}

std::string Pad(const std::string& s, size_t width, bool right = false) {
  if (s.size() >= width) return s;
  return right ? std::string(width - s.size(), ' ') + s : s + std::string(width - s.size(), ' ');
}

// "[begin, end]" of an arc, 1-based positions to three decimals.
std::string ArcText(const PositionArc& arc, int n) {
  return "[" + Fixed(arc.begin, 3) + ", " + Fixed(arc.end(n), 3) + "]";
}

std::string ObjectLabel(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  return stem.empty() ? path : stem;
}

// Writes every file or, when one fails, removes those this run already
// wrote, so a failed run leaves no output behind. Standard output ("-") last.
void WriteAll(std::vector<std::pair<std::string, std::string>> files) {
  std::stable_partition(files.begin(), files.end(), [](const auto& f) { return f.first != "-"; });
  std::vector<std::string> written;
  try {
    for (const auto& [path, content] : files) {
      WriteFileAtomic(path, content);
      if (path != "-") written.push_back(path);
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& p : written) std::filesystem::remove(p, ec);
    throw;
  }
}

void RunPlan(const PlanArgs& args) {
  const double mu = ParseMu(args.mu_text);
  const Object object = LoadObject(args.object_path);
  const int n = object.size();
  const std::string label = ObjectLabel(args.object_path);

  PlannerOptions options;
  options.max_grasps = args.grasps;
  options.max_cells = args.cells;
  options.min_quality = args.min_quality;
  options.node_budget = args.budget;
  options.threads = args.threads;
  // The T_pn table and figures need the partition whatever the method.
  options.with_partition = true;
  const Plan plan = MakeRegionPlanner(args.method)->Run(object, mu, options);
  const Partition& partition = *plan.partition;
  const std::vector<Grasp>& grasps = plan.grasps;
  const bool paper = plan.method == "paper";

  int max_c = 0;
  for (const Cell& c : partition.cells) max_c = std::max(max_c, c.c);
  std::vector<int> max_cells;  // indices into partition.cells, in partition order
  if (max_c > 0) {
    for (size_t x = 0; x < partition.cells.size(); ++x)
      if (partition.cells[x].c == max_c) max_cells.push_back(static_cast<int>(x));
  }
  // The 1-based number of a cell in the printed table of maximum-C cells.
  auto table_number = [&](int cell_index) {
    const auto it = std::find(max_cells.begin(), max_cells.end(), cell_index);
    return it == max_cells.end() ? 0 : static_cast<int>(it - max_cells.begin()) + 1;
  };

  std::ostringstream table;
  table << "trigrasp plan: " << label << " (" << args.object_path << "), N = " << n << " points, mu = " << mu
        << " (phi = " << Fixed(partition.phi * 180.0 / std::numbers::pi, 3) << " deg), method " << plan.method;
  if (plan.min_quality > 0.0) table << ", minimum quality " << plan.min_quality;
  table << "\n";
  table << "T_pn: " << partition.runs.size() << " runs per axis, " << partition.cells.size()
        << " cells with i >= j, maximum C = " << max_c << " in " << max_cells.size() << " cells\n\n";
  table << "Cells of maximum C (1-based, inclusive)\n";
  table << "  " << Pad("cell", 5, true) << "  " << Pad("i", 12) << Pad("j", 12) << "C\n";
  // Long lists (noisy boundaries) show the first cells and those the grasps grew from; --json has all.
  constexpr size_t kShownCells = 12;
  auto used = [&](int cell_index) {
    return std::any_of(grasps.begin(), grasps.end(), [&](const Grasp& g) { return g.cell_index == cell_index; });
  };
  size_t hidden = 0;
  for (size_t r = 0; r < max_cells.size(); ++r) {
    if (r >= kShownCells && !used(max_cells[r])) {
      ++hidden;
      continue;
    }
    const Cell& c = partition.cells[static_cast<size_t>(max_cells[r])];
    table << "  " << Pad(std::to_string(r + 1), 5, true) << "  " << Pad(CellRun(c.i, n), 12)
          << Pad(CellRun(c.j, n), 12) << c.c << "\n";
  }
  if (max_cells.empty()) table << "  (none: no pair has C > 0)\n";
  if (hidden > 0) table << "  (" << hidden << " more cells of maximum C not shown; all cells are in --json)\n";

  if (args.grasps > 0) {
    table << "\nIndependent regions ("
          << (paper ? "Algorithm 2 on up to " + std::to_string(args.cells) + " of these cells"
                    : std::string("largest certified regions, no cell boundaries"))
          << ", best first)\n";
    table << "  " << Pad("grasp", 5, true) << "  " << Pad("cell", 4, true) << "  " << Pad("I", 11) << Pad("J", 11)
          << Pad("K", 11) << Pad("shortest", 8, true) << "  " << Pad("verified", 9) << Pad("triples", 9, true)
          << "\n";
    for (size_t r = 0; r < grasps.size(); ++r) {
      const Grasp& g = grasps[r];
      const std::string cell = g.cell_index >= 0 ? std::to_string(table_number(g.cell_index)) : "-";
      table << "  " << Pad(std::to_string(r + 1), 5, true) << "  " << Pad(cell, 4, true) << "  "
            << Pad(FormatInterval(g.I, n), 11) << Pad(FormatInterval(g.J, n), 11) << Pad(FormatInterval(g.K, n), 11)
            << Pad(std::to_string(g.min_region), 8, true) << "  " << Pad(g.verified ? "yes" : "no", 9)
            << Pad(std::to_string(g.checked_triples), 9, true) << "\n";
    }
    if (grasps.empty()) {
      table << "  (none found)\n";
    } else {
      const Grasp& g = grasps.front();
      table << "Best: I = " << FormatInterval(g.I, n) << ", J = " << FormatInterval(g.J, n)
            << ", K = " << FormatInterval(g.K, n) << " (shortest region " << g.min_region << " samples, "
            << (g.verified ? "verified" : "not verified") << ")\n";
      table << "\nCertified arcs (1-based boundary positions, as simulate --contacts reads them): every contact on\n"
               "the polygon arc, with the edge normal inside an edge and every normal of a vertex's cone, passes\n";
      for (size_t r = 0; r < grasps.size(); ++r) {
        const Grasp& a = grasps[r];
        table << "  " << Pad(std::to_string(r + 1), 5, true) << "  ";
        if (!a.arcs_certified) {
          table << "none: the certificate fails on every trimming of the sample arcs\n";
          continue;
        }
        for (const PositionArc& arc : a.arcs) table << Pad(ArcText(arc, n), 20);
        table << "\n";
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
  if (args.grasps > 0) time_row(paper ? "Algorithm 2 and certification" : "optimal regions, certified", plan.timings.regions);
  if (args.grasps > 0) time_row("arc certificate", plan.timings.arcs);

  std::vector<std::pair<std::string, std::string>> files;
  if (!args.svg_dir.empty()) {
    const std::filesystem::path dir(args.svg_dir);
    std::ostringstream head;
    head << label << ", N = " << n << ", mu = " << mu;
    const std::array<std::array<Primitive, 2>, 4> prims{{{Primitive::kRight, Primitive::kRight},
                                                         {Primitive::kRight, Primitive::kLeft},
                                                         {Primitive::kLeft, Primitive::kRight},
                                                         {Primitive::kLeft, Primitive::kLeft}}};
    std::array<std::vector<PairClass>, 4> classes;
    for (size_t m = 0; m < 4; ++m) classes[m] = ComputeDenseClasses(object, partition, prims[m][0], prims[m][1]);
    files.emplace_back((dir / "ppn.svg").string(), RenderPpnSvg(classes, prims, n, "P_pn partitions: " + head.str()));
    files.emplace_back((dir / "tpn.svg").string(),
                       RenderTpnSvg(ComputeDenseC(object, partition), partition, grasps, "T_pn: " + head.str()));
    for (size_t r = 0; r < grasps.size(); ++r) {
      const std::string from = grasps[r].cell_index >= 0
                                   ? " (cell " + std::to_string(table_number(grasps[r].cell_index)) + ")"
                                   : " (" + plan.method + ")";
      const std::string title = "Independent regions, grasp " + std::to_string(r + 1) + from + ": " + head.str();
      files.emplace_back((dir / ("regions-" + std::to_string(r + 1) + ".svg")).string(),
                         RenderRegionsSvg(object, mu, grasps[r], title));
    }
  }
  if (!args.json_path.empty()) {
    Json j;
    j["object"] = label;
    j["source"] = args.object_path;
    j["points"] = n;
    j["mu"] = mu;
    j["phi"] = partition.phi;
    j["runs"] = partition.runs.size();
    j["max_c"] = max_c;
    j["method"] = plan.method;
    j["min_quality"] = plan.min_quality;
    j["options"] = {{"grasps", args.grasps}, {"cells", args.cells}, {"budget", args.budget}};
    j["cells"] = Json::array();
    for (const Cell& c : partition.cells) {
      j["cells"].push_back({{"i", IntervalJson(c.i, n)}, {"j", IntervalJson(c.j, n)}, {"c", c.c}});
    }
    j["grasps"] = Json::array();
    for (size_t r = 0; r < grasps.size(); ++r) {
      const Grasp& g = grasps[r];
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
    if (!paper && args.grasps > 0) {
      j["upper_bound"] = plan.upper_bound;
      j["boxes"] = plan.nodes;
    }
    j["timings_us"] = {{"partition", RoundMicros(plan.timings.partition)},
                       {"regions", RoundMicros(plan.timings.regions)},
                       {"arcs", RoundMicros(plan.timings.arcs)},
                       {"total", RoundMicros(plan.timings.total)}};
    files.emplace_back(args.json_path, DumpJson(j));
  }
  WriteAll(std::move(files));
  if (args.json_path != "-") std::cout << table.str() << std::flush;
}

}  // namespace

void RegisterPlan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app.add_subcommand("plan", "T_pn partition and certified independent regions (paper, Algorithms 1 and 2)");
  cmd->add_option("--object", args->object_path, "object CSV (x,y or x,y,theta)")->required();
  cmd->add_option("--mu", args->mu_text, "friction coefficient, > 0")->required();
  cmd->add_option("--method", args->method, "planner: optimal (default; largest certified regions) or paper (Algorithm 2)")
      ->check(CLI::IsMember(RegionPlannerNames()));
  cmd->add_option("--grasps", args->grasps, "grasps to return, best first (default 3; 0: T_pn only)")
      ->check(NonNegativeInteger());
  cmd->add_option("--cells", args->cells, "paper: cells of maximum C that Algorithm 2 is applied to (default 8)")
      ->check(PositiveInteger());
  cmd->add_option("--min-quality", args->min_quality,
                  "every triple of a grasp has a Ferrari-Canny quality >= Q (default 0: plain force closure)")
      ->check(NonNegativeReal());
  cmd->add_option("--budget", args->budget,
                  "optimal: block triples the search may decide before it returns its best with a gap (default " +
                      std::to_string(PlannerOptions{}.node_budget) + "; 0: no limit)")
      ->check(NonNegativeInteger());
  cmd->add_option("--threads", args->threads,
                  "workers: each grasp's arc certificate runs beside the search for the next (default 0: every "
                  "core; the plan is the same for every value)")
      ->check(NonNegativeInteger());
  cmd->add_option("--json", args->json_path, "write the result as JSON to PATH ('-' = stdout, table suppressed)");
  cmd->add_option("--svg", args->svg_dir, "write the figures ppn.svg, tpn.svg and regions-R.svg to DIR");
  cmd->callback([args] { RunPlan(*args); });
}

}  // namespace trigrasp::cli
