#include "handpose/matcher/hand_extractor.h"

#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <cstdlib>

#include "handpose/core/error.h"

namespace handpose {

void ExtractorOptions::Check() const {
  const auto in = [](int v, int lo, int hi, const char* name) {
    if (v < lo || v > hi) {
      throw InputError(name, fmt::format("{} is outside [{}, {}]", v, lo, hi));
    }
  };
  in(hue_threshold, 0, 90, "hue threshold");
  in(hue_min_saturation, 0, 255, "hue minimum saturation");
  in(saturation_threshold, 0, 255, "saturation threshold");
  in(value_threshold, 0, 255, "value threshold");
  in(opening_size, 0, 31, "opening size");
}

void BackgroundModel::Add(const cv::Mat& bgr) {
  HANDPOSE_CHECK(bgr.type() == CV_8UC3);
  if (sum_.empty()) sum_ = cv::Mat::zeros(bgr.size(), CV_32FC3);
  HANDPOSE_CHECK(bgr.size() == sum_.size());
  cv::accumulate(bgr, sum_);
  ++count_;
}

const cv::Mat& BackgroundModel::hsv() const {
  HANDPOSE_CHECK(count_ > 0);
  if (hsv_count_ != count_) {
    cv::Mat mean;
    sum_.convertTo(mean, CV_8UC3, 1.0 / count_);
    cv::cvtColor(mean, hsv_, cv::COLOR_BGR2HSV);
    hsv_count_ = count_;
  }
  return hsv_;
}

HandExtractor::HandExtractor(const ExtractorOptions& options) : options_(options) {
  options_.Check();
  if (options_.opening_size > 1) {
    kernel_ =
        cv::getStructuringElement(cv::MORPH_RECT, {options_.opening_size, options_.opening_size});
  }
}

void HandExtractor::Extract(const cv::Mat& bgr, const BackgroundModel& background, cv::Mat* mask) {
  HANDPOSE_CHECK(bgr.type() == CV_8UC3 && bgr.size() == background.size());
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
  const cv::Mat& bg = background.hsv();
  raw_.create(bgr.size(), CV_8UC1);
  const int th_h = options_.hue_threshold, min_s = options_.hue_min_saturation;
  const int th_s = options_.saturation_threshold, th_v = options_.value_threshold;
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* f = hsv_.ptr<uint8_t>(y);
    const uint8_t* b = bg.ptr<uint8_t>(y);
    uint8_t* out = raw_.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, f += 3, b += 3) {
      int dh = std::abs(f[0] - b[0]);
      dh = dh > 90 ? 180 - dh : dh;
      const bool hue = dh > th_h && f[1] >= min_s && b[1] >= min_s;
      const bool sat = std::abs(f[1] - b[1]) > th_s;
      const bool val = std::abs(f[2] - b[2]) > th_v;
      out[x] = (hue || sat || val) ? 255 : 0;
    }
  }
  if (kernel_.empty()) {
    raw_.copyTo(*mask);
  } else {
    cv::morphologyEx(raw_, *mask, cv::MORPH_OPEN, kernel_);
  }
}

}  // namespace handpose
