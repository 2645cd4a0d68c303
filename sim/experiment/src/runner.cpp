#include "trigrasp/experiment/runner.hpp"

#include "json_text.hpp"
#include "trials_csv.hpp"

#include "trigrasp/experiment/fault.hpp"
#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/trial_metrics.hpp"
#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/folder_lock.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/progress.hpp"
#include "trigrasp/planner/svg.hpp"
#include "trigrasp/planner/text.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim/validation.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cerrno>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

namespace trigrasp::experiment {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// 2: trial rows carry the metric columns (trials_csv.hpp), so rows of
// format 1 are never resumed beside them.
constexpr const char* kFormatVersion = "trigrasp-experiment-2";

// The plans of every object (outer) and mu (inner).
using Plans = std::vector<std::vector<ObjectPlan>>;

json ProtocolJson(const sim::ProtocolParams& p) {
  json j;
  // The magnitude is an axis of the matrix, recorded there.
  sim::ForEachProtocolField(p, [&](const std::string& name, const auto& value) {
    if (name != "magnitude") j[name] = value;
  });
  j["units"] = "engine units: the object is scaled to diameter 2, density 1; displacement threshold in engine units";
  return j;
}

// What a cell's contacts take from the plans: the certified arcs of the
// grasp a regions or centres arm places fingers on, the best triple of
// best_quality; nothing for random_fc (its triples come from the object and
// mu alone). Part of the fingerprint, so a cell planned by other planner
// code is run again, never resumed beside a planning.json it does not match.
json CellPlan(const ExperimentSpec& spec, const Plans& plans, const MatrixCell& c) {
  const ObjectPlan& plan = plans[static_cast<size_t>(c.object)][static_cast<size_t>(c.mu)];
  const Arm& arm = spec.methods[static_cast<size_t>(c.method)];
  switch (arm.method) {
    case Method::kRegions:
    case Method::kCentres: {
      const IndependentRegions* g = BestPlaceableGrasp(plan.For(arm.planner).grasps);
      if (!g) return "none";
      json arcs = json::array();
      for (const PositionArc& a : g->arcs) arcs.push_back({Printf("%.17g", a.begin), Printf("%.17g", a.length)});
      return arcs;
    }
    case Method::kBestQuality:
      if (!plan.best) return "none";
      return {plan.best->samples[0], plan.best->samples[1], plan.best->samples[2]};
    case Method::kRandomFc: break;
  }
  return nullptr;
}

std::string Fingerprint(const ExperimentSpec& spec, const TrialBackend& backend, const Plans& plans,
                        const MatrixCell& c) {
  json f;
  f["format"] = kFormatVersion;
  f["backend"] = backend.name;
  f["engine"] = backend.engines[static_cast<size_t>(c.engine)];
  f["seed"] = spec.seed;
  f["trials"] = spec.trials;
  f["protocol"] = ProtocolJson(spec.protocol);
  f["planner"] = {spec.max_grasps, spec.max_cells, spec.random_fc_draws, spec.planner, spec.min_quality};
  f["object"] = Hex64(Fnv1a64(FormatObjectCsv(spec.objects[static_cast<size_t>(c.object)].object)));
  f["cell"] = CellId(spec, c);
  if (json plan = CellPlan(spec, plans, c); !plan.is_null()) f["plan"] = plan;
  // How a regions arm aims: cells aimed by another rule are run again.
  if (spec.methods[static_cast<size_t>(c.method)].method == Method::kRegions) {
    f["aim"] = sim::AimRuleText(SpecFingerRest(spec));
  }
  return "# fingerprint=" + Hex64(Fnv1a64(f.dump())) + "\n";
}

// experiment.json but the cells: what the spec and the back end set, known
// before planning.
json SpecJson(const ExperimentSpec& spec, const TrialBackend& backend) {
  json j;
  j["format"] = kFormatVersion;
  j["experiment"] = spec.name;
  j["spec_file"] = fs::path(spec.source).filename().string();
  j["seed"] = spec.seed;
  j["trials_per_cell"] = spec.trials;
  j["seeds"] =
      "trial seed = sim::TrialSeed(seed, FNV-1a-64(\"object|mu|method|position_error\"), trial - 1); the same "
      "contacts for every magnitude and engine";
  j["position_error"] =
      "every method: each contact aimed as the method says (regions: " + sim::AimRuleText(SpecFingerRest(spec)) +
      "), then moved by an arc length uniform in [-e P, e P], P the perimeter";
  j["backend"] = backend.name;
  json objs = json::array();
  for (const auto& o : spec.objects) {
    json jo;
    jo["name"] = o.name;
    jo["file"] = o.file;
    if (o.silhouette_points > 0) jo["silhouette_points"] = o.silhouette_points;
    jo["samples"] = o.object.size();
    jo["csv_fnv1a"] = Hex64(Fnv1a64(FormatObjectCsv(o.object)));
    if (!o.paper_label.empty()) jo["paper"] = o.paper_label;
    if (!o.paper_same_object) jo["paper_same_object"] = false;
    json pub = json::array();
    for (const auto& p : o.published) {
      pub.push_back(
          {{"cell_i", p.cell_i}, {"cell_j", p.cell_j}, {"I", p.I}, {"J", p.J}, {"K", p.K}, {"shortest", p.shortest}});
    }
    jo["published"] = pub;
    objs.push_back(jo);
  }
  j["objects"] = objs;
  json m;
  m["mu"] = spec.mu;
  json methods = json::array(), arms = json::array();
  for (const Arm& a : spec.methods) {
    methods.push_back(a.name);
    json arm = {{"name", a.name}, {"method", MethodName(a.method)}};
    if (!a.planner.empty()) arm["planner"] = a.planner;
    arms.push_back(arm);
  }
  m["methods"] = methods;
  m["arms"] = arms;
  m["position_error"] = spec.position_error;
  m["magnitude"] = spec.magnitude;
  m["engines"] = spec.engines;
  j["matrix"] = m;
  json engines = json::array();
  for (const auto& e : backend.engines) engines.push_back({{"name", e[0]}, {"version", e[1]}});
  j["engines"] = engines;
  j["protocol"] = ProtocolJson(spec.protocol);
  j["planner"] = {{"method", spec.planner},
                  {"planners", SpecPlanners(spec)},
                  {"min_quality", spec.min_quality},
                  {"max_grasps", spec.max_grasps},
                  {"max_cells", spec.max_cells},
                  {"random_fc_draws", spec.random_fc_draws},
                  {"quality", "Ferrari-Canny largest ball, unit primitive forces, torque / radius of gyration"}};
  j["report"] = {{"plot_magnitude", spec.plot_magnitude}, {"plot_error", spec.plot_error}};
  if (spec.planning_time) j["report"]["planning_time"] = true;
  return j;
}

// experiment.json: SpecJson and every cell with its fingerprint.
json ExperimentJson(const ExperimentSpec& spec, const TrialBackend& backend, const Plans& plans,
                    const std::vector<MatrixCell>& cells) {
  json j = SpecJson(spec, backend);
  json jc = json::array();
  for (const MatrixCell& c : cells) {
    const CellLabels l = LabelCell(spec, c);
    jc.push_back({{"id", CellId(spec, c)},
                  {"object", l.object},
                  {"mu", l.mu},
                  {"method", l.method},
                  {"position_error", l.position_error},
                  {"magnitude", l.magnitude},
                  {"engine", l.engine},
                  {"fingerprint", Fingerprint(spec, backend, plans, c).substr(14, 16)}});
  }
  j["cells"] = jc;
  return j;
}

// The lengths of three arcs (sim::MakeRegionArc) in percent of the
// perimeter, rounded to 4 significant digits.
json LengthPercent(const sim::SimObject& object, const std::array<PositionArc, 3>& arcs) {
  json out = json::array();
  for (const PositionArc& a : arcs) {
    out.push_back(
        std::stod(Printf("%.4g", 100.0 * sim::MakeRegionArc(object, a).arc_length / object.arc_engine.back())));
  }
  return out;
}

// A published region "[a, b]" or "[a]" (1-based, inclusive, wrapping when
// a > b) of an n-sample object; nullopt for any other text.
std::optional<CyclicInterval> ParsePublishedRegion(const std::string& text, int n) {
  int a = 0, b = 0;
  char close = 0;
  if (!(std::sscanf(text.c_str(), "[%d, %d%c", &a, &b, &close) == 3 && close == ']')) {
    if (!(std::sscanf(text.c_str(), "[%d%c", &a, &close) == 2 && close == ']')) return std::nullopt;
    b = a;
  }
  if (a < 1 || a > n || b < 1 || b > n) return std::nullopt;
  return CyclicInterval{a - 1, ((b - a) % n + n) % n + 1};
}

json PlanningJson(const ExperimentSpec& spec, const std::vector<sim::SimObject>& sim_objects,
                  const std::vector<std::vector<ObjectPlan>>& plans) {
  json all = json::array();
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    const Object& obj = spec.objects[o].object;
    const int n = obj.size();
    for (size_t m = 0; m < spec.mu.size(); ++m) {
      const ObjectPlan& p = plans[o][m];
      json jp;
      jp["object"] = spec.objects[o].name;
      jp["mu"] = Printf("%.6g", spec.mu[m]);
      jp["samples"] = n;
      // Every planner's grasps, [planner] method's first.
      json gs = json::array();
      for (const PlannerGrasps& pg : p.planners) {
        for (size_t r = 0; r < pg.grasps.size(); ++r) {
          const IndependentRegions& g = pg.grasps[r];
          json jg;
          jg["planner"] = pg.planner;
          jg["rank"] = r + 1;
          if (g.cell_index >= 0) {  // the paper's planner grows grasps from T_pn cells
            jg["cell_i"] = FormatCellRun(pg.grasp_cells[r].i, n);
            jg["cell_j"] = FormatCellRun(pg.grasp_cells[r].j, n);
            jg["cell_c"] = g.cell_c;
          }
          // The grasp the regions and centres arms of this planner draw from.
          if (&g == BestPlaceableGrasp(pg.grasps)) jg["placed"] = true;
          jg["I"] = FormatInterval(g.I, n);
          jg["J"] = FormatInterval(g.J, n);
          jg["K"] = FormatInterval(g.K, n);
          jg["shortest"] = g.min_region;
          // The certified arcs the fingers land on; null without them.
          jg["length_percent"] = g.arcs_certified ? LengthPercent(sim_objects[o], g.arcs) : json(nullptr);
          jg["verified"] = g.verified;
          jg["checked_triples"] = g.checked_triples;
          if (g.arcs_certified) {  // 1-based positions, as simulate --contacts reads them
            json arcs = json::array();
            for (const PositionArc& a : g.arcs) {
              arcs.push_back({std::stod(Printf("%.9g", a.begin)), std::stod(Printf("%.9g", a.end(n)))});
            }
            jg["arcs"] = arcs;
          } else {
            jg["arcs"] = nullptr;
          }
          gs.push_back(jg);
        }
      }
      jp["grasps"] = gs;
      // The paper's regions measured on this object, in the order of the
      // spec's published grasps (null where a region is not "[a, b]").
      if (!spec.objects[o].published.empty()) {
        json pub = json::array();
        for (const PublishedGrasp& pg : spec.objects[o].published) {
          const auto i = ParsePublishedRegion(pg.I, n), j = ParsePublishedRegion(pg.J, n),
                     k = ParsePublishedRegion(pg.K, n);
          // A published region of samples spans its first to its last sample.
          pub.push_back(i && j && k
                            ? LengthPercent(sim_objects[o], {SampleArc(*i, n), SampleArc(*j, n), SampleArc(*k, n)})
                            : json(nullptr));
        }
        jp["published_length_percent"] = pub;
      }
      if (p.best_computed) {
        if (p.best) {
          jp["best_quality"] = {{"samples", {p.best->samples[0] + 1, p.best->samples[1] + 1, p.best->samples[2] + 1}},
                                {"quality", std::stod(Printf("%.9g", p.best->quality))}};
        } else {
          jp["best_quality"] = nullptr;
        }
      }
      all.push_back(jp);
    }
  }
  return all;
}

// The wall times of a run (Table I's planning time): not part of the
// outputs that are the same from run to run.
const char* const kTimingFile = "timing.json";

// Table I's planning time: each planner alone (no best-quality search), the
// fastest of 3 runs, per object, mu and planner.
json PlanningTimeJson(const ExperimentSpec& spec) {
  json rows = json::array();
  for (const std::string& planner : SpecPlanners(spec)) {
    ExperimentSpec planner_only = spec;
    planner_only.planner = planner;
    planner_only.methods = {Arm{Method::kRegions, planner, "regions"}};
    for (size_t o = 0; o < spec.objects.size(); ++o) {
      for (double mu : spec.mu) {
        double fastest = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
          const auto t0 = std::chrono::steady_clock::now();
          PlanObject(planner_only, static_cast<int>(o), mu);
          fastest = std::min(fastest, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        rows.push_back(
            {{"object", spec.objects[o].name}, {"mu", Printf("%.6g", mu)}, {"planner", planner}, {"seconds", fastest}});
      }
    }
  }
  return {{"planner", spec.planner},
          {"timing", "wall time of each planner alone (no best-quality search), the fastest of 3 runs"},
          {"planning", rows}};
}

const std::string kTrialHeader = TrialCsvHeader();

std::string NoCommas(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ';';
  return s;
}

// The first six columns of a trial row, the cell's labels, with the comma
// after them.
std::string LabelColumns(const CellLabels& l) {
  return l.object + ',' + l.mu + ',' + l.method + ',' + l.position_error + ',' + l.magnitude + ',' + l.engine + ',';
}

std::string TrialRow(const CellLabels& l, int trial, std::uint64_t seed, const std::optional<std::array<double, 3>>& s,
                     const TrialOutcome& t, const std::string& metric_fields) {
  std::ostringstream r;
  r << LabelColumns(l) << trial + 1 << ',' << seed << ',';
  if (s) {
    r << Printf("%.9f", (*s)[0]) << ',' << Printf("%.9f", (*s)[1]) << ',' << Printf("%.9f", (*s)[2]) << ',';
  } else {
    r << ",,,";
  }
  if (!s) {
    r << "no_grasp,,,,,,,";
  } else if (!t.valid) {
    r << "rejected,,,,,,," << NoCommas(t.problem);
  } else {
    const sim::TrialVerdict& v = t.verdict;
    r << "ok," << (t.analytic_fc ? 1 : 0) << ',' << (v.held ? 1 : 0) << ',' << v.held_directions << ',' << v.directions
      << ',' << Printf("%.6g", v.max_displacement) << ',' << Printf("%.6g", v.max_rotation_deg) << ',';
  }
  r << metric_fields << '\n';
  return r.str();
}

// The first line of a cell file, or "" when it cannot be read.
std::string FirstLine(const std::string& text) {
  const size_t end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end + 1);
}

constexpr const char* kEndPrefix = "# end rows=";

long long CountLines(const std::string& text) {
  long long n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

std::string JoinIds(const std::vector<std::string>& ids, size_t limit = 8) {
  std::string out;
  for (size_t i = 0; i < ids.size() && i < limit; ++i) out += (i ? ", " : "") + ids[i];
  if (ids.size() > limit) out += " and " + std::to_string(ids.size() - limit) + " more";
  return out;
}

std::string ShardText(const Shard& s) { return std::to_string(s.k) + "/" + std::to_string(s.n); }

}  // namespace

std::string FormatCellFile(const std::string& fingerprint_line, const std::string& rows) {
  const std::string body = fingerprint_line + kTrialHeader + rows;
  return body + kEndPrefix + std::to_string(CountLines(rows)) + " fnv1a=" + Hex64(Fnv1a64(body)) + "\n";
}

CellCheck CheckCellFile(const std::string& path, const std::string& fingerprint_line, int trials) {
  CellCheck c;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return c;
  const std::string text = ReadFileText(path);
  if (FirstLine(text) != fingerprint_line) {
    c.status = CellCheck::Status::kOtherSpec;
    return c;
  }
  c.status = CellCheck::Status::kDamaged;
  const size_t rows_at = fingerprint_line.size() + kTrialHeader.size();
  if (text.compare(fingerprint_line.size(), rows_at - fingerprint_line.size(), kTrialHeader) != 0) {
    c.problem = "altered: the trials header differs";
    return c;
  }
  // The end line is the last line; without it the file was cut short.
  const size_t end_at = text.size() >= 2 ? text.rfind('\n', text.size() - 2) : std::string::npos;
  const size_t last = end_at == std::string::npos ? 0 : end_at + 1;
  if (last < rows_at || text.back() != '\n' ||
      text.compare(last, std::char_traits<char>::length(kEndPrefix), kEndPrefix) != 0) {
    const long long rows = CountLines(text.substr(std::min(rows_at, text.size())));
    c.problem = "truncated: " + std::to_string(rows) + " of " + std::to_string(trials) + " rows, no end line";
    return c;
  }
  const std::string body = text.substr(0, last);
  const std::string rows = body.substr(rows_at);
  const std::string expected_end =
      std::string(kEndPrefix) + std::to_string(CountLines(rows)) + " fnv1a=" + Hex64(Fnv1a64(body)) + "\n";
  if (CountLines(rows) != trials) {
    c.problem = "has " + std::to_string(CountLines(rows)) + " rows, the cell has " + std::to_string(trials) + " trials";
    return c;
  }
  if (text.substr(last) != expected_end) {
    c.problem = "altered: its rows do not match the row count and checksum of its end line";
    return c;
  }
  c.status = CellCheck::Status::kGood;
  c.rows = rows;
  return c;
}

Shard ReadShardMarker(const std::string& dir) {
  const fs::path p = fs::path(dir) / "shard.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return {};
  try {
    const json j = json::parse(ReadFileText(p.string()));
    Shard s{JsonInt(j.at("k"), "k"), JsonInt(j.at("n"), "n")};
    if (s.n < 1 || s.k < 1 || s.k > s.n) throw InputError("");
    return s;
  } catch (const std::exception&) {
    throw InputError(p.string() + ": not a shard marker (expected {\"k\": K, \"n\": N} with 1 <= K <= N)");
  }
}

TrialBackend MakeProtocolBackend(const ExperimentSpec& spec, int threads) {
  TrialBackend b;
  const Fault fault = ActiveFault();
  // A fault is part of the back end, so its cells never pass for sound ones.
  b.name = fault == Fault::kNone ? "protocol" : "protocol+fault=" + FaultName(fault);
  // Engines are created per worker so adapters need not be thread-safe.
  auto engines = std::make_shared<std::vector<std::vector<std::unique_ptr<sim::Engine>>>>();
  for (int w = 0; w < std::max(1, threads); ++w) {
    engines->emplace_back();
    for (const auto& name : spec.engines) engines->back().push_back(sim::MakeEngine(name));
  }
  for (size_t e = 0; e < spec.engines.size(); ++e) {
    const sim::EngineInfo info = (*engines)[0][e]->Info();
    b.engines.push_back({info.name, info.version});
  }
  sim::ProtocolParams base = spec.protocol;
  if (fault == Fault::kSettleHalf) base.settle_time *= 0.5;
  if (fault == Fault::kStiffnessLow) base.stiffness_per_grip *= 0.5;
  b.run = [engines, base, fault](const TrialRequest& r) {
    const sim::Engine& engine = *(*engines)[static_cast<size_t>(r.worker)][static_cast<size_t>(r.engine)];
    sim::ProtocolParams params = base;
    params.magnitude = r.magnitude * FaultScale(Fault::kMagnitudeHigh, 1.2);
    TrialOutcome out;
    sim::GraspSetup grasp;
    try {
      grasp = sim::PrepareGrasp(*r.object, r.s, r.mu, params, engine.Info().polygon_skin);
    } catch (const InputError& e) {
      out.valid = false;
      out.problem = e.what();
      return out;
    }
    if (fault == Fault::kPreloadLow)
      for (double& m : grasp.preload.magnitude) m *= FaultScale(Fault::kPreloadLow, 0.8);
    const sim::TrialResult t = sim::RunTrial(engine, *r.object, grasp, params);
    out.analytic_fc = grasp.analytic_fc;
    out.contacts = grasp.contacts;
    out.critical_mu = grasp.critical_mu;
    out.verdict = t;
    if (fault == Fault::kDirectionDropped && !t.runs.empty()) {
      // The last direction's run no longer counts (runs: undisturbed first, then the directions).
      out.verdict.held = std::all_of(t.runs.begin(), t.runs.end() - 1, [](const sim::RunOutcome& o) { return o.held; });
      out.verdict.directions = t.directions - 1;
      out.verdict.held_directions = t.held_directions - (t.runs.back().held ? 1 : 0);
    }
    return out;
  };
  return b;
}

std::vector<std::string> AssembleTrials(const std::string& dir) {
  const json meta = json::parse(ReadFileText((fs::path(dir) / "experiment.json").string()));
  const int trials = meta.at("trials_per_cell").get<int>();
  std::string out = kTrialHeader;
  std::vector<std::string> missing;
  for (const auto& c : meta.at("cells")) {
    const std::string id = c.at("id").get<std::string>();
    const fs::path p = fs::path(dir) / "cells" / (id + ".csv");
    const CellCheck check =
        CheckCellFile(p.string(), "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n", trials);
    if (check.status == CellCheck::Status::kGood) {
      out += check.rows;
    } else {
      missing.push_back(id);  // absent, left by a run of another spec, or damaged
    }
  }
  WriteFileAtomic((fs::path(dir) / "trials.csv").string(), out);
  return missing;
}

namespace {

// Where a trial row holds its 1-based trial and its seed (the schema).
constexpr size_t kTrialColumn = TrialColumn("trial"), kSeedColumn = TrialColumn("seed");
static_assert(kSeedColumn < kTrialColumns.size() && kTrialColumn < kSeedColumn);

// Why the rows of one cell (labels @p l) are not the @p trials trials of a
// run of seed @p seed: "" when trial t + 1 is row t and carries its seed
// CellTrialSeed(seed, l, t); else e.g. "the seeds of another run".
std::string RowsProblem(const std::string& rows, std::uint64_t seed, const CellLabels& l, int trials) {
  if (CountLines(rows) != trials) {
    return std::to_string(CountLines(rows)) + " rows, the cell has " + std::to_string(trials) + " trials";
  }
  std::istringstream in(rows);
  std::string line;
  for (int t = 0; std::getline(in, line); ++t) {
    const auto f = Split(line, ',');
    if (f.size() <= kSeedColumn || f[kTrialColumn] != std::to_string(t + 1)) {
      return "row " + std::to_string(t + 1) + " is not trial " + std::to_string(t + 1);
    }
    if (f[kSeedColumn] != std::to_string(CellTrialSeed(seed, l, t))) {
      return "trial " + std::to_string(t + 1) + " has the seed of another run (not of seed " + std::to_string(seed) +
             ")";
    }
  }
  return "";
}

// The labels of a cell as experiment.json lists them.
CellLabels MetaCellLabels(const json& c) {
  return {c.at("object").get<std::string>(),    c.at("mu").get<std::string>(),
          c.at("method").get<std::string>(),    c.at("position_error").get<std::string>(),
          c.at("magnitude").get<std::string>(), c.at("engine").get<std::string>()};
}

// The rows of trials.csv text by their label columns (LabelColumns), in
// order; empty when the text does not start with the trials header.
std::map<std::string, std::string> RowsByCell(const std::string& csv) {
  std::map<std::string, std::string> out;
  // A folder written before the metric columns has their header without them.
  const size_t header = csv.find('\n') + 1;
  if (csv.substr(0, header) != kTrialHeader && csv.substr(0, header) != TrialCsvHeader(kFirstMetricColumn)) return out;
  for (size_t at = header; at < csv.size();) {
    const size_t end = csv.find('\n', at);
    if (end == std::string::npos) break;
    size_t p = at;
    for (int commas = 0; p < end && commas < 6; ++p) commas += csv[p] == ',';
    out[csv.substr(at, p - at)] += csv.substr(at, end + 1 - at);
    at = end + 1;
  }
  return out;
}

// What an earlier run recorded in the folder: its experiment.json (text and
// parsed), each cell's fingerprint line (by cell id) and the rows of
// trials.csv by their label columns (LabelColumns). A run keeps the two
// files in agreement at every moment (RunExperiment), so the rows are those
// of the fingerprints beside them.
struct RecordedRun {
  std::string meta_text;  ///< experiment.json; empty when absent.
  json meta;              ///< Parsed; null when absent or not valid JSON.
  std::map<std::string, std::string> fingerprint_lines;
  std::map<std::string, std::string> rows;
};

// Read before this run rewrites experiment.json, so that a folder committed
// without cells/ (trials.csv holds every row) is resumed, not run again.
RecordedRun ReadRecordedRun(const fs::path& dir) {
  RecordedRun out;
  std::error_code ec;
  if (!fs::is_regular_file(dir / "experiment.json", ec)) return out;
  out.meta_text = ReadFileText((dir / "experiment.json").string());
  try {
    out.meta = json::parse(out.meta_text);
    for (const auto& c : out.meta.at("cells")) {
      out.fingerprint_lines[c.at("id").get<std::string>()] =
          "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n";
    }
  } catch (const std::exception&) {
    out.meta = nullptr;  // not a folder a run recorded: its cells run
    out.fingerprint_lines.clear();
    return out;
  }
  if (fs::is_regular_file(dir / "trials.csv", ec)) out.rows = RowsByCell(ReadFileText((dir / "trials.csv").string()));
  return out;
}

// The fields of experiment.json the spec sets: a folder whose fields differ
// holds another spec's results. Not the engine builds, the back end or the
// cells' fingerprints, which a rebuilt engine or changed planner code change
// for the same spec (its affected cells then run again).
constexpr std::array<const char*, 8> kSpecFields{"experiment", "seed",     "trials_per_cell", "objects",
                                                 "matrix",     "protocol", "planner",         "report"};

// "experiment 'NAME' (FILE, seed S)" of an experiment.json.
std::string SpecLabel(const json& meta) {
  if (!meta.is_object()) return "an unreadable experiment.json";
  const auto text = [&meta](const char* key) {
    return meta.contains(key) ? (meta[key].is_string() ? meta[key].get<std::string>() : meta[key].dump()) : "?";
  };
  return "experiment '" + text("experiment") + "' (" + text("spec_file") + ", seed " + text("seed") + ")";
}

// Field @p f of experiment.json as the spec sets it: the objects without
// the path they were read from (the same object read from another folder is
// the same spec). Null when absent.
json SpecField(const json& meta, const char* f) {
  if (!meta.is_object() || !meta.contains(f)) return nullptr;
  json v = meta[f];
  if (std::string(f) == "objects" && v.is_array()) {
    for (auto& o : v)
      if (o.is_object()) o.erase("file");
  }
  return v;
}

// Whether the folder holds the results of another spec than @p meta's (its
// experiment.json is of another spec, or unreadable); throws InputError
// then unless @p force, naming both specs and the fields that differ.
bool RequireSameSpec(const fs::path& dir, const RecordedRun& recorded, const json& meta, bool force) {
  if (recorded.meta_text.empty()) return false;
  std::vector<std::string> differ;
  for (const char* f : kSpecFields) {
    if (!recorded.meta.is_object() || SpecField(recorded.meta, f) != SpecField(meta, f)) differ.push_back(f);
  }
  if (differ.empty()) return false;
  if (force) return true;
  std::string fields;
  for (size_t i = 0; i < differ.size(); ++i) fields += (i ? ", " : "") + differ[i];
  throw InputError(dir.string() + " holds the results of " + SpecLabel(recorded.meta) + ", not of this run's " +
                   SpecLabel(meta) + " (they differ in " + fields +
                   "); pass --force to replace them, or choose another --out");
}

// --force on a folder of another spec: removes every file but the lock,
// experiment.json, planning.json and trials.csv (rewritten next, each in
// agreement with the other two at every moment) and the cell files in
// @p keep (verified for the new run): what remains is what the new run writes.
void PruneForReplacement(const fs::path& dir, const std::set<std::string>& keep) {
  std::error_code ec;
  std::vector<fs::path> files, folders;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    (it->is_directory(ec) && !it->is_symlink(ec) ? folders : files).push_back(it->path());
  }
  for (const auto& f : files) {
    const std::string rel = f.lexically_relative(dir).generic_string();
    if (rel == FolderLock::FileName() || rel == "experiment.json" || rel == "planning.json" || rel == "trials.csv" ||
        keep.count(rel))
      continue;
    if (!fs::remove(f, ec) && ec) ThrowIoError(f.string(), "cannot be removed", ec.value());
  }
  std::sort(folders.rbegin(), folders.rend());  // the deepest first
  for (const auto& d : folders) {
    if (fs::is_empty(d, ec)) fs::remove(d, ec);
  }
}

// Checks, before any work, that the folder can be written and that no file
// the run writes has a name the folder's file system refuses (an object
// name of 225 bytes passes the spec, not a 255-byte file name limit).
void CheckOutputFolder(const ExperimentSpec& spec, const std::vector<MatrixCell>& cells, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) ThrowIoError(dir.string(), "cannot create the folder", ec.value());
  for (const fs::path& d : {dir, dir / "cells"}) {
    if (fs::exists(d, ec) && ::access(d.c_str(), W_OK) != 0) ThrowIoError(d.string(), "cannot be written", errno);
  }
  const long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX) > 0 ? ::pathconf(dir.c_str(), _PC_NAME_MAX) : 255;
  const long path_max = ::pathconf(dir.c_str(), _PC_PATH_MAX) > 0 ? ::pathconf(dir.c_str(), _PC_PATH_MAX) : 4096;
  const std::string tmp_suffix = ".tmp.4294967295";  // the longest a pid makes
  const auto check = [&](const std::string& folder, const std::string& name, const std::string& from) {
    const std::string longest = name + tmp_suffix;
    const std::string full = (fs::absolute(dir) / folder / longest).string();
    if (static_cast<long>(longest.size()) > name_max || static_cast<long>(full.size()) >= path_max) {
      throw InputError(Printf(
          "%s: the file name %s/%s (%zu bytes with its temporary's suffix, path %zu) is over "
          "what the folder allows (%ld bytes a name, %ld a path); shorten %s",
          dir.c_str(), folder.c_str(), name.c_str(), longest.size(), full.size(), name_max, path_max, from.c_str()));
    }
  };
  for (const MatrixCell& c : cells) {
    const CellLabels l = LabelCell(spec, c);
    check("cells", CellId(spec, c) + ".csv", "the object name '" + l.object + "' or the method's");
    check("plots", "rate_vs_magnitude_" + l.object + "_mu" + l.mu + "_" + l.engine + ".svg",
          "the object name '" + l.object + "'");
  }
  for (const auto& o : spec.objects) {
    for (double mu : spec.mu) {
      for (const std::string& planner : SpecPlanners(spec)) {
        check("figures", o.name + "_mu" + Printf("%.6g", mu) + "_" + planner + "_regions.svg",
              "the object name '" + o.name + "'");
      }
    }
  }
}

}  // namespace

RunStats RunExperiment(const ExperimentSpec& spec, const TrialBackend& backend, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir(options.out_dir);
  const std::vector<MatrixCell> cells = EnumerateCells(spec);
  const int threads = std::max(1, options.threads);
  const auto log = [&options](const std::string& line) {
    if (options.log) {
      options.log(line);
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
  };
  // Everything about the folder that can fail is checked before planning.
  CheckOutputFolder(spec, cells, dir);
  // The finished cells an earlier run recorded in trials.csv, before
  // experiment.json (their fingerprints) is rewritten.
  RecordedRun recorded = ReadRecordedRun(dir);
  const bool replacing = RequireSameSpec(dir, recorded, SpecJson(spec, backend), options.force);
  if (const int orphans = RemoveOrphanTempFiles(dir.string()); orphans > 0 && !options.quiet) {
    log("trigrasp: removed " + std::to_string(orphans) + " temporary files a killed run left in " + dir.string());
  }

  // Objects in engine form, and the plans every method draws from.
  std::vector<sim::SimObject> sim_objects;
  std::vector<std::vector<ObjectPlan>> plans(spec.objects.size());
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    sim_objects.push_back(sim::PrepareObject(spec.objects[o].object));
    plans[o].resize(spec.mu.size());
  }
  // Every object and mu is planned on the run's threads (each plan is
  // deterministic, so the outputs do not depend on the thread count).
  const long long nplans = static_cast<long long>(spec.objects.size() * spec.mu.size());
  ParallelFor(nplans, threads, [&](long long i, int) {
    const size_t o = static_cast<size_t>(i) / spec.mu.size(), m = static_cast<size_t>(i) % spec.mu.size();
    plans[o][m] = options.plan_object ? options.plan_object(spec, static_cast<int>(o), spec.mu[m])
                                      : PlanObject(spec, static_cast<int>(o), spec.mu[m]);
  });
  const json meta = ExperimentJson(spec, backend, plans, cells);
  const std::string meta_text = meta.dump(2) + "\n";
  if (options.restart) {
    recorded.fingerprint_lines.clear();
    recorded.rows.clear();
  }
  std::vector<std::string> fingerprints;
  fingerprints.reserve(cells.size());
  for (const MatrixCell& c : cells) fingerprints.push_back(Fingerprint(spec, backend, plans, c));

  // Which cells of the shard are finished: verified, not merely present.
  // A cell with no file whose rows trials.csv holds under the fingerprint it
  // has now is written back from them first.
  RunStats stats;
  std::vector<int> todo;
  std::set<std::string> kept;  // cells/ID.csv of the verified cells
  for (int ci = 0; ci < static_cast<int>(cells.size()); ++ci) {
    if (!InShard(ci, options.shard)) continue;
    ++stats.cells;
    const MatrixCell& c = cells[static_cast<size_t>(ci)];
    const std::string id = CellId(spec, c);
    const fs::path path = dir / "cells" / (id + ".csv");
    if (!options.restart) {
      const std::string& fingerprint = fingerprints[static_cast<size_t>(ci)];
      const CellCheck check = CheckCellFile(path.string(), fingerprint, spec.trials);
      if (check.status == CellCheck::Status::kGood) {
        ++stats.cells_resumed;
        kept.insert("cells/" + id + ".csv");
        continue;
      }
      if (check.status != CellCheck::Status::kDamaged) {
        const auto line = recorded.fingerprint_lines.find(id);
        const auto rows = recorded.rows.find(LabelColumns(LabelCell(spec, c)));
        if (line != recorded.fingerprint_lines.end() && line->second == fingerprint && rows != recorded.rows.end() &&
            RowsProblem(rows->second, spec.seed, LabelCell(spec, c), spec.trials).empty()) {
          WriteFileAtomic(path.string(), FormatCellFile(fingerprint, rows->second));
          ++stats.cells_resumed;
          ++stats.cells_from_trials;
          kept.insert("cells/" + id + ".csv");
          continue;
        }
      }
      if (check.status == CellCheck::Status::kDamaged) {
        ++stats.cells_rerun;
        log("trigrasp: warning: cell file " + path.string() + " " + check.problem + "; running the cell again");
      }
    }
    todo.push_back(ci);
  }

  // experiment.json changes (another spec, changed plans): trials.csv first
  // keeps only the rows whose cells have the same fingerprint under both,
  // so that at every moment the rows in trials.csv are those of the
  // fingerprints experiment.json lists, and a run killed at any point never
  // leaves old rows beside new fingerprints.
  const bool meta_changed = recorded.meta_text != meta_text;
  if (meta_changed) {
    std::string agreeing = kTrialHeader;
    for (size_t ci = 0; ci < cells.size(); ++ci) {
      const std::string id = CellId(spec, cells[ci]);
      const auto line = recorded.fingerprint_lines.find(id);
      const auto rows = recorded.rows.find(LabelColumns(LabelCell(spec, cells[ci])));
      if (line != recorded.fingerprint_lines.end() && line->second == fingerprints[ci] && rows != recorded.rows.end())
        agreeing += rows->second;
    }
    std::error_code ec;
    if (fs::is_regular_file(dir / "trials.csv", ec)) WriteFileAtomic((dir / "trials.csv").string(), agreeing);
    if (replacing) PruneForReplacement(dir, kept);
  }
  if (meta_changed) WriteFileAtomic((dir / "experiment.json").string(), meta_text);
  WriteFileAtomic((dir / "planning.json").string(), PlanningJson(spec, sim_objects, plans).dump(2) + "\n");
  // Wall times only when the spec asks ([report] planning_time): every
  // other output is the same from run to run.
  if (spec.planning_time) {
    WriteFileAtomic((dir / kTimingFile).string(), PlanningTimeJson(spec).dump(2) + "\n");
  } else {
    std::error_code ec;
    fs::remove(dir / kTimingFile, ec);
  }
  // The rank-1 regions of each planner; [planner] method's keep their old name.
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    for (size_t m = 0; m < spec.mu.size(); ++m) {
      for (const PlannerGrasps& pg : plans[o][m].planners) {
        if (pg.grasps.empty()) continue;
        const bool primary = pg.planner == spec.planner;
        const std::string label =
            spec.objects[o].name + "_mu" + Printf("%.6g", spec.mu[m]) + (primary ? "" : "_" + pg.planner);
        WriteFileAtomic((dir / "figures" / (label + "_regions.svg")).string(),
                        RenderRegionsSvg(spec.objects[o].object, spec.mu[m], pg.grasps.front(),
                                         spec.objects[o].name + ", mu = " + Printf("%.6g", spec.mu[m]) + ": " +
                                             pg.planner + " planner's independent regions (rank 1)"));
      }
    }
  }

  // A shard folder says which slice it holds, so merge can name a shard
  // that was never given; the whole run carries no marker (same bytes as a merge).
  const fs::path marker = dir / "shard.json";
  if (options.shard.n > 1) {
    WriteFileAtomic(marker.string(), json{{"k", options.shard.k}, {"n", options.shard.n}}.dump() + "\n");
  } else {
    std::error_code ec;
    fs::remove(marker, ec);
  }
  // The report beside the new experiment.json says what trials.csv holds
  // now (partial), not what the earlier run's did.
  if (meta_changed) {
    std::error_code ec;
    if (fs::is_regular_file(dir / "trials.csv", ec)) WriteReport(dir.string());
  }

  // Magnitude by magnitude (spec order), each in the canonical order: a run
  // stopped early, or merged with --partial, then holds whole magnitudes of
  // every object rather than every magnitude of the first objects. The
  // order changes no byte of the outputs.
  std::stable_sort(todo.begin(), todo.end(), [&cells](int a, int b) {
    return cells[static_cast<size_t>(a)].magnitude < cells[static_cast<size_t>(b)].magnitude;
  });
  const long long total_trials = static_cast<long long>(todo.size()) * spec.trials;
  long long trials_done = 0;
  const auto stopped = [&options]() { return options.control.stop && options.control.stop->load(); };
  int done = stats.cells_resumed;
  std::map<std::array<int, 3>, ArmPlanMetrics> plan_metrics;  // by object, mu and method
  for (int ci : todo) {
    if (stopped()) break;
    const MatrixCell& c = cells[static_cast<size_t>(ci)];
    const CellLabels l = LabelCell(spec, c);
    const fs::path path = dir / "cells" / (CellId(spec, c) + ".csv");
    const auto cell_start = std::chrono::steady_clock::now();
    const sim::SimObject& object = sim_objects[static_cast<size_t>(c.object)];
    const ObjectPlan& plan = plans[static_cast<size_t>(c.object)][static_cast<size_t>(c.mu)];
    const double mu = spec.mu[static_cast<size_t>(c.mu)];
    const Arm& arm = spec.methods[static_cast<size_t>(c.method)];
    const double error = spec.position_error[static_cast<size_t>(c.error)];
    auto pm = plan_metrics.find({c.object, c.mu, c.method});
    if (pm == plan_metrics.end())
      pm = plan_metrics
               .emplace(std::array<int, 3>{c.object, c.mu, c.method}, MakeArmPlanMetrics(spec, object, plan, arm, mu))
               .first;
    const ArmPlanMetrics& arm_metrics = pm->second;
    std::vector<std::string> rows(static_cast<size_t>(spec.trials));
    std::vector<int> held(static_cast<size_t>(spec.trials), 0);
    // No new trial once stopped; the trials in flight end normally.
    RunControl cell_control;
    cell_control.stop = options.control.stop;
    const long long trials_before = trials_done;
    if (options.control.progress) {
      cell_control.progress = [&](long long d, long long) {
        options.control.progress(trials_before + d, total_trials);
      };
    }
    std::exception_ptr failure;
    std::vector<char> ran;
    try {
      ran = ParallelFor(
          spec.trials, threads,
          [&](long long trial, int worker) {
            const int t = static_cast<int>(trial);
            const std::uint64_t seed = CellTrialSeed(spec.seed, l, t);
            const auto s = PlaceContacts(spec, object, plan, arm, mu, error, seed);
            TrialOutcome outcome;
            if (s) {
              TrialRequest req;
              req.worker = worker;
              req.engine = c.engine;
              req.object = &object;
              req.mu = mu;
              req.s = *s;
              req.magnitude = spec.magnitude[static_cast<size_t>(c.magnitude)];
              try {
                outcome = backend.run(req);
              } catch (const sim::NonFiniteStateError& e) {
                // A diverged simulation has no verdict: the run stops here,
                // naming the trial, and the cell is not written.
                throw sim::NonFiniteStateError("cell " + CellId(spec, c) + ", trial " + std::to_string(t + 1) + " of " +
                                               std::to_string(spec.trials) + ": " + e.what());
              }
            }
            held[static_cast<size_t>(t)] = s && outcome.valid && outcome.verdict.held ? 1 : 0;
            std::optional<TrialMetrics> metrics;
            if (s && outcome.valid && outcome.contacts)
              metrics = ComputeTrialMetrics(arm_metrics, object, *s, *outcome.contacts, outcome.critical_mu);
            rows[static_cast<size_t>(t)] = TrialRow(l, t, seed, s, outcome, MetricFields(arm_metrics, metrics));
          },
          cell_control);
    } catch (...) {
      failure = std::current_exception();
    }
    int finished = 0;
    for (char r : ran) finished += r;
    trials_done += finished;
    if (failure) {
      // A trial without a verdict (or any other failure) ends the run; the
      // cells finished so far are assembled and rendered as after Ctrl-C,
      // so trials.csv and the report agree with experiment.json. The
      // failure is what is reported, whatever happens while rendering.
      try {
        AssembleTrials(dir.string());
        WriteReport(dir.string());
      } catch (const std::exception&) {}
      std::rethrow_exception(failure);
    }
    if (finished < spec.trials) break;  // stopped: a cell is written whole or not at all
    std::string text;
    for (const auto& r : rows) text += r;
    WriteFileAtomic(path.string(), FormatCellFile(fingerprints[static_cast<size_t>(ci)], text));
    stats.trials_run += spec.trials;
    ++done;
    if (!options.quiet) {
      int h = 0;
      for (int x : held) h += x;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - cell_start).count();
      log("[" + std::to_string(done) + "/" + std::to_string(stats.cells) + "] " + RowName(l) +
          Printf(": %d/%d held (%.2f s)", h, spec.trials, secs));
    }
  }
  stats.interrupted = stopped() && done < stats.cells;
  stats.cells_missing = stats.cells - done;
  AssembleTrials(dir.string());
  WriteReport(dir.string());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

MergeResult MergeExperiments(const std::vector<std::string>& dirs, const std::string& out_dir, bool partial) {
  if (dirs.empty()) throw InputError("merge: no input folders");
  std::string meta_text, plan_text;
  for (const auto& d : dirs) {
    const fs::path m = fs::path(d) / "experiment.json";
    std::error_code ec;
    if (!fs::is_regular_file(m, ec)) throw InputError(d + ": not an experiment output (no experiment.json)");
    const std::string mt = ReadFileText(m.string());
    const std::string pt = ReadFileText((fs::path(d) / "planning.json").string());
    if (meta_text.empty()) {
      meta_text = mt;
      plan_text = pt;
    } else if (mt != meta_text || pt != plan_text) {
      throw InputError(d + ": experiment.json or planning.json differs from " + dirs.front() +
                       " (a different spec, seed or engine build)");
    }
  }
  // Every folder holds the same two files: messages name the first's. Their
  // every field is read (here and by RenderReport) before anything is
  // written, so a corrupt or truncated one leaves no output.
  const std::string meta_source = (fs::path(dirs.front()) / "experiment.json").string();
  const std::string plan_source = (fs::path(dirs.front()) / "planning.json").string();
  const json meta = ParseJsonText(meta_text, meta_source);
  struct MetaCell {
    std::string id, fingerprint;
  };
  int trials = 0;
  std::vector<MetaCell> meta_cells;
  ReadJsonFields(meta_source, [&] {
    trials = JsonInt(meta.at("trials_per_cell"), "trials_per_cell");
    if (trials < 1) throw JsonFieldError("trials_per_cell must be at least 1, got " + std::to_string(trials));
    for (const auto& c : meta.at("cells")) {
      meta_cells.push_back({FileNamePart(c.at("id").get<std::string>(), "cell id"),
                            "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n"});
    }
  });
  const int ncells = static_cast<int>(meta_cells.size());

  // The split the folders were written as, from their markers.
  std::vector<Shard> shards;
  shards.reserve(dirs.size());
  for (const auto& d : dirs) shards.push_back(ReadShardMarker(d));
  std::vector<std::string> problems;  // make the set inconsistent, whatever --partial says
  std::vector<std::string> gaps;      // make it incomplete: refused unless --partial
  const int split = shards.front().n;
  std::map<int, std::string> given;  // shard k -> folder
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (shards[i].n != split) {
      problems.push_back(dirs[i] + " is shard " + ShardText(shards[i]) + " but " + dirs.front() + " is shard " +
                         ShardText(shards.front()) + " (different splits)");
    } else if (split > 1 && !given.emplace(shards[i].k, dirs[i]).second) {
      problems.push_back("shard " + ShardText(shards[i]) + " given twice (" + given[shards[i].k] + ", " + dirs[i] +
                         ")");
    }
  }

  // Every cell, verified, from the first folder that holds it.
  MergeResult result;
  result.cells = ncells;
  std::vector<std::string> texts(static_cast<size_t>(ncells)), rows(static_cast<size_t>(ncells));
  std::map<int, std::vector<std::string>> missing_by_shard;  // only for shards that were given
  std::map<std::string, std::vector<std::string>> stale;     // folder -> cells with another fingerprint
  for (int ci = 0; ci < ncells; ++ci) {
    const std::string& id = meta_cells[static_cast<size_t>(ci)].id;
    std::string found_in;
    for (const auto& d : dirs) {
      const fs::path p = fs::path(d) / "cells" / (id + ".csv");
      CellCheck check = CheckCellFile(p.string(), meta_cells[static_cast<size_t>(ci)].fingerprint, trials);
      std::string text;
      if (check.status == CellCheck::Status::kGood) {
        // Its checksum holds; its rows must also be rows the report can read.
        text = ReadFileText(p.string());
        try {
          SummarizeTrials(text, p.string());
        } catch (const InputError& e) {
          check.status = CellCheck::Status::kDamaged;
          check.problem = std::string("has a malformed row: ") + e.what();
        }
      }
      if (check.status == CellCheck::Status::kDamaged) {
        const std::string w = "cell file " + p.string() + " " + check.problem;
        (partial ? result.warnings : problems).push_back(w);
      } else if (check.status == CellCheck::Status::kOtherSpec) {
        stale[d].push_back(id);
      } else if (check.status == CellCheck::Status::kGood) {
        if (found_in.empty()) {
          found_in = d;
          texts[static_cast<size_t>(ci)] = text;
          rows[static_cast<size_t>(ci)] = check.rows;
        } else if (text != texts[static_cast<size_t>(ci)]) {
          problems.push_back("cell " + id + " differs between " + found_in + " and " + d);
        }
      }
    }
    if (found_in.empty()) {
      result.missing.push_back(id);
      missing_by_shard[split > 1 ? ci % split + 1 : 1].push_back(id);
    }
  }
  for (const auto& [k, ids] : missing_by_shard) {
    const std::string shard = "shard " + std::to_string(k) + "/" + std::to_string(split);
    const std::string cells_text = std::to_string(ids.size()) + " cells: " + JoinIds(ids);
    if (split == 1) {
      gaps.push_back("the folders lack " + cells_text);
    } else if (given.count(k)) {
      gaps.push_back(shard + " (" + given[k] + ") lacks " + cells_text);
    } else {
      gaps.push_back(shard + " not given (its " + cells_text + ")");
    }
  }
  // A cell file of another fingerprint disagrees with its folder's
  // experiment.json (a run of another spec or planner, or killed before it
  // ran that cell again): never merged, and named.
  for (const auto& [d, ids] : stale) {
    const std::string w = d + " holds cell files of another spec or planner than its experiment.json (" +
                          std::to_string(ids.size()) + " cells: " + JoinIds(ids) + ")";
    (partial ? result.warnings : gaps).push_back(w);
  }
  if (!problems.empty()) {
    std::string m = "merge: inconsistent shards: " + problems.front();
    if (problems.size() > 1) m += " (and " + std::to_string(problems.size() - 1) + " more problems)";
    throw InputError(m);
  }
  if (!gaps.empty() && !partial) {
    std::string m = "merge: incomplete: " + std::to_string(result.missing.size()) + " of " + std::to_string(ncells) +
                    " cells missing: ";
    for (size_t i = 0; i < gaps.size(); ++i) m += (i ? "; " : "") + gaps[i];
    throw InputError(m + "; pass --partial to merge what is there");
  }

  // Everything the merged folder will hold, read and rendered first.
  const fs::path out(out_dir);
  std::vector<std::pair<fs::path, std::string>> files;
  files.emplace_back(out / "experiment.json", meta_text);
  files.emplace_back(out / "planning.json", plan_text);
  std::string trials_text = kTrialHeader;
  for (int ci = 0; ci < ncells; ++ci) {
    if (texts[static_cast<size_t>(ci)].empty()) continue;
    files.emplace_back(out / "cells" / (meta_cells[static_cast<size_t>(ci)].id + ".csv"),
                       texts[static_cast<size_t>(ci)]);
    trials_text += rows[static_cast<size_t>(ci)];
  }
  // Figures come from planning, identical in every shard: copy the first's.
  std::error_code ec;
  const fs::path figures = fs::path(dirs.front()) / "figures";
  if (fs::is_directory(figures, ec)) {
    for (const auto& e : fs::directory_iterator(figures)) {
      if (IsTempFileName(e.path().filename().string())) continue;  // a killed run's orphan
      const fs::path target = out / "figures" / e.path().filename();
      if (fs::weakly_canonical(e.path(), ec) != fs::weakly_canonical(target, ec))
        files.emplace_back(target, ReadFileText(e.path().string()));
    }
  }
  // Wall times differ between shards: keep the first's.
  const fs::path timing = fs::path(dirs.front()) / kTimingFile;
  const std::string timing_text = fs::is_regular_file(timing, ec) ? ReadFileText(timing.string()) : "";
  if (!timing_text.empty()) files.emplace_back(out / kTimingFile, timing_text);
  const Report report = RenderReport({meta_text, meta_source, plan_text, plan_source, trials_text,
                                      (out / "trials.csv").string(), timing_text, timing.string()});
  files.emplace_back(out / "trials.csv", trials_text);
  for (const auto& [file, text] : report.files) files.emplace_back(out / file, text);

  // All or nothing: when one file cannot be written, the folder keeps what
  // it held.
  RemoveOrphanTempFiles(out_dir);
  std::vector<std::pair<std::string, std::string>> writes;
  writes.reserve(files.size());
  for (auto& [file, text] : files) writes.emplace_back(file.string(), std::move(text));
  WriteFilesAtomic(std::move(writes));
  // A merged folder is not a shard, whatever was there before, and has no
  // timing but the first folder's.
  fs::remove(out / "shard.json", ec);
  if (timing_text.empty()) fs::remove(out / kTimingFile, ec);
  return result;
}

void CheckFolderAgreement(const std::string& dir_text) {
  const fs::path dir(dir_text);
  const std::string meta_source = (dir / "experiment.json").string();
  const json meta = ParseJsonText(ReadFileText(meta_source, "read (not an experiment output folder?)"), meta_source);
  const std::string csv = ReadFileText((dir / "trials.csv").string(), "read (not an experiment output folder?)");
  std::map<std::string, std::string> rows = RowsByCell(csv);
  std::vector<std::string> problems;
  ReadJsonFields(meta_source, [&] {
    const std::uint64_t seed = meta.at("seed").get<std::uint64_t>();
    const int trials = JsonInt(meta.at("trials_per_cell"), "trials_per_cell");
    for (const auto& c : meta.at("cells")) {
      const std::string id = c.at("id").get<std::string>();
      const CellLabels l = MetaCellLabels(c);
      const auto it = rows.find(LabelColumns(l));
      if (it == rows.end()) continue;  // a cell without rows: the report says it is partial
      std::string problem = RowsProblem(it->second, seed, l, trials);
      const fs::path cell = dir / "cells" / (FileNamePart(id, "cell id") + ".csv");
      if (problem.empty()) {
        const CellCheck check =
            CheckCellFile(cell.string(), "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n", trials);
        if (check.status == CellCheck::Status::kOtherSpec) {
          problem = "cells/" + id + ".csv has another fingerprint than experiment.json lists";
        } else if (check.status == CellCheck::Status::kGood && check.rows != it->second) {
          problem = "its rows differ from those of cells/" + id + ".csv";
        }
      }
      if (!problem.empty()) problems.push_back(id + " (" + problem + ")");
      rows.erase(it);
    }
  });
  for (const auto& [key, text] : rows) {
    problems.push_back("rows of " + key.substr(0, key.size() - 1) + ", a cell experiment.json does not list");
  }
  if (problems.empty()) return;
  std::string m =
      dir_text + ": trials.csv disagrees with experiment.json in " + std::to_string(problems.size()) + " cells: ";
  for (size_t i = 0; i < problems.size() && i < 8; ++i) m += (i ? "; " : "") + problems[i];
  if (problems.size() > 8) m += "; and " + std::to_string(problems.size() - 8) + " more";
  throw InputError(m + "; rerun the experiment into the folder (--restart runs every cell again)");
}

std::string PartialFolderWarning(const std::string& dir, const ReportInfo& info) {
  if (info.missing.empty()) return "";
  const Shard shard = ReadShardMarker(dir);
  return Printf("%s is partial: %zu of %d cells of the matrix missing%s; the tables say so", dir.c_str(),
                info.missing.size(), info.cells_in_matrix,
                shard.n > 1
                    ? Printf(" (it is shard %d/%d: merge the shards with trigrasp merge)", shard.k, shard.n).c_str()
                    : "");
}

RunStats RunExperimentWithProgress(const ExperimentSpec& spec, RunOptions options, const std::string& label) {
  const TrialBackend backend = MakeProtocolBackend(spec, options.threads);
  ProgressBar bar(label);
  options.control = BarRunControl(bar);
  options.log = BarLog(bar, std::cerr);
  const RunStats stats = RunExperiment(spec, backend, options);
  bar.Finish();
  return stats;
}

std::string RunStatsLine(const ExperimentSpec& spec, const RunOptions& options, const RunStats& stats) {
  return Printf(
      "experiment %s: shard %d/%d, %d cells (%d resumed%s, %d damaged and rerun), %lld trials run, %.1f s on "
      "%d threads -> %s",
      spec.name.c_str(), options.shard.k, options.shard.n, stats.cells, stats.cells_resumed,
      stats.cells_from_trials > 0 ? Printf(", %d of them from trials.csv", stats.cells_from_trials).c_str() : "",
      stats.cells_rerun, stats.trials_run, stats.seconds, options.threads, options.out_dir.c_str());
}

std::string InterruptedRunNote(const RunOptions& options, const RunStats& stats) {
  return Printf(
      "%d of %d cells of shard %d/%d finished (%d resumed, %lld trials run), written to %s with a partial "
      "trials.csv and report; rerun the same command to resume",
      stats.cells - stats.cells_missing, stats.cells, options.shard.k, options.shard.n, stats.cells_resumed,
      stats.trials_run, options.out_dir.c_str());
}

}  // namespace trigrasp::experiment
