/// trigrasp.plan and its Plan and Grasp: the planner `trigrasp plan` runs
/// (MakeRegionPlanner) with the options it takes, and the report it writes
/// (FormatPlanJson, FormatPlanReport, RenderPlanFigures).

#include "bindings.hpp"
#include "long_call.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner_report/plan_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <pybind11/numpy.h>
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

/// A plan with the object and request it answers, for its report.
struct PyPlan {
  PyObjectData object;
  Plan plan;
  PlanRequest request;
};

/// One grasp of a plan.
struct PyGrasp {
  IndependentRegions grasp;
  int n = 0;                       ///< Samples of the object.
  std::optional<int> upper_bound;  ///< optimal: the plan's proven bound on the shortest region.
};

// A run of samples as every output gives it: 1-based (first, last), last < first when it wraps.
py::tuple Run1(const CyclicInterval& run, int n) { return py::make_tuple(run.first + 1, run.last(n) + 1); }

std::optional<int> UpperBound(const PyPlan& p) {
  if (p.plan.method == "paper" || p.request.grasps == 0) return std::nullopt;
  return p.plan.upper_bound;
}

// Grasp, the certified grasp of a Plan.
void BindGrasp(py::module_& m) {
  py::class_<PyGrasp>(m, "Grasp",
                      "A certified grasp: three independent regions I, J, K (any sample of each gives a force-closure "
                      "grasp) and the certified arcs of the polygon the fingers may land on.")
      .def_property_readonly(
          "I", [](const PyGrasp& g) { return Run1(g.grasp.I, g.n); },
          "Region of the first finger: 1-based (first, last) samples, last < first when it wraps.")
      .def_property_readonly(
          "J", [](const PyGrasp& g) { return Run1(g.grasp.J, g.n); }, "Region of the second finger, as I.")
      .def_property_readonly(
          "K", [](const PyGrasp& g) { return Run1(g.grasp.K, g.n); }, "Region of the third finger, as I.")
      .def_property_readonly(
          "sizes", [](const PyGrasp& g) { return py::make_tuple(g.grasp.I.count, g.grasp.J.count, g.grasp.K.count); },
          "Samples in I, J and K.")
      .def_property_readonly(
          "min_region", [](const PyGrasp& g) { return g.grasp.min_region; },
          "Samples in the shortest of I, J and K (the planners' objective).")
      .def_property_readonly(
          "verified", [](const PyGrasp& g) { return g.grasp.verified; },
          "Whether every |I| x |J| x |K| sample triple was certified force closure (always true in a plan).")
      .def_property_readonly(
          "checked_triples", [](const PyGrasp& g) { return g.grasp.checked_triples; },
          "Triples the certification proved.")
      .def_property_readonly(
          "arcs_certified", [](const PyGrasp& g) { return g.grasp.arcs_certified; },
          "Whether the arc certificate holds (then arcs is set).")
      .def_property_readonly(
          "arcs",
          [](const PyGrasp& g) -> py::object {
            if (!g.grasp.arcs_certified) return py::none();
            py::array_t<double> out({py::ssize_t{3}, py::ssize_t{2}});
            auto view = out.mutable_unchecked<2>();
            for (py::ssize_t f = 0; f < 3; ++f) {
              view(f, 0) = g.grasp.arcs[static_cast<size_t>(f)].begin;
              view(f, 1) = g.grasp.arcs[static_cast<size_t>(f)].end(g.n);
            }
            return out;
          },
          "The certified arcs of I, J, K as a (3, 2) array of 1-based positions (begin, end) in [1, N+1), end < "
          "begin when an arc wraps (the positions simulate's contacts take); None when not certified.")
      .def_property_readonly(
          "arc_lengths",
          [](const PyGrasp& g) -> py::object {
            if (!g.grasp.arcs_certified) return py::none();
            std::vector<double> lengths;
            lengths.reserve(3);
            for (const PositionArc& arc : g.grasp.arcs) lengths.push_back(arc.length);
            return py::array_t<double>(3, lengths.data());
          },
          "Positions each certified arc covers, a (3,) array; None when not certified.")
      .def_property_readonly(
          "upper_bound", [](const PyGrasp& g) { return g.upper_bound; },
          "optimal: the plan's proven upper bound on the shortest region of any grasp (samples); None for paper.")
      .def_property_readonly(
          "gap",
          [](const PyGrasp& g) -> std::optional<int> {
            if (!g.upper_bound) return std::nullopt;
            return *g.upper_bound - g.grasp.min_region;
          },
          "optimal: upper_bound - min_region, the proven optimality gap of this grasp (0: optimal); None for paper.")
      .def("__repr__", [](const PyGrasp& g) {
        const auto text = [&](const CyclicInterval& r) {
          return "[" + std::to_string(r.first + 1) + ", " + std::to_string(r.last(g.n) + 1) + "]";
        };
        return "<trigrasp.Grasp I=" + text(g.grasp.I) + " J=" + text(g.grasp.J) + " K=" + text(g.grasp.K) +
               " min_region=" + std::to_string(g.grasp.min_region) + ">";
      });
}

// Plan and plan().
void BindPlanAndPlan(py::module_& m) {
  py::class_<PyPlan>(m, "Plan", "What plan() returns: the T_pn cells, the certified grasps best first, the bound.")
      .def_property_readonly(
          "method", [](const PyPlan& p) { return p.plan.method; }, "'optimal' or 'paper'.")
      .def_property_readonly(
          "mu", [](const PyPlan& p) { return p.plan.mu; }, "Friction coefficient.")
      .def_property_readonly(
          "friction_margin", [](const PyPlan& p) { return p.plan.friction_margin; },
          "D: the grasps were planned at mu (1 - D).")
      .def_property_readonly(
          "min_quality", [](const PyPlan& p) { return p.plan.min_quality; }, "Q every triple of a grasp satisfies.")
      .def_property_readonly(
          "cells",
          [](const PyPlan& p) {
            const int n = p.object.object.size();
            const std::vector<Cell>& cells = p.plan.partition->cells;
            const auto count = static_cast<py::ssize_t>(cells.size());
            py::array_t<int> i({count, py::ssize_t{2}}), j({count, py::ssize_t{2}}), c(count);
            auto vi = i.mutable_unchecked<2>();
            auto vj = j.mutable_unchecked<2>();
            auto vc = c.mutable_unchecked<1>();
            for (py::ssize_t r = 0; r < count; ++r) {
              const Cell& cell = cells[static_cast<size_t>(r)];
              vi(r, 0) = cell.i.first + 1;
              vi(r, 1) = cell.i.last(n) + 1;
              vj(r, 0) = cell.j.first + 1;
              vj(r, 1) = cell.j.last(n) + 1;
              vc(r) = cell.c;
            }
            return py::dict("i"_a = i, "j"_a = j, "c"_a = c);
          },
          "The cells of T_pn as a dict of arrays: 'i' and 'j' (M, 2) 1-based (first, last) runs of the two "
          "contacts, 'c' (M,) the index C of each cell (0..4), as `plan --json` lists them.")
      .def_property_readonly(
          "grasps",
          [](const PyPlan& p) {
            std::vector<PyGrasp> out;
            out.reserve(p.plan.grasps.size());
            for (const IndependentRegions& g : p.plan.grasps) out.push_back({g, p.object.object.size(), UpperBound(p)});
            return out;
          },
          "The certified grasps, best first (list of Grasp).")
      .def_property_readonly("upper_bound", &UpperBound,
                             "optimal: a proven upper bound on the shortest region of any grasp (samples); None for "
                             "paper or grasps=0.")
      .def_property_readonly(
          "gap",
          [](const PyPlan& p) -> std::optional<int> {
            const auto bound = UpperBound(p);
            if (!bound || p.plan.grasps.empty()) return std::nullopt;
            return *bound - p.plan.grasps.front().min_region;
          },
          "optimal: the optimality gap of the best grasp (0 when the optimum is proven); None for paper.")
      .def_property_readonly(
          "boxes", [](const PyPlan& p) { return p.plan.nodes; }, "optimal: boxes the search evaluated.")
      .def_property_readonly(
          "timings",
          [](const PyPlan& p) {
            const PlanTimings& t = p.plan.timings;
            return py::dict("partition"_a = t.partition, "regions"_a = t.regions, "arcs"_a = t.arcs,
                            "total"_a = t.total);
          },
          "Wall times of the stages in seconds: partition (T_pn), regions, arcs (the arc certificates, summed), "
          "total.")
      .def(
          "to_json", [](const PyPlan& p) { return FormatPlanJson(p.object.object, p.plan, p.request); },
          "The JSON text `trigrasp plan --json -` writes for the same object and options (its timings_us line "
          "holds this run's times).")
      .def(
          "report", [](const PyPlan& p) { return FormatPlanReport(p.object.object, p.plan, p.request); },
          "The paper-style text report `trigrasp plan` prints.")
      .def(
          "write_figures",
          [](const PyPlan& p, const std::filesystem::path& dir) {
            WriteFilesAtomic(RenderPlanFigures(p.object.object, p.plan, p.request, dir.string()));
          },
          "dir"_a, "Writes the figures of `plan --svg DIR`: ppn.svg, tpn.svg and regions-R.svg per grasp.")
      .def("__repr__", [](const PyPlan& p) {
        return "<trigrasp.Plan " + p.plan.method + ", mu " + Shortest(p.plan.mu) + ", " +
               std::to_string(p.plan.grasps.size()) + " grasps>";
      });

  m.def(
      "plan",
      [](const PyObjectData& obj, double mu, const std::string& method, int grasps, std::optional<double> min_quality,
         int threads, long long budget, int cells, const py::object& progress, double friction_margin) {
        const double checked_mu = ParsePositiveNumber("--mu", Shortest(mu));
        PlannerOptions options{.with_partition = true, .threads = 0};
        options.max_grasps = grasps;
        options.min_quality = min_quality.value_or(0.0);
        options.threads = threads;
        options.node_budget = budget;
        options.max_cells = cells;
        options.friction_margin = friction_margin;
        const auto planner = MakeRegionPlanner(method);
        const std::string label = obj.source.empty() ? obj.object.name : ObjectFileLabel(obj.source);
        const PlanRequest request{label, obj.source, grasps, cells, budget};
        Plan plan = RunLongCall(
            progress, "plan", [&](const sim::ReportControl&) { return planner->Run(obj.object, checked_mu, options); });
        return PyPlan{obj, std::move(plan), request};
      },
      "obj"_a, "mu"_a, "method"_a = "optimal", "grasps"_a = 3, "min_quality"_a = py::none(), "threads"_a = 0,
      "budget"_a = PlannerOptions{}.node_budget, "cells"_a = PlannerOptions{}.max_cells, "progress"_a = py::none(),
      "friction_margin"_a = 0.0,
      "Plans certified independent regions of obj at friction mu, as `trigrasp plan` does: method 'optimal' (the "
      "largest certified regions, with the proven gap when the search budget runs out) or 'paper' (T_pn + "
      "Algorithm 2, on its first `cells` cells of maximum C); grasps to return (0: T_pn only); min_quality Q: every "
      "triple of a grasp has a Ferrari-Canny quality >= Q (None: 0, plain force closure); friction_margin D in [0, 1): "
      "plan at mu (1 - D), as `plan --friction-margin`; threads (0: every core; "
      "the plan is the same for every value). The GIL is released while it plans; a Ctrl-C is raised as "
      "KeyboardInterrupt when the plan returns (the planner has no stop). Raises InputError for mu <= 0 or not "
      "finite, an unknown method or a bad option.");
}

}  // namespace

void BindPlan(py::module_& m) {
  BindGrasp(m);
  BindPlanAndPlan(m);
}

}  // namespace trigrasp::python
