/// trigrasp.Object: an object from arrays (MakeObject), a CSV file
/// (ReadObjectCsv, as every CLI command reads --object) or a silhouette PNG
/// (ImportSilhouette, as import-silhouette reads it).

#include "bindings.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/silhouette/silhouette.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;

namespace trigrasp::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

PyObjectData FromArray(const Array& points, const std::string& name) {
  const int columns = points.ndim() == 2 ? static_cast<int>(points.shape(1)) : 0;
  if (points.ndim() != 2 || (columns != 2 && columns != 3)) {
    std::string shape;
    for (py::ssize_t d = 0; d < points.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(points.shape(d));
    throw InputError("points: expected an (N, 2) array of x, y or an (N, 3) array of x, y, theta, got shape (" + shape +
                     (points.ndim() == 1 ? ",)" : ")"));
  }
  const auto rows = points.unchecked<2>();
  std::vector<Eigen::Vector2d> xy(static_cast<size_t>(rows.shape(0)));
  std::optional<std::vector<double>> theta;
  if (columns == 3) theta.emplace(xy.size());
  for (py::ssize_t i = 0; i < rows.shape(0); ++i) {
    xy[static_cast<size_t>(i)] = {rows(i, 0), rows(i, 1)};
    if (theta) (*theta)[static_cast<size_t>(i)] = rows(i, 2);
  }
  return {MakeObject(std::move(xy), std::move(theta), name), ""};
}

py::array_t<double> Matrix(const std::vector<Eigen::Vector2d>& rows) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), py::ssize_t{2}});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i) {
    view(static_cast<py::ssize_t>(i), 0) = rows[i].x();
    view(static_cast<py::ssize_t>(i), 1) = rows[i].y();
  }
  return out;
}

}  // namespace

void BindObject(py::module_& m) {
  py::class_<PyObjectData>(m, "Object",
                           "A sampled closed object boundary with inward normal angles (paper, Section II-A).\n\n"
                           "Object(points, name='object'): points an (N, 2) array of x, y in boundary order (either "
                           "orientation; normals estimated perpendicular to the central-difference chord) or (N, 3) "
                           "with the inward normal angle theta in radians. Raises InputError (a ValueError) for a bad "
                           "shape, a non-finite value, fewer than 6 points, a repeated consecutive point or a "
                           "self-intersecting outline, with the message the CLI gives.")
      .def(py::init(&FromArray), "points"_a, "name"_a = "object", "An object from an (N, 2) or (N, 3) array.")
      .def_static(
          "from_csv",
          [](const std::filesystem::path& path) {
            return PyObjectData{ReadObjectCsv(path.string()), path.string()};
          },
          "path"_a,
          "The object of a CSV file (header x,y or x,y,theta), read as every CLI command reads --object: named by "
          "its path, which the reports record. Raises InputError with the CLI's 'FILE:LINE: problem' message.")
      .def_static(
          "from_png",
          [](const std::filesystem::path& path, int points, int threshold, double sigma, bool invert,
             bool allow_border) {
            const SilhouetteOptions options{.points = points,
                                            .threshold = threshold,
                                            .sigma = sigma,
                                            .invert = invert,
                                            .allow_border = allow_border};
            return PyObjectData{ImportSilhouette(path.string(), options), path.string()};
          },
          "path"_a, "points"_a = SilhouetteOptions{}.points, "threshold"_a = SilhouetteOptions{}.threshold,
          "sigma"_a = SilhouetteOptions{}.sigma, "invert"_a = false, "allow_border"_a = false,
          "The object of a silhouette PNG (such as the MPEG-7 images), as `trigrasp import-silhouette` and "
          "`--object FILE.png` make it: points samples equally spaced by arc length, named by the file's stem; the "
          "object is the side away from the image border (invert: the side that holds most of it); allow_border "
          "traces an object that touches the border. Raises InputError for a bad option or an unreadable image.")
      .def_property_readonly(
          "points", [](const PyObjectData& o) { return Matrix(o.object.points); }, "The (N, 2) array of x, y.")
      .def_property_readonly(
          "theta",
          [](const PyObjectData& o) {
            return py::array_t<double>(static_cast<py::ssize_t>(o.object.theta.size()), o.object.theta.data());
          },
          "The (N,) array of inward normal angles (radians, in (-pi, pi]).")
      .def_property_readonly(
          "normals",
          [](const PyObjectData& o) {
            std::vector<Eigen::Vector2d> normals;
            normals.reserve(o.object.points.size());
            for (int i = 0; i < o.object.size(); ++i) normals.push_back(o.object.normal(i));
            return Matrix(normals);
          },
          "The (N, 2) array of unit inward normals (cos theta, sin theta).")
      .def_property_readonly(
          "perimeter", [](const PyObjectData& o) { return Perimeter(o.object.points); },
          "Perimeter of the closed polygon through the points.")
      .def_property_readonly(
          "area", [](const PyObjectData& o) { return std::abs(SignedArea(o.object.points)); },
          "Area of the polygon (positive whatever the orientation).")
      .def_property_readonly(
          "counter_clockwise", [](const PyObjectData& o) { return o.object.counter_clockwise; },
          "Whether the points run counter-clockwise.")
      .def_property_readonly(
          "name", [](const PyObjectData& o) { return o.object.name; }, "The name the reports give the object.")
      .def_property_readonly(
          "source", [](const PyObjectData& o) { return o.source; },
          "The file the object was read from ('' for one made from arrays).")
      .def(
          "to_csv", [](const PyObjectData& o) { return FormatObjectCsv(o.object); },
          "The object as CSV text (x,y,theta, full precision), as the CLI writes objects.")
      .def("__len__", [](const PyObjectData& o) { return o.object.size(); })
      .def("__repr__", [](const PyObjectData& o) {
        return "<trigrasp.Object '" + o.object.name + "', " + std::to_string(o.object.size()) + " points>";
      });
}

}  // namespace trigrasp::python
