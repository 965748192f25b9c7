#include "handpose/eval/plots.h"

#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

namespace handpose {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(220, 220, 220), kPaper(255, 255, 255);

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.4) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat LinePlot(const std::string& title, const std::string& y_label,
                 const std::vector<Series>& series, cv::Size size) {
  cv::Mat img(size, CV_8UC3, kPaper);
  const int left = 60, right = 20, top = 30, bottom = 40;
  const cv::Rect area(left, top, size.width - left - right, size.height - top - bottom);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  size_t n = 0;
  for (const Series& s : series) {
    n = std::max(n, s.values.size());
    for (double v : s.values) {
      if (std::isnan(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(hi > lo)) {
    lo = std::isfinite(lo) ? lo - 1 : 0;
    hi = lo + 2;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const auto x_of = [&](size_t i) {
    return area.x + static_cast<int>(area.width * i / std::max<size_t>(1, n - 1));
  };
  const auto y_of = [&](double v) {
    return area.y + area.height - static_cast<int>(area.height * (v - lo) / (hi - lo));
  };
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4;
    cv::line(img, {area.x, y_of(v)}, {area.x + area.width, y_of(v)}, kGrid, 1);
    Text(img, fmt::format("{:.0f}", v), {5, y_of(v) + 4});
  }
  cv::rectangle(img, area, kInk, 1);
  for (const Series& s : series) {
    for (size_t i = 1; i < s.values.size(); ++i) {
      if (std::isnan(s.values[i - 1]) || std::isnan(s.values[i])) continue;
      cv::line(img, {x_of(i - 1), y_of(s.values[i - 1])}, {x_of(i), y_of(s.values[i])}, s.colour, 2,
               cv::LINE_AA);
    }
  }
  Text(img, title, {left, 20}, 0.5);
  Text(img, y_label, {5, 20});
  Text(img, fmt::format("frame (0 .. {})", n > 0 ? n - 1 : 0),
       {area.x + area.width / 2 - 40, size.height - 12});
  int legend_x = area.x + area.width - 10;
  for (auto it = series.rbegin(); it != series.rend(); ++it) {
    legend_x -= 12 + 8 * static_cast<int>(it->label.size());
    cv::line(img, {legend_x, 16}, {legend_x + 10, 16}, it->colour, 3);
    Text(img, it->label, {legend_x + 13, 20});
  }
  return img;
}

cv::Mat Histogram(const std::string& title, const std::vector<double>& values, double lo, double hi,
                  int bins, cv::Size size) {
  cv::Mat img(size, CV_8UC3, kPaper);
  std::vector<int> counts(bins, 0);
  for (double v : values) {
    if (std::isnan(v)) continue;
    const int b = std::clamp(static_cast<int>((v - lo) / (hi - lo) * bins), 0, bins - 1);
    ++counts[b];
  }
  const int peak = std::max(1, *std::max_element(counts.begin(), counts.end()));
  const cv::Rect area(10, 25, size.width - 20, size.height - 50);
  for (int b = 0; b < bins; ++b) {
    const int h = area.height * counts[b] / peak;
    const int x0 = area.x + area.width * b / bins, x1 = area.x + area.width * (b + 1) / bins - 1;
    cv::rectangle(img, {x0, area.y + area.height - h}, {x1, area.y + area.height}, {180, 110, 40},
                  cv::FILLED);
  }
  const int zero = area.x + static_cast<int>(area.width * (0 - lo) / (hi - lo));
  cv::line(img, {zero, area.y}, {zero, area.y + area.height}, kInk, 1);
  cv::rectangle(img, area, kInk, 1);
  Text(img, title, {10, 17});
  Text(img, fmt::format("{:.0f}", lo), {area.x, size.height - 10});
  Text(img, fmt::format("{:.0f}", hi), {area.x + area.width - 25, size.height - 10});
  return img;
}

cv::Mat Tile(const std::vector<cv::Mat>& images, int columns) {
  if (images.empty()) return {};
  const cv::Size cell = images[0].size();
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  cv::Mat out(rows * cell.height, columns * cell.width, CV_8UC3, kPaper);
  for (size_t i = 0; i < images.size(); ++i) {
    images[i].copyTo(out(cv::Rect((i % columns) * cell.width, (i / columns) * cell.height,
                                  cell.width, cell.height)));
  }
  return out;
}

}  // namespace handpose
