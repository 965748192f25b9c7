#include "handpose/matcher/hand_extractor.h"

#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include "handpose/core/error.h"

namespace handpose {

void ExtractorOptions::Check() const {
  const auto in = [](double v, double lo, double hi, const char* name) {
    if (!(v >= lo && v <= hi)) {
      throw InputError(name, fmt::format("{} is outside [{}, {}]", v, lo, hi));
    }
  };
  in(strong_sigmas, 0.5, 50, "strong sigmas");
  in(weak_sigmas, 0.5, strong_sigmas, "weak sigmas (at most the strong)");
  in(noise_floor, 0.5, 50, "noise floor");
  in(shadow_darkest, 0.05, 1, "shadow darkest");
  in(brighter, 1, 5, "brighter");
  in(dark_background, 0, 255, "dark background");
  in(texture_min_sd, 0, 255, "texture minimum sd");
  in(texture_max_correlation, -1, 1, "texture maximum correlation");
  in(adapt_rate, 0, 0.5, "adapt rate");
  in(fill_holes, 0, 100000, "fill holes");
  in(min_area, 0, 100000, "min area");
  in(hue_threshold, 0, 90, "hue threshold");
  in(hue_min_saturation, 0, 255, "hue minimum saturation");
  in(saturation_threshold, 0, 255, "saturation threshold");
  in(value_threshold, 0, 255, "value threshold");
  in(opening_size, 0, 31, "opening size");
}

void BackgroundModel::Add(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3) throw InputError("background", "frames must be 8-bit BGR");
  if (sum_.empty()) {
    sum_ = cv::Mat::zeros(bgr.size(), CV_32FC3);
    sum2_ = cv::Mat::zeros(bgr.size(), CV_32FC3);
  }
  if (bgr.size() != sum_.size()) {
    throw InputError("background", fmt::format("a {}x{} frame among {}x{} ones", bgr.cols, bgr.rows,
                                               sum_.cols, sum_.rows));
  }
  cv::accumulate(bgr, sum_);
  cv::accumulateSquare(bgr, sum2_);
  ++count_;
}

cv::Mat BackgroundModel::Mean() const {
  HANDPOSE_CHECK(count_ > 0);
  return sum_ / count_;
}

cv::Mat BackgroundModel::Spread() const {
  HANDPOSE_CHECK(count_ > 0);
  // Var = E[x^2] - E[x]^2 per channel; the pixel's spread is the root of their mean.
  cv::Mat mean = sum_ / count_;
  cv::Mat var = sum2_ / count_ - mean.mul(mean);
  cv::Mat channels[3];
  cv::split(cv::max(var, 0.0), channels);
  cv::Mat spread;
  cv::sqrt((channels[0] + channels[1] + channels[2]) / 3.0, spread);
  return spread;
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

void HandExtractor::CheckFrame(const cv::Mat& bgr, cv::Size background) {
  if (bgr.type() != CV_8UC3 || bgr.size() != background) {
    throw InputError(
        "frame", fmt::format("a {}x{} frame of type {} against a {}x{} 8-bit BGR "
                             "background",
                             bgr.cols, bgr.rows, bgr.type(), background.width, background.height));
  }
}

std::unique_ptr<HandExtractor> HandExtractor::Create(const ExtractorOptions& options,
                                                     const BackgroundModel& background) {
  options.Check();
  if (background.empty()) throw InputError("background", "no hand-free frame was given");
  return options.method == ExtractionMethod::kHsv ? MakeHsvExtractor(options, background)
                                                  : MakeStatisticalExtractor(options, background);
}

}  // namespace handpose
