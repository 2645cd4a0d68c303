#include "trigrasp/experiment/runner.hpp"

#include "trigrasp/experiment/report.hpp"
#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/svg.hpp"
#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/protocol.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

namespace trigrasp::experiment {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kFormatVersion = "trigrasp-experiment-1";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string Hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

json ProtocolJson(const sim::ProtocolParams& p) {
  json j;
  j["finger_radius"] = p.finger_radius;
  j["finger_mass_ratio"] = p.finger_mass_ratio;
  j["grip_per_mass"] = p.grip_per_mass;
  j["time_step"] = p.time_step;
  j["velocity_iterations"] = p.velocity_iterations;
  j["position_iterations"] = p.position_iterations;
  j["settle_time"] = p.settle_time;
  j["hold_time"] = p.hold_time;
  j["stiffness_per_grip"] = p.stiffness_per_grip;
  j["damping_ratio"] = p.damping_ratio;
  j["max_displacement"] = p.max_displacement;
  j["max_rotation_deg"] = p.max_rotation_deg;
  j["directions"] = p.directions;
  j["undisturbed_run"] = p.undisturbed_run;
  j["stop_early"] = p.stop_early;
  j["units"] = "engine units: the object is scaled to diameter 2, density 1; displacement threshold in engine units";
  return j;
}

std::string CellRun(const CyclicInterval& run, int n) {
  if (run.count == 0) return "[]";
  if (run.count == 1) return "[" + std::to_string(run.first + 1) + "]";
  return "[" + std::to_string(run.first + 1) + ".." + std::to_string(run.last(n) + 1) + "]";
}

std::string Fingerprint(const ExperimentSpec& spec, const TrialBackend& backend, const Cell& c) {
  json f;
  f["format"] = kFormatVersion;
  f["backend"] = backend.name;
  f["engine"] = backend.engines[static_cast<size_t>(c.engine)];
  f["seed"] = spec.seed;
  f["trials"] = spec.trials;
  f["protocol"] = ProtocolJson(spec.protocol);
  f["planner"] = {spec.max_grasps, spec.max_cells, spec.random_fc_draws, spec.planner, spec.min_quality};
  f["object"] = Hex(Fnv1a64(FormatObjectCsv(spec.objects[static_cast<size_t>(c.object)].object)));
  f["cell"] = CellId(spec, c);
  return "# fingerprint=" + Hex(Fnv1a64(f.dump())) + "\n";
}

json ExperimentJson(const ExperimentSpec& spec, const TrialBackend& backend, const std::vector<Cell>& cells) {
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
      "each contact moved by an arc length uniform in [-e P, e P], P the perimeter; regions: contacts uniform by "
      "arc length over I, J, K instead";
  j["backend"] = backend.name;
  json objs = json::array();
  for (const auto& o : spec.objects) {
    json jo;
    jo["name"] = o.name;
    jo["file"] = o.file;
    jo["samples"] = o.object.size();
    jo["csv_fnv1a"] = Hex(Fnv1a64(FormatObjectCsv(o.object)));
    if (!o.paper_label.empty()) jo["paper"] = o.paper_label;
    json pub = json::array();
    for (const auto& p : o.published)
      pub.push_back({{"cell_i", p.cell_i}, {"cell_j", p.cell_j}, {"I", p.I}, {"J", p.J}, {"K", p.K},
                     {"shortest", p.shortest}});
    jo["published"] = pub;
    objs.push_back(jo);
  }
  j["objects"] = objs;
  json m;
  m["mu"] = spec.mu;
  json methods = json::array();
  for (Method x : spec.methods) methods.push_back(MethodName(x));
  m["methods"] = methods;
  m["position_error"] = spec.position_error;
  m["magnitude"] = spec.magnitude;
  m["engines"] = spec.engines;
  j["matrix"] = m;
  json engines = json::array();
  for (const auto& e : backend.engines) engines.push_back({{"name", e[0]}, {"version", e[1]}});
  j["engines"] = engines;
  j["protocol"] = ProtocolJson(spec.protocol);
  j["planner"] = {{"method", spec.planner}, {"min_quality", spec.min_quality},
                  {"max_grasps", spec.max_grasps}, {"max_cells", spec.max_cells},
                  {"random_fc_draws", spec.random_fc_draws},
                  {"quality", "Ferrari-Canny largest ball, unit primitive forces, torque / radius of gyration"}};
  j["report"] = {{"plot_magnitude", spec.plot_magnitude}, {"plot_error", spec.plot_error}};
  json jc = json::array();
  for (const Cell& c : cells) {
    const CellLabels l = LabelCell(spec, c);
    jc.push_back({{"id", CellId(spec, c)}, {"object", l.object}, {"mu", l.mu}, {"method", l.method},
                  {"position_error", l.position_error}, {"magnitude", l.magnitude}, {"engine", l.engine},
                  {"fingerprint", Fingerprint(spec, backend, c).substr(14, 16)}});
  }
  j["cells"] = jc;
  return j;
}

json PlanningJson(const ExperimentSpec& spec, const std::vector<std::vector<ObjectPlan>>& plans) {
  json all = json::array();
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    const Object& obj = spec.objects[o].object;
    const int n = obj.size();
    for (size_t m = 0; m < spec.mu.size(); ++m) {
      const ObjectPlan& p = plans[o][m];
      json jp;
      jp["object"] = spec.objects[o].name;
      jp["mu"] = Fmt("%.6g", spec.mu[m]);
      jp["samples"] = n;
      json gs = json::array();
      for (size_t r = 0; r < p.grasps.size(); ++r) {
        const Grasp& g = p.grasps[r];
        json jg;
        jg["rank"] = r + 1;
        if (g.cell_index >= 0) {  // the paper's planner grows grasps from T_pn cells
          jg["cell_i"] = CellRun(p.grasp_cells[r].i, n);
          jg["cell_j"] = CellRun(p.grasp_cells[r].j, n);
          jg["cell_c"] = g.cell_c;
        }
        jg["I"] = FormatInterval(g.I, n);
        jg["J"] = FormatInterval(g.J, n);
        jg["K"] = FormatInterval(g.K, n);
        jg["shortest"] = g.min_region;
        jg["verified"] = g.verified;
        jg["checked_triples"] = g.checked_triples;
        gs.push_back(jg);
      }
      jp["grasps"] = gs;
      if (p.best_computed) {
        if (p.best) {
          jp["best_quality"] = {{"samples", {p.best->samples[0] + 1, p.best->samples[1] + 1, p.best->samples[2] + 1}},
                                {"quality", std::stod(Fmt("%.9g", p.best->quality))}};
        } else {
          jp["best_quality"] = nullptr;
        }
      }
      all.push_back(jp);
    }
  }
  return all;
}

const char* kTrialHeader =
    "object,mu,method,position_error,magnitude,engine,trial,seed,s1,s2,s3,status,analytic_fc,held,"
    "held_directions,directions,max_displacement,max_rotation_deg,note\n";

std::string NoCommas(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ';';
  return s;
}

std::string TrialRow(const CellLabels& l, int trial, std::uint64_t seed, const std::optional<std::array<double, 3>>& s,
                     const TrialOutcome& t) {
  std::ostringstream r;
  r << l.object << ',' << l.mu << ',' << l.method << ',' << l.position_error << ',' << l.magnitude << ',' << l.engine
    << ',' << trial + 1 << ',' << seed << ',';
  if (s) {
    r << Fmt("%.9f", (*s)[0]) << ',' << Fmt("%.9f", (*s)[1]) << ',' << Fmt("%.9f", (*s)[2]) << ',';
  } else {
    r << ",,,";
  }
  if (!s) {
    r << "no_grasp,,,,,,,";
  } else if (!t.valid) {
    r << "rejected,,,,,,," << NoCommas(t.problem);
  } else {
    r << "ok," << (t.analytic_fc ? 1 : 0) << ',' << (t.held ? 1 : 0) << ',' << t.held_directions << ','
      << t.directions << ',' << Fmt("%.6g", t.max_displacement) << ',' << Fmt("%.6g", t.max_rotation_deg) << ',';
  }
  r << '\n';
  return r.str();
}

// The first line of a cell file, or "" when it cannot be read.
std::string FirstLine(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line)) return "";
  return line + "\n";
}

}  // namespace

TrialBackend MakeProtocolBackend(const ExperimentSpec& spec, int threads) {
  TrialBackend b;
  b.name = "protocol";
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
  const sim::ProtocolParams base = spec.protocol;
  b.run = [engines, base](const TrialRequest& r) {
    const sim::Engine& engine = *(*engines)[static_cast<size_t>(r.worker)][static_cast<size_t>(r.engine)];
    sim::ProtocolParams params = base;
    params.magnitude = r.magnitude;
    TrialOutcome out;
    sim::GraspSetup grasp;
    try {
      grasp = sim::PrepareGrasp(*r.object, r.s, r.mu, params, engine.Info().polygon_skin);
    } catch (const InputError& e) {
      out.valid = false;
      out.problem = e.what();
      return out;
    }
    const sim::TrialResult t = sim::RunTrial(engine, *r.object, grasp, params);
    out.analytic_fc = grasp.analytic_fc;
    out.held = t.held;
    out.directions = t.directions;
    out.held_directions = t.held_directions;
    out.max_displacement = t.max_displacement;
    out.max_rotation_deg = t.max_rotation_deg;
    return out;
  };
  return b;
}

int AssembleTrials(const std::string& dir) {
  const json meta = json::parse(ReadText((fs::path(dir) / "experiment.json").string()));
  std::string out = kTrialHeader;
  int missing = 0;
  for (const auto& c : meta.at("cells")) {
    const fs::path p = fs::path(dir) / "cells" / (c.at("id").get<std::string>() + ".csv");
    std::error_code ec;
    const std::string expected = "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n";
    if (!fs::is_regular_file(p, ec) || FirstLine(p.string()) != expected) {
      ++missing;  // absent, or left by a run of another spec
      continue;
    }
    const std::string text = ReadText(p.string());
    // Skip the fingerprint and header lines.
    size_t pos = text.find('\n');
    pos = text.find('\n', pos + 1);
    if (pos != std::string::npos) out += text.substr(pos + 1);
  }
  WriteFileAtomic((fs::path(dir) / "trials.csv").string(), out);
  return missing;
}

RunStats RunExperiment(const ExperimentSpec& spec, const TrialBackend& backend, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir(options.out_dir);
  const std::vector<Cell> cells = EnumerateCells(spec);
  const int threads = std::max(1, options.threads);

  // Objects in engine form, and the plans every method draws from.
  std::vector<sim::SimObject> sim_objects;
  std::vector<std::vector<ObjectPlan>> plans(spec.objects.size());
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    sim_objects.push_back(sim::PrepareObject(spec.objects[o].object));
    for (double mu : spec.mu) plans[o].push_back(PlanObject(spec, static_cast<int>(o), mu));
  }
  WriteFileAtomic((dir / "experiment.json").string(), ExperimentJson(spec, backend, cells).dump(2) + "\n");
  WriteFileAtomic((dir / "planning.json").string(), PlanningJson(spec, plans).dump(2) + "\n");
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    for (size_t m = 0; m < spec.mu.size(); ++m) {
      if (plans[o][m].grasps.empty()) continue;
      const std::string label = spec.objects[o].name + "_mu" + Fmt("%.6g", spec.mu[m]);
      WriteFileAtomic((dir / "figures" / (label + "_regions.svg")).string(),
                      RenderRegionsSvg(spec.objects[o].object, spec.mu[m], plans[o][m].grasps.front(),
                                       spec.objects[o].name + ", mu = " + Fmt("%.6g", spec.mu[m]) +
                                           ": independent regions (rank 1)"));
    }
  }

  RunStats stats;
  int shard_cells = 0;
  for (int ci = 0; ci < static_cast<int>(cells.size()); ++ci)
    if (InShard(ci, options.shard)) ++shard_cells;
  stats.cells = shard_cells;
  int done = 0;
  for (int ci = 0; ci < static_cast<int>(cells.size()); ++ci) {
    if (!InShard(ci, options.shard)) continue;
    ++done;
    const Cell& c = cells[static_cast<size_t>(ci)];
    const CellLabels l = LabelCell(spec, c);
    const fs::path path = dir / "cells" / (CellId(spec, c) + ".csv");
    const std::string fingerprint = Fingerprint(spec, backend, c);
    if (!options.restart && FirstLine(path.string()) == fingerprint) {
      ++stats.cells_resumed;
      continue;
    }
    const auto cell_start = std::chrono::steady_clock::now();
    const sim::SimObject& object = sim_objects[static_cast<size_t>(c.object)];
    const ObjectPlan& plan = plans[static_cast<size_t>(c.object)][static_cast<size_t>(c.mu)];
    const double mu = spec.mu[static_cast<size_t>(c.mu)];
    const double error = c.error < 0 ? 0.0 : spec.position_error[static_cast<size_t>(c.error)];
    std::vector<std::string> rows(static_cast<size_t>(spec.trials));
    std::vector<int> held(static_cast<size_t>(spec.trials), 0);
    std::atomic<int> next{0};
    std::mutex error_mutex;
    std::exception_ptr failure;
    auto work = [&](int worker) {
      try {
        for (int t = next++; t < spec.trials; t = next++) {
          const std::uint64_t seed = CellTrialSeed(spec.seed, l, t);
          const auto s = PlaceContacts(spec, object, plan, c.method, mu, error, seed);
          TrialOutcome outcome;
          if (s) {
            TrialRequest req;
            req.worker = worker;
            req.engine = c.engine;
            req.object = &object;
            req.mu = mu;
            req.s = *s;
            req.magnitude = spec.magnitude[static_cast<size_t>(c.magnitude)];
            outcome = backend.run(req);
          }
          held[static_cast<size_t>(t)] = s && outcome.valid && outcome.held ? 1 : 0;
          rows[static_cast<size_t>(t)] = TrialRow(l, t, seed, s, outcome);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!failure) failure = std::current_exception();
        next = spec.trials;
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
    work(0);
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
    std::string text = fingerprint + kTrialHeader;
    for (const auto& r : rows) text += r;
    WriteFileAtomic(path.string(), text);
    stats.trials_run += spec.trials;
    if (!options.quiet) {
      int h = 0;
      for (int x : held) h += x;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - cell_start).count();
      std::fprintf(stderr, "[%d/%d] %s: %d/%d held (%.2f s)\n", done, shard_cells, RowName(l).c_str(), h,
                   spec.trials, secs);
    }
  }
  AssembleTrials(dir.string());
  WriteReport(dir.string());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

int MergeExperiments(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("merge: no input folders");
  std::string meta_text, plan_text;
  for (const auto& d : dirs) {
    const fs::path m = fs::path(d) / "experiment.json";
    std::error_code ec;
    if (!fs::is_regular_file(m, ec)) throw InputError(d + ": not an experiment output (no experiment.json)");
    const std::string mt = ReadText(m.string());
    const std::string pt = ReadText((fs::path(d) / "planning.json").string());
    if (meta_text.empty()) {
      meta_text = mt;
      plan_text = pt;
    } else if (mt != meta_text || pt != plan_text) {
      throw InputError(d + ": experiment.json or planning.json differs from " + dirs.front() +
                       " (a different spec, seed or engine build)");
    }
  }
  const fs::path out(out_dir);
  WriteFileAtomic((out / "experiment.json").string(), meta_text);
  WriteFileAtomic((out / "planning.json").string(), plan_text);
  const json meta = json::parse(meta_text);
  for (const auto& c : meta.at("cells")) {
    const std::string name = c.at("id").get<std::string>() + ".csv";
    for (const auto& d : dirs) {
      const fs::path p = fs::path(d) / "cells" / name;
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) {
        if (fs::weakly_canonical(p, ec) != fs::weakly_canonical(out / "cells" / name, ec))
          WriteFileAtomic((out / "cells" / name).string(), ReadText(p.string()));
        break;
      }
    }
  }
  // Figures come from planning, identical in every shard: copy the first's.
  const fs::path figures = fs::path(dirs.front()) / "figures";
  std::error_code ec;
  if (fs::is_directory(figures, ec)) {
    for (const auto& e : fs::directory_iterator(figures)) {
      const fs::path target = out / "figures" / e.path().filename();
      if (fs::weakly_canonical(e.path(), ec) != fs::weakly_canonical(target, ec))
        WriteFileAtomic(target.string(), ReadText(e.path().string()));
    }
  }
  const int missing = AssembleTrials(out.string());
  WriteReport(out.string());
  return missing;
}

}  // namespace trigrasp::experiment
