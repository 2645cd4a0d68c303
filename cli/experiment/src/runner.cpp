#include "trigrasp/experiment/runner.hpp"

#include "cell_file.hpp"
#include "json_text.hpp"
#include "trials_csv.hpp"

#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/trial_metrics.hpp"
#include "trigrasp/fault/fault.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner_report/plan_figures.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim/validation.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/physics_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/folder_lock.hpp"
#include "trigrasp/support/progress.hpp"
#include "trigrasp/support/text.hpp"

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

// 3: trial rows carry held_by_direction and the metric columns
// (trials_csv.hpp), so rows of an earlier format (1; 2, the metric columns
// without held_by_direction) are never resumed beside them. The sweep's
// columns came later within 3: a row without them is a row without a sweep
// (kSweepColumns), resumed as it is.
constexpr const char* kFormatVersion = "trigrasp-experiment-3";

// The plans of every object (outer) and mu (inner).
using Plans = std::vector<std::vector<ObjectPlan>>;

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
  f["protocol"] = sim::ProtocolFieldsJson(spec.protocol, false);  // the magnitude is an axis of the matrix
  f["planner"] = {spec.max_grasps, spec.max_cells, spec.random_fc_draws, spec.planner, spec.min_quality};
  // Only with [sweep]: a spec without it keeps the fingerprints it had.
  if (spec.sweep) f["sweep"] = {spec.sweep->bisections, spec.sweep->trials};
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
  // Without the axis (the planned mu simulated) the matrix reads as before it.
  if (spec.friction_error != std::vector<double>{0.0}) m["friction_error"] = spec.friction_error;
  m["magnitude"] = spec.magnitude;
  m["engines"] = spec.engines;
  j["matrix"] = m;
  json engines = json::array();
  for (const auto& e : backend.engines) engines.push_back({{"name", e[0]}, {"version", e[1]}});
  j["engines"] = engines;
  j["protocol"] = sim::ProtocolFieldsJson(spec.protocol, false);
  j["planner"] = {{"method", spec.planner},
                  {"planners", SpecPlanners(spec)},
                  {"min_quality", spec.min_quality},
                  {"max_grasps", spec.max_grasps},
                  {"max_cells", spec.max_cells},
                  {"random_fc_draws", spec.random_fc_draws},
                  {"quality", "Ferrari-Canny largest ball, unit primitive forces, torque / radius of gyration"}};
  j["report"] = {{"plot_magnitude", spec.plot_magnitude}, {"plot_error", spec.plot_error}};
  if (spec.planning_time) j["report"]["planning_time"] = true;
  if (spec.sweep) j["sweep"] = {{"bisections", spec.sweep->bisections}, {"trials", spec.sweep->trials}};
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
    if (l.friction_error != "0") jc.back()["friction_error"] = l.friction_error;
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

}  // namespace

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
    params.magnitude = r.magnitude;
    TrialOutcome out;
    sim::GraspSetup grasp;
    try {
      grasp = sim::PrepareGrasp(*r.object, r.s, r.mu, params, engine.Info().polygon_skin, r.friction_error);
    } catch (const InputError& e) {
      out.valid = false;
      out.problem = e.what();
      return out;
    }
    if (fault == Fault::kPreloadLow)
      for (double& m : grasp.preload.magnitude) m *= FaultScale(Fault::kPreloadLow, 0.8);
    const sim::TrialResult t = sim::RunTrial(engine, *r.object, grasp, params, r.sweep);
    out.analytic_fc = grasp.analytic_fc;
    out.contacts = grasp.contacts;
    out.critical_mu = grasp.critical_mu;
    out.verdict = t;
    // The directions' runs are the last t.directions (the undisturbed run first).
    for (size_t d = t.runs.size() - static_cast<size_t>(t.directions); d < t.runs.size(); ++d)
      out.held_by_direction.push_back(t.runs[d].held);
    out.breaking = t.breaking;
    if (fault == Fault::kDirectionDropped && !t.runs.empty()) {
      out.held_by_direction.pop_back();
      if (!out.breaking.empty()) out.breaking.pop_back();
      // The last direction's run no longer counts (runs: undisturbed first, then the directions).
      out.verdict.held = std::all_of(t.runs.begin(), t.runs.end() - 1, [](const sim::RunOutcome& o) { return o.held; });
      out.verdict.directions = t.directions - 1;
      out.verdict.held_directions = t.held_directions - (t.runs.back().held ? 1 : 0);
    }
    return out;
  };
  return b;
}

namespace {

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
constexpr std::array<const char*, 9> kSpecFields{"experiment", "seed",    "trials_per_cell", "objects", "matrix",
                                                 "protocol",   "planner", "report",          "sweep"};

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
    check("plots", "rate_vs_magnitude_" + PlotFileTag(l) + ".svg", "the object name '" + l.object + "'");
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

// The run's objects in engine form and the plans every method draws from.
struct Planned {
  std::vector<sim::SimObject> sim_objects;
  Plans plans;
};

// Every object and mu, planned on the run's threads (each plan is
// deterministic, so the outputs do not depend on the thread count).
Planned PlanEveryObject(const ExperimentSpec& spec, const RunOptions& options, int threads) {
  Planned p;
  p.plans.resize(spec.objects.size());
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    p.sim_objects.push_back(sim::PrepareObject(spec.objects[o].object));
    p.plans[o].resize(spec.mu.size());
  }
  const long long nplans = static_cast<long long>(spec.objects.size() * spec.mu.size());
  ParallelFor(nplans, threads, [&](long long i, int) {
    const size_t o = static_cast<size_t>(i) / spec.mu.size(), m = static_cast<size_t>(i) % spec.mu.size();
    p.plans[o][m] = options.plan_object ? options.plan_object(spec, static_cast<int>(o), spec.mu[m])
                                        : PlanObject(spec, static_cast<int>(o), spec.mu[m]);
  });
  return p;
}

// The cells of the shard left to run, and cells/ID.csv of the verified ones.
struct ShardCells {
  std::vector<int> todo;
  std::set<std::string> kept;
};

// Which cells of the shard are finished: verified, not merely present.
// A cell with no file whose rows trials.csv holds under the fingerprint it
// has now is written back from them first. Counts into @p stats.
ShardCells FindFinishedCells(const ExperimentSpec& spec, const std::vector<MatrixCell>& cells,
                             const std::vector<std::string>& fingerprints, const RecordedRun& recorded,
                             const fs::path& dir, const RunOptions& options,
                             const std::function<void(const std::string&)>& log, RunStats& stats) {
  ShardCells out;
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
        out.kept.insert("cells/" + id + ".csv");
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
          out.kept.insert("cells/" + id + ".csv");
          continue;
        }
      }
      if (check.status == CellCheck::Status::kDamaged) {
        ++stats.cells_rerun;
        log("trigrasp: warning: cell file " + path.string() + " " + check.problem + "; running the cell again");
      }
    }
    out.todo.push_back(ci);
  }
  return out;
}

// experiment.json changes (another spec, changed plans): trials.csv first
// keeps only the rows whose cells have the same fingerprint under both,
// so that at every moment the rows in trials.csv are those of the
// fingerprints experiment.json lists, and a run killed at any point never
// leaves old rows beside new fingerprints.
void KeepAgreeingRows(const ExperimentSpec& spec, const std::vector<MatrixCell>& cells,
                      const std::vector<std::string>& fingerprints, const RecordedRun& recorded, const fs::path& dir) {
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
}

// The rank-1 regions of each planner; [planner] method's keep their old name.
void WriteRegionFigures(const ExperimentSpec& spec, const Plans& plans, const fs::path& dir) {
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    for (size_t m = 0; m < spec.mu.size(); ++m) {
      for (const PlannerGrasps& pg : plans[o][m].planners) {
        if (pg.grasps.empty()) continue;
        const bool primary = pg.planner == spec.planner;
        const std::string label =
            spec.objects[o].name + "_mu" + Printf("%.6g", spec.mu[m]) + (primary ? "" : "_" + pg.planner);
        // The cones at the friction the planner planned with (a friction margin's lowered mu).
        const double planned_mu =
            LoweredFriction(spec.mu[m], ParsePlannerLabel(pg.planner).friction_margin, "friction margin");
        WriteFileAtomic((dir / "figures" / (label + "_regions.svg")).string(),
                        RenderRegionsSvg(spec.objects[o].object, planned_mu, pg.grasps.front(),
                                         spec.objects[o].name + ", mu = " + Printf("%.6g", spec.mu[m]) + ": " +
                                             pg.planner + " planner's independent regions (rank 1)"));
      }
    }
  }
}

// Everything a run writes before its first trial: experiment.json (when it
// changed, after trials.csv kept its agreeing rows), planning.json, the
// timing, the region figures, the shard marker and the report.
void WritePlanningFiles(const ExperimentSpec& spec, const Planned& planned, const std::string& meta_text,
                        bool meta_changed, const fs::path& dir, const Shard& shard) {
  if (meta_changed) WriteFileAtomic((dir / "experiment.json").string(), meta_text);
  WriteFileAtomic((dir / "planning.json").string(),
                  PlanningJson(spec, planned.sim_objects, planned.plans).dump(2) + "\n");
  // Wall times only when the spec asks ([report] planning_time): every
  // other output is the same from run to run.
  if (spec.planning_time) {
    WriteFileAtomic((dir / kTimingFile).string(), PlanningTimeJson(spec).dump(2) + "\n");
  } else {
    std::error_code ec;
    fs::remove(dir / kTimingFile, ec);
  }
  WriteRegionFigures(spec, planned.plans, dir);

  // A shard folder says which slice it holds, so merge can name a shard
  // that was never given; the whole run carries no marker (same bytes as a merge).
  const fs::path marker = dir / "shard.json";
  if (shard.n > 1) {
    WriteFileAtomic(marker.string(), json{{"k", shard.k}, {"n", shard.n}}.dump() + "\n");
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
}

// The trials of one cell as they ran: a row and a held flag per trial, and
// how many finished (fewer than spec.trials when stopped).
struct CellRun {
  std::vector<std::string> rows;
  std::vector<int> held;
  int finished = 0;
};

// Runs the trials of cell @p c on the run's threads, each row with its
// metrics (@p arm_metrics: what they take from the cell's arm's plan).
// Progress counts from @p trials_before of @p total_trials. A trial without
// a verdict (or any other failure) ends the run: the folder's finished
// cells are assembled and rendered first.
CellRun RunCellTrials(const ExperimentSpec& spec, const TrialBackend& backend, const MatrixCell& c,
                      const Planned& planned, const ArmPlanMetrics& arm_metrics, int threads, const RunOptions& options,
                      long long trials_before, long long total_trials, const fs::path& dir) {
  const CellLabels l = LabelCell(spec, c);
  const sim::SimObject& object = planned.sim_objects[static_cast<size_t>(c.object)];
  const ObjectPlan& plan = planned.plans[static_cast<size_t>(c.object)][static_cast<size_t>(c.mu)];
  const double mu = spec.mu[static_cast<size_t>(c.mu)];
  const Arm& arm = spec.methods[static_cast<size_t>(c.method)];
  const double error = spec.position_error[static_cast<size_t>(c.error)];
  CellRun run;
  run.rows.resize(static_cast<size_t>(spec.trials));
  run.held.assign(static_cast<size_t>(spec.trials), 0);
  // No new trial once stopped; the trials in flight end normally.
  RunControl cell_control;
  cell_control.stop = options.control.stop;
  if (options.control.progress) {
    cell_control.progress = [&](long long d, long long) { options.control.progress(trials_before + d, total_trials); };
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
            req.friction_error = spec.friction_error[static_cast<size_t>(c.friction)];
            if (spec.sweep && t < spec.sweep->trials) req.sweep = sim::BreakingSweep{spec.sweep->bisections};
            try {
              outcome = backend.run(req);
            } catch (const sim::NonFiniteStateError& e) {
              // A diverged simulation has no verdict: the run stops here,
              // naming the trial, and the cell is not written.
              throw sim::NonFiniteStateError("cell " + CellId(spec, c) + ", trial " + std::to_string(t + 1) + " of " +
                                             std::to_string(spec.trials) + ": " + e.what());
            }
          }
          run.held[static_cast<size_t>(t)] = s && outcome.valid && outcome.verdict.held ? 1 : 0;
          std::optional<TrialMetrics> metrics;
          if (s && outcome.valid && outcome.contacts)
            metrics = ComputeTrialMetrics(arm_metrics, object, *s, *outcome.contacts, outcome.critical_mu);
          run.rows[static_cast<size_t>(t)] = TrialRow(l, t, seed, s, outcome, MetricFields(arm_metrics, metrics));
        },
        cell_control);
  } catch (...) {
    failure = std::current_exception();
  }
  for (char r : ran) run.finished += r;
  if (failure) {
    // The cells finished so far are assembled and rendered as after
    // Ctrl-C, so trials.csv and the report agree with experiment.json. The
    // failure is what is reported, whatever happens while rendering.
    try {
      AssembleTrials(dir.string());
      WriteReport(dir.string());
    } catch (const std::exception&) {}
    std::rethrow_exception(failure);
  }
  return run;
}

}  // namespace

RunStats RunExperiment(const ExperimentSpec& spec, const TrialBackend& backend, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir(options.out_dir);
  const std::vector<MatrixCell> cells = EnumerateCells(spec);
  const int threads = std::max(1, options.threads);
  const std::function<void(const std::string&)> log = [&options](const std::string& line) {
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

  const Planned planned = PlanEveryObject(spec, options, threads);
  const json meta = ExperimentJson(spec, backend, planned.plans, cells);
  const std::string meta_text = meta.dump(2) + "\n";
  if (options.restart) {
    recorded.fingerprint_lines.clear();
    recorded.rows.clear();
  }
  std::vector<std::string> fingerprints;
  fingerprints.reserve(cells.size());
  for (const MatrixCell& c : cells) fingerprints.push_back(Fingerprint(spec, backend, planned.plans, c));

  RunStats stats;
  ShardCells shard_cells = FindFinishedCells(spec, cells, fingerprints, recorded, dir, options, log, stats);
  std::vector<int>& todo = shard_cells.todo;
  const bool meta_changed = recorded.meta_text != meta_text;
  if (meta_changed) {
    KeepAgreeingRows(spec, cells, fingerprints, recorded, dir);
    if (replacing) PruneForReplacement(dir, shard_cells.kept);
  }
  WritePlanningFiles(spec, planned, meta_text, meta_changed, dir, options.shard);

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
    const auto cell_start = std::chrono::steady_clock::now();
    // The metrics' part of each arm's plan, computed once per object, mu and arm.
    auto pm = plan_metrics.find({c.object, c.mu, c.method});
    if (pm == plan_metrics.end()) {
      const size_t o = static_cast<size_t>(c.object), m = static_cast<size_t>(c.mu);
      pm = plan_metrics
               .emplace(std::array<int, 3>{c.object, c.mu, c.method},
                        MakeArmPlanMetrics(spec, planned.sim_objects[o], planned.plans[o][m],
                                           spec.methods[static_cast<size_t>(c.method)], spec.mu[m]))
               .first;
    }
    const CellRun run =
        RunCellTrials(spec, backend, c, planned, pm->second, threads, options, trials_done, total_trials, dir);
    trials_done += run.finished;
    if (run.finished < spec.trials) break;  // stopped: a cell is written whole or not at all
    std::string text;
    for (const auto& r : run.rows) text += r;
    WriteFileAtomic((dir / "cells" / (CellId(spec, c) + ".csv")).string(),
                    FormatCellFile(fingerprints[static_cast<size_t>(ci)], text));
    stats.trials_run += spec.trials;
    ++done;
    if (!options.quiet) {
      int h = 0;
      for (int x : run.held) h += x;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - cell_start).count();
      log("[" + std::to_string(done) + "/" + std::to_string(stats.cells) + "] " + RowName(LabelCell(spec, c)) +
          Printf(": %d/%d held (%.2f s)", h, spec.trials, secs));
    }
  }
  stats.interrupted = stopped() && done < stats.cells;
  stats.cells_missing = stats.cells - done;
  AssembleTrials(dir.string());
  stats.report = WriteReportFiles(dir.string());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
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
