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

// A point of a trade-off: where a setting lands, with its name beside it.
struct LabelledPoint {
  std::string label;
  double x = 0, y = 0;
};

// Points on a logarithmic x axis (x > 0) and a linear y axis from 0, with
// dashed lines at the targets `x_target` and `y_target` (NaN: none); the
// corner beyond both (x above, y below) is where a setting meets both. The
// points are numbered and listed below the plot with their values (y, then x).
cv::Mat TradeOffPlot(const std::string& title, const std::string& x_label,
                     const std::string& y_label, const std::vector<LabelledPoint>& points,
                     double x_target, double y_target, cv::Size size = {720, 480});

// Tiles images in a grid of `columns`.
cv::Mat Tile(const std::vector<cv::Mat>& images, int columns);

}  // namespace handpose
