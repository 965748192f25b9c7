// handpose.Database: a pose database opened as handmatch opens it (checked,
// memory-mapped), its arrays as read-only NumPy views of the mapping.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <memory>

#include "bindings.h"
#include "handpose/core/error.h"
#include "handpose/database/pose_database.h"

namespace py = pybind11;

namespace handpose::python {
namespace {

// A read-only array over `rows` x `columns` elements at `data`, keeping `owner`
// (the Database) alive while the array lives: no copy of the mapping.
template <typename T>
py::array View(const T* data, uint64_t rows, int columns, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
  if (columns > 1) shape.push_back(columns);
  py::array out(py::dtype::of<T>(), shape, data, owner);
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

int CameraArg(int cam) {
  if (cam != 0 && cam != 1) throw InputError("camera", fmt::format("{} is not 0 or 1", cam));
  return cam;
}

// One camera's per-entry array of the database `self`, as View.
template <typename T, const T* (PoseDatabase::*Column)(int) const, int Columns>
py::array CameraColumns(py::object self, int cam) {
  const auto& db = self.cast<const PoseDatabase&>();
  return View((db.*Column)(CameraArg(cam)), db.size(), Columns, self);
}

py::dict HeaderDict(const DatabaseHeader& h) {
  py::dict d;
  d["grid_spec"] = h.grid_spec;
  d["mesh_digest"] = h.mesh_digest;
  d["hand_shape"] = h.hand_shape;
  d["handedness"] = h.handedness;
  d["rig"] = h.rig;
  d["image_size"] = py::make_tuple(h.image_width, h.image_height);
  d["feature_params"] = h.feature_params;
  d["builder_version"] = h.builder_version;
  d["created_utc"] = h.created_utc;
  return d;
}

}  // namespace

void BindDatabase(py::module_& m) {
  py::class_<PoseDatabase, std::shared_ptr<PoseDatabase>>(
      m, "Database",
      "A pose database (handdb build), checked and memory-mapped. Its arrays are "
      "read-only NumPy views of the mapping (no copy), one row per entry.")
      .def(py::init([](const std::string& path, bool check) {
             return std::make_shared<PoseDatabase>(PoseDatabase::Open(
                 path, PoseDatabase::Access::kMapOrRead,
                 check ? PoseDatabase::Content::kCheck : PoseDatabase::Content::kLater));
           }),
           py::arg("path"), py::arg("check") = true,
           "Opens and checks the file (check=False: the structure only, not the checksums "
           "and values). Raises handpose.InputError naming the file and the problem.")
      .def_property_readonly("path", &PoseDatabase::path)
      .def("__len__", &PoseDatabase::size)
      .def_property_readonly("mapped", &PoseDatabase::mapped,
                             "True when the arrays are the file's pages, not a copy")
      .def_property_readonly("header",
                             [](const PoseDatabase& db) { return HeaderDict(db.header()); })
      .def_property_readonly(
          "angles",
          [](py::object self) {
            const auto& db = self.cast<const PoseDatabase&>();
            return View(db.angles(), db.size(), kNumDofs, self);
          },
          "float32 (N, 21): degrees, in handpose.DOF_NAMES order")
      .def("proportions", &CameraColumns<float, &PoseDatabase::proportions, kNumProportions>,
           py::arg("camera"), "float32 (N, 3): R_tall, R_topheavy, R_rightbiased of a camera")
      .def("cells", &CameraColumns<uint8_t, &PoseDatabase::cells, kNumCells>, py::arg("camera"),
           "uint8 (N, 64): the 8x8 cells of a camera, 255 = full")
      .def("hand_area", &CameraColumns<uint32_t, &PoseDatabase::hand_area, 1>, py::arg("camera"),
           "uint32 (N,): foreground pixels in the cutout")
      .def("status", &CameraColumns<uint8_t, &PoseDatabase::status, 1>, py::arg("camera"),
           "uint8 (N,): 0 ok, 1 no hand, 2 too small");
}

}  // namespace handpose::python
