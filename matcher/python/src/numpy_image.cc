#include "numpy_image.h"

#include <fmt/format.h>

#include <cstring>

#include "handpose/core/error.h"

namespace handpose::python {

cv::Mat MatOf(const pybind11::array_t<uint8_t, pybind11::array::c_style>& image,
              const std::string& what, int channels) {
  const bool shape_ok =
      channels == 1 ? image.ndim() == 2 : image.ndim() == 3 && image.shape(2) == channels;
  if (!shape_ok || image.shape(0) < 1 || image.shape(1) < 1) {
    std::string shape;
    for (pybind11::ssize_t d = 0; d < image.ndim(); ++d) {
      shape += fmt::format("{}{}", d ? ", " : "", image.shape(d));
    }
    throw InputError(what, fmt::format("expected a uint8 array of shape {}, got ({})",
                                       channels == 1 ? "(H, W)" : "(H, W, 3) (BGR)", shape));
  }
  return cv::Mat(static_cast<int>(image.shape(0)), static_cast<int>(image.shape(1)),
                 CV_8UC(channels), const_cast<uint8_t*>(image.data()));
}

pybind11::array_t<uint8_t> ArrayOf(const cv::Mat& image) {
  HANDPOSE_CHECK(image.type() == CV_8UC1 || image.type() == CV_8UC3);
  std::vector<pybind11::ssize_t> shape{image.rows, image.cols};
  if (image.channels() == 3) shape.push_back(3);
  pybind11::array_t<uint8_t> out(shape);
  const size_t row_bytes = image.cols * image.elemSize();
  for (int y = 0; y < image.rows; ++y) {
    std::memcpy(out.mutable_data() + y * row_bytes, image.ptr(y), row_bytes);
  }
  return out;
}

}  // namespace handpose::python
