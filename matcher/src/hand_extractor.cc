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
  if (bgr.type() != CV_8UC3) throw InputError("background", "frames must be 8-bit BGR");
  if (sum_.empty()) sum_ = cv::Mat::zeros(bgr.size(), CV_32FC3);
  if (bgr.size() != sum_.size()) {
    throw InputError("background", fmt::format("a {}x{} frame among {}x{} ones", bgr.cols, bgr.rows,
                                               sum_.cols, sum_.rows));
  }
  cv::accumulate(bgr, sum_);
  ++count_;
}

const std::array<cv::Mat, 3>& BackgroundModel::hsv_planes() const {
  HANDPOSE_CHECK(count_ > 0);
  if (planes_count_ != count_) {
    cv::Mat mean, hsv;
    sum_.convertTo(mean, CV_8UC3, 1.0 / count_);
    cv::cvtColor(mean, hsv, cv::COLOR_BGR2HSV);
    cv::split(hsv, planes_.data());
    planes_count_ = count_;
  }
  return planes_;
}

HandExtractor::HandExtractor(const ExtractorOptions& options) : options_(options) {
  options_.Check();
  if (options_.opening_size > 1) {
    kernel_ =
        cv::getStructuringElement(cv::MORPH_RECT, {options_.opening_size, options_.opening_size});
  }
}

namespace {

// Mean of `a` over mean of `b` on every 4th pixel of every 4th row where `mask`
// is 0: a sixteenth of the pixels is plenty for a global brightness.
double MaskedMeanRatio(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  uint64_t sum_a = 0, sum_b = 0;
  for (int y = 0; y < a.rows; y += 4) {
    const uint8_t *pa = a.ptr<uint8_t>(y), *pb = b.ptr<uint8_t>(y), *pm = mask.ptr<uint8_t>(y);
    for (int x = 0; x < a.cols; x += 4) {
      if (pm[x] != 0) continue;
      sum_a += pa[x];
      sum_b += pb[x];
    }
  }
  return (sum_a + 1.0) / (sum_b + 1.0);
}

}  // namespace

ExtractionStats HandExtractor::Extract(const cv::Mat& bgr, const BackgroundModel& background,
                                       cv::Mat* mask) {
  if (background.empty()) throw InputError("background", "no hand-free frame was given");
  if (bgr.type() != CV_8UC3 || bgr.size() != background.size()) {
    throw InputError("frame", fmt::format("a {}x{} frame of type {} against a {}x{} 8-bit BGR "
                                          "background",
                                          bgr.cols, bgr.rows, bgr.type(), background.size().width,
                                          background.size().height));
  }
  // Whole-image operations (vectorised by OpenCV) rather than a per-pixel loop:
  // three times faster on 320x240.
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
  cv::split(hsv_, planes_.data());
  const std::array<cv::Mat, 3>& bg = background.hsv_planes();
  // Hue: circular difference, counted only where both pixels are saturated.
  cv::absdiff(planes_[0], bg[0], diff_);
  cv::subtract(cv::Scalar(180), diff_, tmp_);
  cv::min(diff_, tmp_, diff_);
  cv::compare(diff_, options_.hue_threshold, raw_, cv::CMP_GT);
  cv::compare(planes_[1], options_.hue_min_saturation, gate_, cv::CMP_GE);
  cv::compare(bg[1], options_.hue_min_saturation, bg_gate_, cv::CMP_GE);
  cv::bitwise_and(gate_, bg_gate_, gate_);
  cv::bitwise_and(raw_, gate_, raw_);
  // Saturation and brightness.
  for (int c : {1, 2}) {
    cv::absdiff(planes_[c], bg[c], diff_);
    cv::compare(diff_, c == 1 ? options_.saturation_threshold : options_.value_threshold, tmp_,
                cv::CMP_GT);
    cv::bitwise_or(raw_, tmp_, raw_);
  }
  if (kernel_.empty()) {
    raw_.copyTo(*mask);
  } else {
    cv::morphologyEx(raw_, *mask, cv::MORPH_OPEN, kernel_);
  }
  ExtractionStats stats;
  stats.brightness_ratio = MaskedMeanRatio(planes_[2], bg[2], *mask);
  return stats;
}

}  // namespace handpose
