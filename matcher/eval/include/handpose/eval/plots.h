// Small PNG plots drawn with OpenCV, for reports a person would rather look at.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handpose {

struct Series {
  std::string label;
  std::vector<double> values;  // NaN: a gap
  cv::Scalar colour;
};

// Values over the frame index, with axes, labels and a legend.
cv::Mat LinePlot(const std::string& title, const std::string& y_label,
                 const std::vector<Series>& series, cv::Size size = {900, 300});

// A histogram of values (NaNs skipped) over [lo, hi] in `bins` bins.
cv::Mat Histogram(const std::string& title, const std::vector<double>& values, double lo, double hi,
                  int bins = 40, cv::Size size = {300, 200});

// Tiles images in a grid of `columns`.
cv::Mat Tile(const std::vector<cv::Mat>& images, int columns);

}  // namespace handpose
