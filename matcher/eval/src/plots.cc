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

cv::Mat TradeOffPlot(const std::string& title, const std::string& x_label,
                     const std::string& y_label, const std::vector<LabelledPoint>& points,
                     double x_target, double y_target, cv::Size size) {
  // Below the plot, a line a point: what it is and its values.
  const int list = 16 * static_cast<int>(points.size()) + 8;
  cv::Mat img(size.height + list, size.width, CV_8UC3, kPaper);
  const int left = 60, right = 30, top = 40, bottom = 50;
  const cv::Rect area(left, top, size.width - left - right, size.height - top - bottom);
  // The x axis over whole decades round the points and the target; the y axis
  // from 0 in whole steps of 1, 2 or 5.
  double x_lo = std::isnan(x_target) ? 1e300 : x_target, x_hi = std::isnan(x_target) ? 0 : x_target;
  double y_top = std::isnan(y_target) ? 1 : y_target;
  for (const LabelledPoint& p : points) {
    x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x), y_top = std::max(y_top, p.y);
  }
  const double d_lo = std::floor(std::log10(std::max(x_lo, 1e-3)));
  const double d_hi = std::max(d_lo + 1, std::ceil(std::log10(std::max(x_hi, 1e-3))));
  const double y_step = y_top * 1.1 / 5 <= 1 ? 1 : (y_top * 1.1 / 5 <= 2 ? 2 : 5);
  const double y_hi = y_step * std::ceil(y_top * 1.1 / y_step);
  const auto x_of = [&](double x) {
    return area.x + static_cast<int>(area.width * (std::log10(x) - d_lo) / (d_hi - d_lo));
  };
  const auto y_of = [&](double y) {
    return area.y + area.height - static_cast<int>(area.height * y / y_hi);
  };
  for (double d = d_lo; d <= d_hi; ++d) {
    const int x = x_of(std::pow(10, d));
    cv::line(img, {x, area.y}, {x, area.y + area.height}, kGrid, 1);
    Text(img, fmt::format("{:g}", std::pow(10, d)), {x - 10, area.y + area.height + 16});
  }
  for (double y = 0; y <= y_hi + 1e-9; y += y_step) {
    cv::line(img, {area.x, y_of(y)}, {area.x + area.width, y_of(y)}, kGrid, 1);
    Text(img, fmt::format("{:g}", y), {20, y_of(y) + 4});
  }
  const auto dashed = [&](cv::Point a, cv::Point b) {
    cv::LineIterator it(img, a, b);
    for (int i = 0; i < it.count; ++i, ++it) {
      if (i % 10 < 6) img.at<cv::Vec3b>(it.pos()) = {60, 60, 200};  // red dashes
    }
  };
  if (!std::isnan(x_target)) {
    dashed({x_of(x_target), area.y}, {x_of(x_target), area.y + area.height});
  }
  if (!std::isnan(y_target)) {
    dashed({area.x, y_of(y_target)}, {area.x + area.width, y_of(y_target)});
  }
  cv::rectangle(img, area, kInk, 1);
  // Numbered points: neighbours' names would overlap.
  for (size_t i = 0; i < points.size(); ++i) {
    const LabelledPoint& p = points[i];
    const cv::Point at(x_of(p.x), y_of(p.y));
    cv::circle(img, at, 5, {180, 110, 40}, cv::FILLED, cv::LINE_AA);
    Text(img, std::to_string(i + 1), at + cv::Point(-3, -9));
    Text(img, fmt::format("{}  {}: {:.2f}, {:.{}f}", i + 1, p.label, p.y, p.x, p.x < 100 ? 1 : 0),
         {left, size.height + 16 * static_cast<int>(i) + 8});
  }
  Text(img, title, {left, 16}, 0.5);
  Text(img, y_label, {10, top - 6});
  Text(img, x_label, {area.x + area.width / 2 - 60, size.height - 12});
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
