#include "handpose/core/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cstdio>
#include <fstream>

#include "handpose/core/error.h"

namespace handpose {

cv::Mat ReadImage(const std::string& path, int flags) {
  // Checked first so that OpenCV does not print a warning of its own.
  if (!std::ifstream(path, std::ios::binary)) throw InputError(path, "cannot open the image");
  cv::Mat image;
  try {
    image = cv::imread(path, flags);
  } catch (const cv::Exception&) {
    image = cv::Mat();
  }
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

cv::Mat ToBgr8(const cv::Mat& image, const std::string& source) {
  if (image.empty()) throw InputError(source, "empty image");
  cv::Mat eight;
  switch (image.depth()) {
    case CV_8U:
      eight = image;
      break;
    case CV_16U:
      image.convertTo(eight, CV_8U, 1.0 / 257.0);
      break;
    case CV_32F:
      image.convertTo(eight, CV_8U, 255.0);
      break;
    default:
      throw InputError(source, fmt::format("unsupported pixel type (depth {}): give 8- or 16-bit "
                                           "images",
                                           image.depth()));
  }
  cv::Mat bgr;
  switch (eight.channels()) {
    case 1:
      cv::cvtColor(eight, bgr, cv::COLOR_GRAY2BGR);
      return bgr;
    case 3:
      return eight;
    case 4:
      cv::cvtColor(eight, bgr, cv::COLOR_BGRA2BGR);
      return bgr;
    default:
      throw InputError(source, fmt::format("{} colour channels: give grey, BGR or BGRA images",
                                           eight.channels()));
  }
}

cv::Mat ReadBgrImage(const std::string& path) {
  return ToBgr8(ReadImage(path, cv::IMREAD_UNCHANGED), path);
}

std::optional<cv::Size> ParseWxH(const std::string& text) {
  cv::Size size;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &size.width, &x, &size.height, &extra) != 3 ||
      x != 'x') {
    return std::nullopt;
  }
  return size;
}

double FitWithin(cv::Size limit, cv::Mat* image) {
  const double scale = std::min({1.0, static_cast<double>(limit.width) / image->cols,
                                 static_cast<double>(limit.height) / image->rows});
  if (scale >= 1.0) return 1.0;
  const cv::Size size(std::max(1, static_cast<int>(std::lround(image->cols * scale))),
                      std::max(1, static_cast<int>(std::lround(image->rows * scale))));
  cv::resize(*image, *image, size, 0, 0, cv::INTER_AREA);
  return scale;
}

}  // namespace handpose
