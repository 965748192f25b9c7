// Images between NumPy and OpenCV: a NumPy array in is looked at in place (a
// cv::Mat header over its buffer, copied only when it is not C-contiguous
// uint8); an image out is a new array that owns its pixels.
#pragma once

#include <pybind11/numpy.h>

#include <opencv2/core.hpp>
#include <string>

namespace handpose::python {

// A uint8 array of shape (H, W, 3) (BGR, as OpenCV and handmatch read frames)
// or (H, W) (a mask). `what` names the argument in the InputError when the
// array is neither. The array must outlive the Mat.
cv::Mat MatOf(const pybind11::array_t<uint8_t, pybind11::array::c_style>& image,
              const std::string& what, int channels);

pybind11::array_t<uint8_t> ArrayOf(const cv::Mat& image);  // CV_8UC1 or CV_8UC3

}  // namespace handpose::python
