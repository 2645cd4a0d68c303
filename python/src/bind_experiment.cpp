/// trigrasp.run_experiment and load_experiment: the experiment command's
/// run (RunExperiment on the protocol back end) and the files of its folder.

#include "bindings.hpp"
#include "long_call.hpp"

#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/parallel.hpp"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;

namespace trigrasp::python {
namespace {

/// An experiment folder as load_experiment reads it.
struct PyExperiment {
  std::string dir;
  py::dict stats;  ///< run_experiment: what the run did; empty for load_experiment.
};

std::string FolderFile(const std::string& dir, const std::string& name) {
  return ReadFileText((std::filesystem::path(dir) / name).string());
}

py::dict StatsDict(const experiment::RunStats& s, const std::string& line) {
  return py::dict("cells"_a = s.cells, "cells_resumed"_a = s.cells_resumed, "cells_from_trials"_a = s.cells_from_trials,
                  "cells_rerun"_a = s.cells_rerun, "trials_run"_a = s.trials_run, "interrupted"_a = s.interrupted,
                  "cells_missing"_a = s.cells_missing, "seconds"_a = s.seconds, "line"_a = line);
}

}  // namespace

void BindExperiment(py::module_& m) {
  py::class_<PyExperiment>(m, "Experiment",
                           "An experiment folder (what `trigrasp experiment` writes), read from its files.")
      .def_property_readonly(
          "dir", [](const PyExperiment& e) { return e.dir; }, "The folder.")
      .def_property_readonly(
          "stats", [](const PyExperiment& e) { return e.stats; },
          "run_experiment: what the run did (cells, cells_resumed, cells_rerun, trials_run, cells_missing, seconds, "
          "line: the line the command ends with); empty for load_experiment.")
      .def_property_readonly(
          "meta", [](const PyExperiment& e) { return JsonLoads(FolderFile(e.dir, "experiment.json")); },
          "experiment.json as a dict: every parameter, the matrix and the engines.")
      .def_property_readonly(
          "trials", [](const PyExperiment& e) { return CsvColumns(FolderFile(e.dir, "trials.csv")); },
          "trials.csv as a dict of numpy arrays, one per column (object, mu, method, position_error, magnitude, "
          "engine, trial, seed, s1, s2, s3, status, analytic_fc, held, ...).")
      .def_property_readonly(
          "cells", [](const PyExperiment& e) { return CsvColumns(FolderFile(e.dir, "summary.csv")); },
          "summary.csv as a dict of numpy arrays: one row per cell with its held rate and Wilson 95% interval.")
      .def_property_readonly(
          "analysis", [](const PyExperiment& e) { return JsonLoads(FolderFile(e.dir, "analysis.json")); },
          "analysis.json as a dict.")
      .def_property_readonly(
          "thresholds",
          [](const PyExperiment& e) {
            py::object a = JsonLoads(FolderFile(e.dir, "analysis.json"));
            return py::dict("target"_a = a["target"], "pooled"_a = a["pooled"], "per_object"_a = a["per_object"]);
          },
          "The positioning error at which each method's held rate falls below the target (analysis.json): target, "
          "pooled and per_object, lists of dicts with estimate, low, high and the cell they belong to.")
      .def_property_readonly(
          "pairwise",
          [](const PyExperiment& e) {
            return RecordColumns(JsonLoads(FolderFile(e.dir, "analysis.json"))["pairwise"].cast<py::list>());
          },
          "The pairwise sign tests between methods (analysis.json) as a dict of numpy arrays: a, b, strata, wins_a, "
          "wins_b, ties, held_a, valid_a, held_b, valid_b, p, p_holm, ...")
      .def("__repr__", [](const PyExperiment& e) { return "<trigrasp.Experiment '" + e.dir + "'>"; });

  m.def(
      "load_experiment",
      [](const std::filesystem::path& dir) {
        return PyExperiment{dir.string(), py::dict()};
      },
      "dir"_a,
      "The experiment folder dir (written by run_experiment or `trigrasp experiment`). Its files are read when "
      "an attribute is asked for; a missing one raises InputError naming it.");

  m.def(
      "run_experiment",
      [](const std::filesystem::path& spec_path, const std::optional<std::filesystem::path>& out,
         const std::optional<std::string>& shard, int threads, bool restart, const py::object& progress,
         const py::object& log) {
        const experiment::Shard parsed = experiment::ParseShard(shard.value_or("1/1"));
        CheckThreads(threads);
        const experiment::ExperimentSpec spec = experiment::ReadSpec(spec_path.string());
        experiment::RunOptions options;
        options.out_dir = out ? out->string() : "results/" + spec.name;
        options.shard = parsed;
        options.threads = ResolveThreads(threads);
        options.restart = restart;
        std::mutex lines_mutex;
        std::vector<std::string> lines;
        options.log = [&](const std::string& line) {
          const std::lock_guard<std::mutex> lock(lines_mutex);
          lines.push_back(line);
        };
        const auto stats = RunLongCall(progress, "experiment " + spec.name, [&](const sim::ReportControl& control) {
          experiment::RunOptions run = options;
          run.control = RunControl{control.stop, control.progress};
          return experiment::RunExperiment(spec, experiment::MakeProtocolBackend(spec, run.threads), run);
        });
        if (!log.is_none()) {
          for (const std::string& line : lines) log(line);
        }
        return PyExperiment{options.out_dir, StatsDict(stats, experiment::RunStatsLine(spec, options, stats))};
      },
      "spec_path"_a, "out"_a = py::none(), "shard"_a = py::none(), "threads"_a = 0, "restart"_a = false,
      "progress"_a = py::none(), "log"_a = py::none(),
      "Runs the robustness experiment of a TOML spec (docs/experiments.md) as `trigrasp experiment` does: into "
      "out (default results/<spec name>), resuming from its finished cells unless restart; shard 'k/n' runs one "
      "slice; threads 0 for every core (the bytes do not depend on it). progress(phase, done, total) follows the "
      "trials; log(line) receives the per-cell lines after the run (nothing is printed). Releases the GIL; Ctrl-C "
      "stops it, the finished cells and a partial trials.csv and report are written, and KeyboardInterrupt is "
      "raised (a rerun resumes). Returns the Experiment of out with its stats.");
}

}  // namespace trigrasp::python
