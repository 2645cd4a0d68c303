#pragma once
/// @file bindings.hpp
/// What the files of the Python module share: the object a Python Object
/// wraps, the conversions of the library's tables to numpy columns, and the
/// functions that add each part to the module.

#include "trigrasp/planner/object.hpp"

#include <pybind11/pybind11.h>

#include <string>

namespace trigrasp::python {

/// A Python trigrasp.Object: the library's object and the file it was read
/// from (recorded in the reports as the CLI records --object; empty for an
/// object made from arrays).
struct PyObjectData {
  Object object;       ///< Validated by MakeObject.
  std::string source;  ///< File it was read from, or empty.
};

/// Columns of CSV text whose first line is the header: a dict from each
/// column's name to a numpy array, int64 when every value is an integer,
/// uint64 when one is beyond int64 (trial seeds), float64 when every value is
/// a number, else str. The reports' CSV has no quoted fields.
pybind11::dict CsvColumns(const std::string& csv_text);

/// Columns of a list of dicts with the same keys (the trial records of a
/// report's JSON): a dict from each key to numpy.array of its values.
pybind11::dict RecordColumns(const pybind11::list& records);

/// json.loads(@p text).
pybind11::object JsonLoads(const std::string& text);

void BindObject(pybind11::module_& m);
void BindPlan(pybind11::module_& m);
void BindPhysics(pybind11::module_& m);
void BindExperiment(pybind11::module_& m);

}  // namespace trigrasp::python
