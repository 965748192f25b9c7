#include "handpose/core/image_io.h"

#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "handpose/core/error.h"

namespace handpose {

cv::Mat ReadImage(const std::string& path, int flags) {
  // Checked first so that OpenCV does not print a warning of its own.
  if (!std::ifstream(path, std::ios::binary)) throw InputError(path, "cannot open the image");
  cv::Mat image = cv::imread(path, flags);
  if (image.empty()) throw InputError(path, "not a readable image");
  return image;
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw InputError(path, "cannot write the image (unknown extension or folder?)");
}

}  // namespace handpose
