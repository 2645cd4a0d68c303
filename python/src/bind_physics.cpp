/// trigrasp.simulate, validate, judge and engines: the physics reports the
/// CLI's simulate, validate and judge commands write (sim/report), with
/// their options read by the same library functions.

#include "bindings.hpp"
#include "long_call.hpp"

#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/judge_report.hpp"
#include "trigrasp/sim_report/simulate_report.hpp"
#include "trigrasp/sim_report/validate_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;

namespace trigrasp::python {
namespace {

// An engine argument: a name, a comma list, or a sequence of names, as the text --engine takes.
std::string EngineText(const py::object& engine) {
  if (py::isinstance<py::str>(engine)) return engine.cast<std::string>();
  return sim::EngineListText(engine.cast<std::vector<std::string>>());
}

py::dict ArmDict(const sim::ArmSummary& a) {
  return py::dict("trials"_a = a.trials, "held"_a = a.held, "held_rate"_a = a.held_rate,
                  "ci95"_a = py::make_tuple(a.ci95.first, a.ci95.second), "analytic_fc"_a = a.analytic_fc,
                  "analytic_rate"_a = a.analytic_rate, "agree"_a = a.agree, "agreement"_a = a.agreement);
}

py::dict EngineDict(const sim::EngineInfo& e) {
  return py::dict("name"_a = e.name, "version"_a = e.version, "planar_native"_a = e.planar_native,
                  "polygon_skin"_a = e.polygon_skin);
}

const std::string& FileText(const std::vector<sim::ReportFile>& files, const std::string& name) {
  for (const auto& [path, text] : files) {
    if (path.size() >= name.size() && path.compare(path.size() - name.size(), name.size(), name) == 0) return text;
  }
  throw std::runtime_error("report without " + name);
}

struct PyValidate {
  sim::ValidateReport report;
};
struct PyJudge {
  sim::JudgeReport report;
};
struct PySimulate {
  sim::SimulateReport report;
};

// engines() and simulate() with its SimulateReport.
void BindEnginesAndSimulate(py::module_& m) {
  m.def(
      "engines",
      [] {
        py::list out;
        for (const std::string& name : sim::AvailableEngines()) out.append(EngineDict(sim::MakeEngine(name)->Info()));
        return out;
      },
      "The physics engines compiled in, the default first: a list of dicts with name, version, planar_native "
      "(False when the plane is a constraint of a 3D engine) and polygon_skin (the collision skin the engine keeps "
      "outside polygon faces, engine units).");

  py::class_<PySimulate>(m, "SimulateReport", "What simulate() returns.")
      .def_property_readonly(
          "held", [](const PySimulate& s) { return s.report.held; }, "Held in every engine.")
      .def_property_readonly(
          "agree", [](const PySimulate& s) { return s.report.agree; }, "Every engine gave the first one's verdict.")
      .def_property_readonly(
          "json", [](const PySimulate& s) { return s.report.json; },
          "The JSON text `trigrasp simulate --json -` writes (one engine: its run; more: the verdicts and every run).")
      .def_property_readonly(
          "data", [](const PySimulate& s) { return JsonLoads(s.report.json); }, "The JSON as a dict.")
      .def_property_readonly(
          "summary", [](const PySimulate& s) { return s.report.summary; }, "The lines the command prints.")
      .def(
          "per_direction",
          [](const PySimulate& s, int engine) {
            py::object data = JsonLoads(s.report.json);
            py::object run = s.report.runs.size() == 1 ? data : data["runs"][py::int_(engine)];
            return RecordColumns(run["per_direction"].cast<py::list>());
          },
          "engine"_a = 0,
          "The per-direction outcomes of the engine-th engine as a dict of arrays, one per key of the JSON's "
          "per_direction records: direction (D, 3), held, contact_kept, max_displacement, max_rotation_deg and, with "
          "sweep, breaking_magnitude (relative to the grip force).");

  m.def(
      "simulate",
      [](const PyObjectData& obj, double mu, const std::vector<double>& contacts, const py::object& engine,
         double magnitude, int directions, bool sweep) {
        const std::vector<std::string> names = sim::ParseEngineList(EngineText(engine));
        const double checked_mu = ParsePositiveNumber("--mu", Shortest(mu));
        std::string contacts_text;
        for (size_t i = 0; i < contacts.size(); ++i) {
          if (i > 0) contacts_text += ',';
          contacts_text += Shortest(contacts[i]);
        }
        const auto s = sim::ParseContacts(contacts_text);
        sim::ProtocolParams params;
        params.directions = directions;
        params = sim::WithMagnitudeOption(params, Shortest(magnitude));
        const sim::EngineSet set(names);
        return PySimulate{RunLongCall(py::none(), "simulate", [&](const sim::ReportControl&) {
          return sim::RunSimulateReport(set.Pointers(), obj.object, obj.source, s, checked_mu, params,
                                        sweep ? std::optional<sim::BreakingSweep>(sim::BreakingSweep{}) : std::nullopt);
        })};
      },
      "obj"_a, "mu"_a, "contacts"_a, "engine"_a = "box2d", "magnitude"_a = 0.05, "directions"_a = 26, "sweep"_a = false,
      "Simulates one grasp against every disturbance direction, as `trigrasp simulate` does: contacts three 1-based "
      "boundary positions in [1, N+1) (12.5 is halfway from sample 12 to 13); engine a name, a comma list or a "
      "list of names (each simulated, compared); magnitude of the disturbance relative to the grip force; with "
      "sweep, also the breaking magnitude of every direction. Returns a SimulateReport. Raises InputError for "
      "bad input (the CLI's message) and Error for a failure of the engine.");
}

// validate() and its ValidateReport.
void BindValidate(py::module_& m) {
  py::class_<PyValidate>(m, "ValidateReport", "What validate() returns.")
      .def_property_readonly(
          "json", [](const PyValidate& v) { return v.report.json; }, "The JSON text `trigrasp validate --json` writes.")
      .def_property_readonly(
          "data", [](const PyValidate& v) { return JsonLoads(v.report.json); }, "The JSON as a dict.")
      .def_property_readonly(
          "csv", [](const PyValidate& v) { return v.report.csv; }, "The CSV text `trigrasp validate --csv` writes.")
      .def_property_readonly(
          "trials", [](const PyValidate& v) { return CsvColumns(v.report.csv); },
          "One row per trial as a dict of numpy arrays, one per column of the CSV (with two engines, an engine "
          "column).")
      .def_property_readonly(
          "summary", [](const PyValidate& v) { return v.report.summary; }, "The lines the command prints.")
      .def_property_readonly(
          "results",
          [](const PyValidate& v) {
            py::list out;
            for (size_t e = 0; e < v.report.results.size(); ++e) {
              const sim::ValidationResult& r = v.report.results[e];
              out.append(py::dict("engine"_a = EngineDict(v.report.engines[e]), "found"_a = r.found,
                                  "regions"_a = ArmDict(r.regions_summary),
                                  "baseline"_a = ArmDict(r.baseline_summary)));
            }
            return out;
          },
          "Per engine: a dict with engine (as engines() gives it), found (a grasp with certified arcs existed), "
          "regions and baseline (the counts of each arm: trials, held, held_rate, ci95 (Wilson 95%), analytic_fc, "
          "analytic_rate, agree, agreement).")
      .def_property_readonly(
          "agreement",
          [](const PyValidate& v) -> py::object {
            if (v.report.results.size() < 2) return py::none();
            const sim::Agreement& a = v.report.agreement;
            return py::dict("trials"_a = a.trials, "agree"_a = a.agree, "rate"_a = a.rate, "decidable"_a = a.decidable,
                            "decidable_agree"_a = a.decidable_agree, "decidable_rate"_a = a.decidable_rate,
                            "unpaired"_a = v.report.unpaired);
          },
          "Two engines: the agreement of the paired trials; None for one engine.");

  m.def(
      "validate",
      [](const PyObjectData& obj, double mu, const std::string& method, std::optional<double> min_quality,
         long long trials, unsigned long long seed, double magnitude, const py::object& engine, int threads,
         const py::object& progress, double friction_margin) {
        const std::vector<std::string> names = sim::ParseEngineList(EngineText(engine));
        sim::ValidationConfig given;
        given.trials = trials;
        given.seed = seed;
        given.threads = threads;
        const sim::ValidationConfig config = sim::ValidationConfigFromOptions(given, Shortest(mu), Shortest(magnitude));
        const sim::EngineSet set(names);
        sim::ValidateOptions options;
        options.object_path = obj.source;
        options.method = method;
        options.min_quality = min_quality;
        options.friction_margin = friction_margin;
        return PyValidate{RunLongCall(progress, "validate", [&](const sim::ReportControl& control) {
          return sim::RunValidateReport(set.Pointers(), obj.object, config, options, control);
        })};
      },
      "obj"_a, "mu"_a, "method"_a = "optimal", "min_quality"_a = py::none(), "trials"_a = 200, "seed"_a = 1,
      "magnitude"_a = 0.05, "engine"_a = "box2d", "threads"_a = 0, "progress"_a = py::none(), "friction_margin"_a = 0.0,
      "Plans obj and simulates trials with every finger uniform on its certified arc, plus the perturbed-centre "
      "baseline, as `trigrasp validate` does: trials per arm, seed of the run (each trial's seed derives from it, so "
      "the numbers do not depend on threads), magnitude of the disturbance, engine one name or two to pair, "
      "min_quality None for the Q the magnitude calls for, friction_margin D: plan at mu (1 - D). progress(phase, "
      "done, total) is called in the calling "
      "thread as trials finish. Releases the GIL; Ctrl-C stops it (no new trial starts) and raises "
      "KeyboardInterrupt. Returns a ValidateReport; raises InputError for bad input (the CLI's message).");
}

// judge() and its JudgeReport.
void BindJudge(py::module_& m) {
  py::class_<PyJudge>(m, "JudgeReport", "What judge() returns.")
      .def_property_readonly(
          "json", [](const PyJudge& j) { return FileText(j.report.files, "judge.json"); },
          "The text of judge.json (every trial).")
      .def_property_readonly(
          "data", [](const PyJudge& j) { return JsonLoads(FileText(j.report.files, "judge.json")); },
          "judge.json as a dict.")
      .def_property_readonly(
          "markdown", [](const PyJudge& j) { return FileText(j.report.files, "judge.md"); }, "The text of judge.md.")
      .def_property_readonly(
          "summary", [](const PyJudge& j) { return j.report.summary; }, "The lines the command prints.")
      .def_property_readonly(
          "trials",
          [](const PyJudge& j) {
            py::object data = JsonLoads(FileText(j.report.files, "judge.json"));
            return py::dict("random"_a = RecordColumns(data["b_random_triples"]["trials"].cast<py::list>()),
                            "threshold"_a = RecordColumns(data["c_friction_threshold"]["trials"].cast<py::list>()),
                            "vertex"_a = RecordColumns(data["d_undecidable"]["vertex_trials"].cast<py::list>()));
          },
          "The labelled trials of checks (b) random, (c) threshold and (d) vertex, each a dict of numpy arrays, one "
          "per key of judge.json's trial records (object, s (T, 3), mu, analytic_fc, label, held, ...).")
      .def_property_readonly(
          "passed",
          [](const PyJudge& j) {
            return py::dict("disc_torque"_a = j.report.disc.pass, "random_triples"_a = j.report.random.pass,
                            "friction_threshold"_a = j.report.threshold.pass);
          },
          "Whether checks (a), (b) and (c) passed.");

  m.def(
      "judge",
      [](const std::vector<PyObjectData>& objects, const std::optional<std::filesystem::path>& out,
         unsigned long long seed, int threads, const std::string& engine, long long triples,
         long long threshold_triples, long long vertex_triples, const py::object& progress) {
        const sim::JudgeOptions options{.seed = seed,
                                        .threads = threads,
                                        .triples = triples,
                                        .threshold_triples = threshold_triples,
                                        .vertex_triples = vertex_triples};
        const sim::JudgeConfig config = options.Config();
        const auto judge_engine = sim::MakeEngine(sim::ParseJudgeEngine(engine));
        std::vector<Object> extra;
        extra.reserve(objects.size());
        for (const PyObjectData& o : objects) extra.push_back(o.object);
        PyJudge result{RunLongCall(progress, "judge", [&](const sim::ReportControl& control) {
          return sim::RunJudgeReport(*judge_engine, extra, config, out ? out->string() : std::string("results/judge"),
                                     control);
        })};
        if (out) WriteFilesAtomic(result.report.files);
        return result;
      },
      "objects"_a = std::vector<PyObjectData>{}, "out"_a = py::none(), "seed"_a = 1, "threads"_a = 0,
      "engine"_a = "box2d", "triples"_a = sim::JudgeOptions{}.triples,
      "threshold_triples"_a = sim::JudgeOptions{}.threshold_triples,
      "vertex_triples"_a = sim::JudgeOptions{}.vertex_triples, "progress"_a = py::none(),
      "Checks the physics judge against theory in one engine, as `trigrasp judge` does, on its built-in objects and "
      "objects (a list of Object, named uniquely): (a) disc torque, (b) labelled random triples, (c) the friction "
      "threshold, (d) undecidable grasps. With out, writes judge.json and judge.md there. Releases the GIL; Ctrl-C "
      "raises KeyboardInterrupt. Returns a JudgeReport.");
}

}  // namespace

void BindPhysics(py::module_& m) {
  BindEnginesAndSimulate(m);
  BindValidate(m);
  BindJudge(m);
}

}  // namespace trigrasp::python
