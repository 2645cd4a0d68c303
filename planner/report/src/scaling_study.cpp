#include "trigrasp/planner_report/scaling_study.hpp"

#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/region_oracle.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/plot.hpp"
#include "trigrasp/support/svg_writer.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#ifndef TRIGRASP_BUILD_FLAGS
#define TRIGRASP_BUILD_FLAGS "unknown"
#endif

namespace trigrasp {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs the stage until min_time of its reported time (StageSeconds) is
// spent (at least once, at most 50 times) and keeps the fastest run.
ScalingTiming Measure(const std::string& object_name, const std::string& stage, const Object& object,
                      const std::string& csv_path, double mu, double min_time) {
  ScalingTiming t{object_name, stage, object.size(), 1e300, 1e300, 0, ""};
  const bool every_core = StageUsesEveryCore(stage);
  auto cpu = [&] { return every_core ? ProcessCpuSeconds() : ThreadCpuSeconds(); };
  double spent = 0.0;
  while (t.repeats == 0 || (spent < min_time && t.repeats < 50)) {
    const double c0 = cpu(), w0 = WallSeconds();
    t.note = RunScalingStage(stage, object, csv_path, mu);
    ScalingTiming run = t;
    run.cpu_s = cpu() - c0;
    run.wall_s = WallSeconds() - w0;
    t.cpu_s = std::min(t.cpu_s, run.cpu_s);
    t.wall_s = std::min(t.wall_s, run.wall_s);
    spent += StageSeconds(run);
    ++t.repeats;
  }
  return t;
}

using Series = std::vector<std::pair<std::string, std::string>>;

// A log-log plot of CPU time against N, one polyline per (object, stage).
std::string MakeSvg(const std::vector<ScalingTiming>& all, const Series& series,
                    const std::map<std::string, ScalingFit>& fits) {
  const double W = 880, H = 560, left = 80, right = 250, top = 40, bottom = 60;
  double nmin = 1e300, nmax = 0, tmin = 1e300, tmax = 0;
  for (const auto& t : all) {
    nmin = std::min(nmin, static_cast<double>(t.n));
    nmax = std::max(nmax, static_cast<double>(t.n));
    tmin = std::min(tmin, std::max(StageSeconds(t), 1e-7));
    tmax = std::max(tmax, StageSeconds(t));
  }
  const double lx0 = std::floor(std::log10(nmin)), lx1 = std::ceil(std::log10(nmax));
  const double ly0 = std::floor(std::log10(tmin)), ly1 = std::ceil(std::log10(tmax));
  const PlotArea area{.left = left,
                      .top = top,
                      .width = W - left - right,
                      .height = H - top - bottom,
                      .x_min = lx0,
                      .x_max = lx1,
                      .y_min = ly0,
                      .y_max = ly1,
                      .x_log = true,
                      .y_log = true};
  auto X = [&](double n) { return area.X(n); };
  auto Y = [&](double s) { return area.Y(std::max(s, 1e-7)); };
  // Numbers as an ostream writes them (six significant digits).
  SvgWriter o([](double v) { return Significant(v, 6); });
  BeginPlotPage(o, W, H, false);
  o.Text(left, 24, "trigrasp scaling: time against N (log-log; CPU of one thread, plan: wall on every core)",
         "font-size=\"15\"");
  for (double e = lx0; e <= lx1; e += 1) {
    const double x = X(std::pow(10, e));
    o.Line(x, top, x, H - bottom, "stroke=\"#ddd\"");
    o.Text(x, H - bottom + 18, "1e" + o.Num(e), "text-anchor=\"middle\"");
  }
  for (double e = ly0; e <= ly1; e += 1) {
    const double y = Y(std::pow(10, e));
    DrawHorizontalGrid(o, area, y, "1e" + o.Num(e) + " s", "#ddd");
  }
  DrawPlotFrame(o, area);
  o.Text((left + W - right) / 2, H - 18, "N (samples)", "text-anchor=\"middle\"");
  int idx = 0;
  for (const auto& [object, stage] : series) {
    const std::string& col = PaletteColor(Palette::kSeries, static_cast<size_t>(idx));
    const std::string dash_array = object != "ellipse" ? "6,3" : "";
    const std::string dash = dash_array.empty() ? "" : " stroke-dasharray=\"" + dash_array + "\"";
    std::string pts;
    for (const auto& t : all) {
      if (t.object != object || t.stage != stage) continue;
      pts += o.Num(X(t.n)) + "," + o.Num(Y(StageSeconds(t))) + " ";
      o.Circle(X(t.n), Y(StageSeconds(t)), "r=\"3\" fill=\"" + col + "\"");
    }
    o.Element("polyline", {{"points", pts}}, "fill=\"none\" stroke=\"" + col + "\" stroke-width=\"1.8\"" + dash);
    const double ly = top + 16 + 20 * idx;
    const auto it = fits.find(object + "/" + stage);
    std::string label = object + " " + stage;
    if (it != fits.end() && std::isfinite(it->second.exponent)) label += " (N^" + Fixed(it->second.exponent, 2) + ")";
    DrawLegendEntry(o, W - right + 12, W - right + 40, ly, col, dash_array, label);
    ++idx;
  }
  o.Close("svg");
  return o.str();
}

}  // namespace

const std::vector<std::string>& ScalingObjects() {
  static const std::vector<std::string> objects{"ellipse", "irregular"};
  return objects;
}

const std::vector<std::string>& ScalingStages() {
  static const std::vector<std::string> stages{"read", "tpn", "read+tpn", "paper", "optimal", "plan", "brute"};
  return stages;
}

bool StageUsesEveryCore(const std::string& stage) { return stage == "plan"; }

double StageSeconds(const ScalingTiming& t) { return StageUsesEveryCore(t.stage) ? t.wall_s : t.cpu_s; }

std::vector<int> ScalingSizes(int max_n) {
  std::vector<int> out;
  for (int n : {40, 100, 223, 400, 1000, 2000, 5000, 10000, 20000, 50000, 100000, 200000, 500000, 1000000}) {
    if (n <= max_n) out.push_back(n);
  }
  return out;
}

Object MakeScalingObject(const std::string& name, int n) {
  if (name == "ellipse") return MakeEllipse(n, 1, 2);
  if (name == "irregular") return MakeIrregular(n);
  throw InputError("scaling: unknown object '" + name + "' (ellipse or irregular)");
}

std::string RunScalingStage(const std::string& stage, const Object& o, const std::string& csv_path, double mu) {
  if (stage == "read") return std::to_string(ReadObjectCsv(csv_path).size()) + " points";
  if (stage == "tpn") {
    const Partition p = ComputePartition(o, mu);
    return std::to_string(p.runs.size()) + " runs, " + std::to_string(p.cells.size()) + " cells";
  }
  if (stage == "read+tpn") {
    const Object r = ReadObjectCsv(csv_path);
    return std::to_string(ComputePartition(r, mu).cells.size()) + " cells";
  }
  if (stage == "paper") {
    const Partition part = ComputePartition(o, mu);
    const auto grasps = FindIndependentRegions(o, mu, part);
    long long exact = 0, proven = 0;
    for (const auto& g : grasps) exact += g.exact_tests, proven += g.checked_triples;
    return std::to_string(grasps.size()) + " grasps, best min region " +
           (grasps.empty() ? std::string("-") : std::to_string(grasps[0].min_region)) + ", " + std::to_string(proven) +
           " triples certified with " + std::to_string(exact) + " exact tests";
  }
  if (stage == "optimal" || stage == "plan") {
    // What `plan` does: read the file, plan 3 grasps, certify their arcs; on
    // one thread, or on every core as `plan` does by default.
    const Object r = ReadObjectCsv(csv_path);
    PlannerOptions options;
    options.threads = StageUsesEveryCore(stage) ? 0 : 1;
    const Plan plan = MakeRegionPlanner("optimal")->Run(r, mu, options);
    if (plan.grasps.empty()) return "no grasp";
    const IndependentRegions& g = plan.grasps[0];
    const double arc = std::min({g.arcs[0].length, g.arcs[1].length, g.arcs[2].length});
    return "best min region " + std::to_string(g.min_region) + ", upper bound " + std::to_string(plan.upper_bound) +
           " (gap " + std::to_string(plan.upper_bound - g.min_region) + "), shortest certified arc " +
           (g.arcs_certified ? Fixed(arc, 2) : std::string("none"));
  }
  if (stage == "brute") {
    const GraspPredicate pred(o, mu);
    const RegionOptimum opt = BruteForceOptimalRegions(o.size(), [&](int i, int j, int k) { return pred(i, j, k); });
    return "optimum min region " + std::to_string(opt.min_region);
  }
  throw InputError("scaling: unknown stage '" + stage + "'");
}

ScalingFit FitScalingExponent(const std::vector<ScalingTiming>& all, const std::string& object,
                              const std::string& stage) {
  std::vector<std::pair<double, double>> xy;
  ScalingFit f;
  for (const auto& t : all) {
    if (t.object != object || t.stage != stage || StageSeconds(t) < 5e-5) continue;
    xy.emplace_back(std::log(static_cast<double>(t.n)), std::log(StageSeconds(t)));
    f.n_min = f.points == 0 ? t.n : std::min(f.n_min, t.n);
    f.n_max = std::max(f.n_max, t.n);
    ++f.points;
  }
  if (xy.size() < 2) return f;
  double mx = 0, my = 0;
  for (auto [x, y] : xy) mx += x, my += y;
  mx /= static_cast<double>(xy.size());
  my /= static_cast<double>(xy.size());
  double sxx = 0, sxy = 0;
  for (auto [x, y] : xy) sxx += (x - mx) * (x - mx), sxy += (x - mx) * (y - my);
  if (sxx > 0) f.exponent = sxy / sxx;
  return f;
}

ScalingResult RunScalingStudy(const ScalingOptions& args, const StudyControl& control) {
  if (!(args.mu > 0) || !std::isfinite(args.mu))
    throw InputError("--mu must be finite and > 0, got " + std::to_string(args.mu));
  if (args.max_n < 40) throw InputError("--max-n must be >= 40, got " + std::to_string(args.max_n));
  const std::string tmp_csv = args.scratch_csv.empty() ? ".scaling-object.csv" : args.scratch_csv;
  auto log = [&](const std::string& line) {
    if (control.log) control.log(line);
  };
  ScalingResult result;
  std::vector<ScalingTiming>& all = result.timings;
  const std::vector<int> sizes = ScalingSizes(args.max_n);
  result.sizes_total = static_cast<long long>(ScalingObjects().size() * sizes.size());
  double work_total = 0.0;
  for (int n : sizes) work_total += static_cast<double>(ScalingObjects().size()) * n;
  double work_done = 0.0;
  for (const std::string& name : ScalingObjects()) {
    // The planners stop at the first size whose run is predicted beyond the
    // budget: the last time scaled by the growth between the last two sizes
    // (the local exponent, at least 1; before two sizes the paper's
    // Algorithm 2 is taken to grow as N^3 in the region length, the optimal
    // planner as N^2).
    struct Planner {
      std::string stage;
      double exponent;
      double last = 0.0;
      int last_n = 0;
      bool on = true;
    };
    std::array<Planner, 3> planners{Planner{"paper", 3.0}, Planner{"optimal", 2.0}, Planner{"plan", 2.0}};
    for (int n : sizes) {
      if (control.stop != nullptr && control.stop->load()) break;
      const Object o = MakeScalingObject(name, n);
      log("scaling: " + name + " N = " + std::to_string(n));
      if (control.progress) control.progress(result.sizes_done, result.sizes_total, work_done, work_total);
      WriteFileAtomic(tmp_csv, FormatObjectCsv(o));
      all.push_back(Measure(name, "read", o, tmp_csv, args.mu, args.min_time_s));
      all.push_back(Measure(name, "tpn", o, tmp_csv, args.mu, args.min_time_s));
      all.push_back(Measure(name, "read+tpn", o, tmp_csv, args.mu, 0.0));
      for (Planner& p : planners) {
        if (p.on && p.last_n > 0) {
          const double predicted = p.last * std::pow(static_cast<double>(n) / p.last_n, p.exponent);
          if (predicted > args.plan_budget_s) {
            p.on = false;
            std::ostringstream line;
            line << "scaling: " << p.stage << " on " << name << " stops before N = " << n << " (predicted " << predicted
                 << " s)";
            log(line.str());
          }
        }
        if (!p.on) continue;
        const ScalingTiming t = Measure(name, p.stage, o, tmp_csv, args.mu, args.min_time_s);
        if (p.last_n > 0 && p.last > 0.0 && StageSeconds(t) > 0.0) {
          p.exponent = std::max(1.0, std::log(StageSeconds(t) / p.last) / std::log(static_cast<double>(n) / p.last_n));
        }
        p.last = StageSeconds(t);
        p.last_n = n;
        all.push_back(t);
      }
      if (n <= args.brute_max_n) all.push_back(Measure(name, "brute", o, tmp_csv, args.mu, args.min_time_s));
      ++result.sizes_done;
      work_done += n;
    }
  }
  std::error_code ec;
  std::filesystem::remove(tmp_csv, ec);
  return result;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  int cores = 0;
  std::string model = "unknown";
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      ++cores;
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
    }
  }
  return model + " (" + std::to_string(cores) + " logical CPUs)";
}

std::vector<std::pair<std::string, std::string>> ScalingFiles::InFolder(const std::string& dir) const {
  const std::filesystem::path out(dir);
  return {{(out / "scaling.csv").string(), csv},
          {(out / "scaling.json").string(), json},
          {(out / "scaling.md").string(), md},
          {(out / "scaling.svg").string(), svg}};
}

std::string InterruptedScalingNote(const ScalingResult& result, const std::string& out_dir) {
  return std::to_string(result.sizes_done) + " of " + std::to_string(result.sizes_total) +
         " sizes measured, written to " + out_dir +
         "/scaling.md (marked partial), scaling.csv, scaling.json and scaling.svg";
}

ScalingFiles RenderScalingStudy(const ScalingResult& result, const ScalingOptions& args, const std::string& out_dir) {
  const std::vector<ScalingTiming>& all = result.timings;
  const std::vector<std::string>& objects = ScalingObjects();
  const std::vector<std::string>& stages = ScalingStages();
  const bool interrupted = result.interrupted();
  const std::string partial = interrupted ? "Interrupted: partial, " + std::to_string(result.sizes_done) + " of " +
                                                std::to_string(result.sizes_total) + " sizes measured."
                                          : "";
  Series series;
  std::map<std::string, ScalingFit> fits;
  for (const auto& o : objects) {
    for (const auto& s : stages) {
      series.emplace_back(o, s);
      fits[o + "/" + s] = FitScalingExponent(all, o, s);
    }
  }
  const std::string cpu = CpuModel();
  const std::string compiler = std::string("GCC ") + __VERSION__;
  const std::string flags = TRIGRASP_BUILD_FLAGS;
  ScalingFiles files;

  std::ostringstream csv;
  csv << "# trigrasp scaling, mu = " << args.mu << "; CPU: " << cpu << "; compiler: " << compiler
      << "; flags: " << flags << (interrupted ? "; " + partial : "") << "\n";
  csv << "object,stage,n,cpu_s,wall_s,repeats,note\n";
  for (const auto& t : all) {
    csv << t.object << "," << t.stage << "," << t.n << "," << Printf("%.6g", t.cpu_s) << "," << Printf("%.6g", t.wall_s)
        << "," << t.repeats << ",\"" << t.note << "\"\n";
  }
  files.csv = csv.str();

  nlohmann::json j;
  j["context"] = {{"cpu", cpu},
                  {"compiler", compiler},
                  {"flags", flags},
                  {"mu", args.mu},
                  {"hardware_threads", std::thread::hardware_concurrency()},
                  {"timing",
                   "fastest of repeats: CPU time of the calling thread (cpu_s; plan: of every thread) and wall time "
                   "of the same run; the time reported is cpu_s, for plan wall_s"}};
  j["interrupted"] = interrupted;
  for (const auto& t : all) {
    j["timings"].push_back({{"object", t.object},
                            {"stage", t.stage},
                            {"n", t.n},
                            {"cpu_s", t.cpu_s},
                            {"wall_s", t.wall_s},
                            {"repeats", t.repeats},
                            {"note", t.note}});
  }
  for (const auto& [key, f] : fits) {
    j["fits"][key] = {{"exponent", std::isfinite(f.exponent) ? nlohmann::json(f.exponent) : nlohmann::json()},
                      {"points", f.points},
                      {"n_min", f.n_min},
                      {"n_max", f.n_max}};
  }
  files.json = j.dump(2) + "\n";

  std::ostringstream md;
  md << "# Scaling study (`trigrasp scaling`)\n\n"
     << "CPU: " << cpu << "  \nCompiler: " << compiler << "  \nFlags: `" << flags << "`  \nmu = " << args.mu
     << "; each entry the fastest of repeated runs: CPU time of one thread, except `plan`, the wall time on every "
        "core (both times of every run in scaling.csv).\n\n"
     << (interrupted ? "**" + partial + "**\n\n" : "")
     << "Objects: `ellipse` = MakeEllipse(N, 1, 2) with exact normals; `irregular` = the concave radial curve "
        "r(t) = 1 + 0.25 cos(3t + 0.4) + 0.08 cos(5t + 1.3), x = r cos t, y = 1.2 r sin t, normals estimated.\n"
     << "Stages: `read` = ReadObjectCsv of the object written as CSV (parsing and validation); `tpn` = "
        "ComputePartition; `read+tpn` = both, once; `paper` = ComputePartition + FindIndependentRegions "
        "(Algorithm 2 on up to 8 cells, box certification); `optimal` = what `plan` does, on one thread: "
        "ReadObjectCsv, "
        "the optimal planner for 3 grasps and their certified arcs; `plan` = the same as `plan` runs it by default, "
        "on every core (wall time; the same grasps); `brute` = the brute-force optimum "
        "(BruteForceOptimalRegions: every triple by the exact test, then every box by prefix sums; at most N = 400). "
        "`optimal / brute` beyond the measured brute force uses its fitted exponent (marked ~).\n\n";
  TextTable fit_table;
  fit_table.header = {"object", "stage", "exponent", "points", "N range"};
  fit_table.align = "-----";
  fit_table.rule = TextTable::Rule::kCompact;
  for (const auto& o : objects) {
    for (const auto& s : stages) {
      const ScalingFit& f = fits[o + "/" + s];
      fit_table.rows.push_back({o, s, std::isfinite(f.exponent) ? Printf("%.2f", f.exponent) : "-",
                                std::to_string(f.points), std::to_string(f.n_min) + " - " + std::to_string(f.n_max)});
    }
  }
  md << "## Fitted exponents (least squares of log t on log N, points above 50 us)\n\n" << MarkdownTable(fit_table);
  TextTable times;
  times.header = {"object", "N"};
  times.header.insert(times.header.end(), stages.begin(), stages.end());
  times.header.push_back("optimal / brute");
  times.align.assign(times.header.size(), '-');
  times.rule = TextTable::Rule::kCompact;
  for (const auto& o : objects) {
    for (int n : ScalingSizes(args.max_n)) {
      std::vector<std::string> row = {o, std::to_string(n)};
      double optimal = 0, brute = 0;
      for (const auto& s : stages) {
        std::string cell = "-";
        for (const auto& t : all) {
          if (t.object == o && t.stage == s && t.n == n) {
            cell = Printf("%.4g", StageSeconds(t) * 1e3);
            if (s == "optimal") optimal = t.cpu_s;
            if (s == "brute") brute = t.cpu_s;
          }
        }
        row.push_back(cell);
      }
      std::string ratio = "-";
      if (optimal > 0 && brute > 0) {
        ratio = Printf("%.1fx faster", brute / optimal);
      } else if (optimal > 0) {
        // Brute force beyond its largest measured size, by its fitted exponent.
        const ScalingFit& f = fits[o + "/brute"];
        double t_max = 0.0;
        for (const auto& t : all)
          if (t.object == o && t.stage == "brute" && t.n == f.n_max) t_max = t.cpu_s;
        if (std::isfinite(f.exponent) && t_max > 0)
          ratio = Printf("~%.0fx faster", t_max * std::pow(static_cast<double>(n) / f.n_max, f.exponent) / optimal);
      }
      row.push_back(ratio);
      times.rows.push_back(row);
    }
  }
  md << "## Times (ms; CPU of one thread, `plan` wall on every core)\n\n" << MarkdownTable(times);
  md << "## Notes\n\n";
  for (const auto& t : all) {
    if (t.stage == "tpn" || t.stage == "paper" || t.stage == "optimal" || t.stage == "plan" || t.stage == "brute") {
      md << "- " << t.object << " N = " << t.n << " " << t.stage << ": " << t.note << "\n";
    }
  }
  md << "\nPlot: scaling.svg. Regenerate with `trigrasp scaling --out " << out_dir << "`.\n";
  files.md = md.str();
  files.svg = MakeSvg(all, series, fits);
  return files;
}

}  // namespace trigrasp
