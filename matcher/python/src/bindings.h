// The parts of the `handpose` Python module, each bound in its own file and
// registered by module.cc.
#pragma once

#include <pybind11/pybind11.h>

namespace handpose::python {

void BindDatabase(pybind11::module_& m);   // Database: the memory-mapped arrays
void BindFrames(pybind11::module_& m);     // FrameSource, features(), read_ground_truth()
void BindEstimator(pybind11::module_& m);  // Estimator, detect_placement()

}  // namespace handpose::python
