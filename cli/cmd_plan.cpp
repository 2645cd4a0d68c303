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
#include "trigrasp/planner/svg.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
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
  int grasps = 3;
  int cells = 8;
  std::string json_path;
  std::string svg_dir;
};

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

double MicrosSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// Rounded to a nanosecond so the JSON carries no meaningless digits.
double RoundMicros(double us) { return std::round(us * 1000.0) / 1000.0; }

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

std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

struct StageTimes {
  double partition_us = 0.0;      // ComputePartition.
  double algorithm2_us = 0.0;     // GrowRegions on every tried cell.
  double certification_us = 0.0;  // CertifyGraspByBoxes on every candidate.
  double regions_us = 0.0;        // FindIndependentRegions as a whole.
  int cells_tried = 0;
  int runs = 0;                   // Repetitions the times are the best of.
};

// The cells FindIndependentRegions works on (its documented order: maximum
// C, longest shortest edge first, at most max_cells), so that Algorithm 2
// and the certification can be timed apart. Results come from the library.
std::vector<int> CellsTried(const Partition& partition, int max_cells) {
  int max_c = 0;
  for (const Cell& c : partition.cells) max_c = std::max(max_c, c.c);
  std::vector<int> order;
  if (max_c == 0) return order;
  for (size_t x = 0; x < partition.cells.size(); ++x)
    if (partition.cells[x].c == max_c) order.push_back(static_cast<int>(x));
  auto shortest_edge = [&](int x) {
    const Cell& c = partition.cells[static_cast<size_t>(x)];
    return std::min(c.i.count, c.j.count);
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return shortest_edge(a) > shortest_edge(b); });
  if (static_cast<int>(order.size()) > max_cells) order.resize(static_cast<size_t>(max_cells));
  return order;
}

// Each stage timed alone, best of up to five runs within about 50 ms, so
// that one descheduling on a shared machine does not decide the number.
StageTimes MeasureStages(const Object& object, double mu, const RegionOptions& options) {
  StageTimes best;
  const auto budget_start = Clock::now();
  for (int run = 0; run < 5; ++run) {
    StageTimes t;
    const auto p0 = Clock::now();
    const Partition partition = ComputePartition(object, mu);
    t.partition_us = MicrosSince(p0);
    const auto r0 = Clock::now();
    const std::vector<Grasp> grasps = FindIndependentRegions(object, mu, partition, options);
    t.regions_us = MicrosSince(r0);
    const std::vector<int> cells = CellsTried(partition, options.max_cells);
    t.cells_tried = static_cast<int>(cells.size());
    std::vector<Grasp> candidates;
    const auto a0 = Clock::now();
    for (int x : cells) candidates.push_back(GrowRegions(object, mu, partition, x));
    t.algorithm2_us = MicrosSince(a0);
    const auto c0 = Clock::now();
    for (Grasp& g : candidates) CertifyGraspByBoxes(object, mu, g);
    t.certification_us = MicrosSince(c0);
    if (run == 0) {
      best = t;
    } else {
      best.partition_us = std::min(best.partition_us, t.partition_us);
      best.algorithm2_us = std::min(best.algorithm2_us, t.algorithm2_us);
      best.certification_us = std::min(best.certification_us, t.certification_us);
      best.regions_us = std::min(best.regions_us, t.regions_us);
    }
    best.runs = run + 1;
    if (MicrosSince(budget_start) > 50e3) break;
  }
  return best;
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

  RegionOptions options;
  options.max_grasps = args.grasps;
  options.max_cells = args.cells;
  const Partition partition = ComputePartition(object, mu);
  const std::vector<Grasp> grasps = FindIndependentRegions(object, mu, partition, options);
  const StageTimes t = MeasureStages(object, mu, options);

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
        << " (phi = " << Fixed(partition.phi * 180.0 / std::numbers::pi, 3) << " deg)\n";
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

  table << "\nIndependent regions (Algorithm 2 on " << t.cells_tried << " of these cells, best first)\n";
  table << "  " << Pad("grasp", 5, true) << "  " << Pad("cell", 4, true) << "  " << Pad("I", 11) << Pad("J", 11)
        << Pad("K", 11) << Pad("shortest", 8, true) << "  " << Pad("verified", 9) << Pad("triples", 9, true)
        << Pad("exact tests", 13, true) << "\n";
  for (size_t r = 0; r < grasps.size(); ++r) {
    const Grasp& g = grasps[r];
    table << "  " << Pad(std::to_string(r + 1), 5, true) << "  "
          << Pad(std::to_string(table_number(g.cell_index)), 4, true) << "  " << Pad(FormatInterval(g.I, n), 11)
          << Pad(FormatInterval(g.J, n), 11) << Pad(FormatInterval(g.K, n), 11)
          << Pad(std::to_string(g.min_region), 8, true) << "  " << Pad(g.verified ? "yes" : "no", 9)
          << Pad(std::to_string(g.checked_triples), 9, true) << Pad(std::to_string(g.exact_tests), 13, true) << "\n";
  }
  if (grasps.empty()) {
    table << "  (none found)\n";
  } else {
    const Grasp& g = grasps.front();
    table << "Best: I = " << FormatInterval(g.I, n) << ", J = " << FormatInterval(g.J, n)
          << ", K = " << FormatInterval(g.K, n) << " (shortest region " << g.min_region << " samples, "
          << (g.verified ? "verified" : "not verified") << ")\n";
  }

  table << "\nTiming (microseconds, best of " << t.runs << " runs)\n";
  auto time_row = [&](const std::string& what, double us) {
    table << "  " << Pad(what, 34) << Pad(Fixed(us, 1), 10, true) << "\n";
  };
  time_row("partition (Algorithm 1, T_pn)", t.partition_us);
  time_row("Algorithm 2 (" + std::to_string(t.cells_tried) + " cells)", t.algorithm2_us);
  time_row("certification (all triples, boxes)", t.certification_us);
  time_row("FindIndependentRegions (both)", t.regions_us);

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
      const std::string title = "Independent regions, grasp " + std::to_string(r + 1) + " (cell " +
                                std::to_string(table_number(grasps[r].cell_index)) + "): " + head.str();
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
    j["options"] = {{"grasps", args.grasps}, {"cells", args.cells}};
    j["cells"] = Json::array();
    for (const Cell& c : partition.cells) {
      j["cells"].push_back({{"i", IntervalJson(c.i, n)}, {"j", IntervalJson(c.j, n)}, {"c", c.c}});
    }
    j["cells_tried"] = t.cells_tried;
    j["grasps"] = Json::array();
    for (size_t r = 0; r < grasps.size(); ++r) {
      const Grasp& g = grasps[r];
      const Cell& c = partition.cells[static_cast<size_t>(g.cell_index)];
      j["grasps"].push_back({{"rank", r + 1},
                             {"I", IntervalJson(g.I, n)},
                             {"J", IntervalJson(g.J, n)},
                             {"K", IntervalJson(g.K, n)},
                             {"sizes", {g.I.count, g.J.count, g.K.count}},
                             {"min_region", g.min_region},
                             {"cell", {{"i", IntervalJson(c.i, n)}, {"j", IntervalJson(c.j, n)}, {"c", c.c}}},
                             {"verified", g.verified},
                             {"checked_triples", g.checked_triples},
                             {"exact_tests", g.exact_tests}});
    }
    j["timings_us"] = {{"partition", RoundMicros(t.partition_us)},
                       {"algorithm2", RoundMicros(t.algorithm2_us)},
                       {"certification", RoundMicros(t.certification_us)},
                       {"find_independent_regions", RoundMicros(t.regions_us)},
                       {"best_of_runs", t.runs}};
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
  cmd->add_option("--grasps", args->grasps, "grasps to return, best first (default 3)")->check(CLI::PositiveNumber);
  cmd->add_option("--cells", args->cells, "cells of maximum C that Algorithm 2 is applied to (default 8)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--json", args->json_path, "write the result as JSON to PATH ('-' = stdout, table suppressed)");
  cmd->add_option("--svg", args->svg_dir, "write the figures ppn.svg, tpn.svg and regions-R.svg to DIR");
  cmd->callback([args] { RunPlan(*args); });
}

}  // namespace trigrasp::cli
