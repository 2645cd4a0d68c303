/// The Python module trigrasp: thin pybind11 bindings over the libraries
/// (docs/python.md). Every number comes from the library function the CLI
/// calls; the bindings convert arguments and results and nothing else.

#include "bindings.hpp"

#include "trigrasp/sim/protocol.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <charconv>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;

namespace trigrasp::python {
namespace {

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (size_t start = 0;;) {
    const size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

template <class T>
bool ParseWhole(std::string_view text, T& value) {
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

// One column's values as the narrowest of int64, uint64, float64 and str.
py::object ColumnArray(const std::vector<std::string_view>& values) {
  std::vector<std::int64_t> ints(values.size());
  bool all_int = true;
  for (size_t r = 0; r < values.size() && all_int; ++r) all_int = ParseWhole(values[r], ints[r]);
  if (all_int) return py::array_t<std::int64_t>(static_cast<py::ssize_t>(ints.size()), ints.data());
  std::vector<std::uint64_t> uints(values.size());
  bool all_uint = true;
  for (size_t r = 0; r < values.size() && all_uint; ++r) all_uint = ParseWhole(values[r], uints[r]);
  if (all_uint) return py::array_t<std::uint64_t>(static_cast<py::ssize_t>(uints.size()), uints.data());
  std::vector<double> reals(values.size());
  bool all_real = true;
  for (size_t r = 0; r < values.size() && all_real; ++r) all_real = ParseWhole(values[r], reals[r]);
  if (all_real) return py::array_t<double>(static_cast<py::ssize_t>(reals.size()), reals.data());
  py::list text;
  for (const auto& v : values) text.append(py::str(v.data(), v.size()));
  return py::module_::import("numpy").attr("array")(text, "dtype"_a = "str");
}

}  // namespace

py::dict CsvColumns(const std::string& csv_text) {
  std::vector<std::string_view> lines;
  const std::string_view text(csv_text);
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty() && line.front() != '#') lines.push_back(line);
    start = end + 1;
  }
  py::dict columns;
  if (lines.empty()) return columns;
  const std::vector<std::string_view> header = SplitFields(lines[0]);
  std::vector<std::vector<std::string_view>> values(header.size());
  for (size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string_view> fields = SplitFields(lines[r]);
    if (fields.size() != header.size()) {
      throw InputError("CSV line " + std::to_string(r + 1) + ": " + std::to_string(fields.size()) +
                       " fields, the header has " + std::to_string(header.size()));
    }
    for (size_t c = 0; c < fields.size(); ++c) values[c].push_back(fields[c]);
  }
  for (size_t c = 0; c < header.size(); ++c) {
    columns[py::str(header[c].data(), header[c].size())] = ColumnArray(values[c]);
  }
  return columns;
}

py::dict RecordColumns(const py::list& records) {
  py::dict columns;
  if (records.empty()) return columns;
  const py::object numpy_array = py::module_::import("numpy").attr("array");
  for (const auto& key : records[0].cast<py::dict>()) {
    py::list values;
    for (const auto& record : records) values.append(record[key.first]);
    columns[key.first] = numpy_array(values);
  }
  return columns;
}

py::object JsonLoads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

}  // namespace trigrasp::python

PYBIND11_MODULE(trigrasp, m) {
  using namespace trigrasp::python;
  m.doc() =
      "trigrasp: robust three-finger grasps of 2D objects, planned (T_pn, certified independent regions) and "
      "validated in physics engines, with the same numbers as the trigrasp CLI.\n\n"
      "Objects come from arrays, CSV files or silhouette PNGs (Object); plan() plans them; simulate(), validate() "
      "and judge() run the physics protocol; run_experiment() and load_experiment() run and read robustness "
      "experiments; engines() lists the compiled physics engines. Indices and positions are 1-based, as in every "
      "output of the CLI.\n\n"
      "Errors: bad input raises InputError (a ValueError) with the CLI's message; a physics state that became NaN "
      "raises NonFiniteStateError; any other failure raises Error (a RuntimeError). Ctrl-C raises "
      "KeyboardInterrupt. Long calls release the GIL and take an optional progress(phase, done, total) callback.";
  m.attr("__version__") = TRIGRASP_VERSION;
  // Never destroyed: a Python object must not be released after the interpreter has ended.
  static auto* const input_error = new py::exception<trigrasp::InputError>(m, "InputError", PyExc_ValueError);
  static auto* const error = new py::exception<std::exception>(m, "Error", PyExc_RuntimeError);
  static auto* const non_finite =
      new py::exception<trigrasp::sim::NonFiniteStateError>(m, "NonFiniteStateError", error->ptr());
  input_error->attr("__doc__") = "Bad input (a ValueError): the message is the trigrasp CLI's for the same input.";
  error->attr("__doc__") = "A failure of the library that is not bad input (a RuntimeError).";
  non_finite->attr("__doc__") = "A physics engine's state became NaN or infinite during a trial (an Error).";
  // pybind11's translator type takes the pointer by value.
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const trigrasp::sim::NonFiniteStateError& e) {
      (*non_finite)(e.what());
    } catch (const trigrasp::InputError& e) {
      (*input_error)(e.what());
    } catch (const std::exception& e) {
      (*error)(e.what());
    }
  });
  BindObject(m);
  BindPlan(m);
  BindPhysics(m);
  BindExperiment(m);
}
