// The `handpose` Python module: the database, the feature step, the streams,
// the estimator and the ground truth, from the same libraries as the tools.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "handpose/core/default_paths.h"
#include "handpose/core/error.h"
#include "handpose/hand/hand_model.h"
#include "handpose/hand/hand_pose.h"
#include "handpose/version.h"

namespace py = pybind11;

PYBIND11_MODULE(handpose, m) {
  m.doc() = "Two-camera hand pose estimation (docs/python.md)";
  m.attr("__version__") = HANDPOSE_VERSION;
  // The tools' error tiers (docs/exit-codes.md) as Python exceptions.
  py::register_exception<handpose::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<handpose::EnvironmentError>(m, "EnvironmentError", PyExc_OSError);
  std::vector<std::string> dofs, joints;
  for (const handpose::DofInfo& d : handpose::DofTable()) dofs.push_back(d.name);
  for (const char* j : handpose::MeshJointNames()) joints.push_back(j);
  m.attr("DOF_NAMES") = py::tuple(py::cast(dofs));
  m.attr("JOINT_NAMES") = py::tuple(py::cast(joints));
  m.def("models_dir", &handpose::ModelsDir,
        "Where the bundled models (mesh, rigs, robot mappings) are read from: "
        "$HANDPOSE_MODELS, else the installed package's, else the source tree's.");
  handpose::python::BindDatabase(m);
  handpose::python::BindFrames(m);
  handpose::python::BindEstimator(m);
}
