#include "handpose/matcher/hand_extractor.h"

#include <opencv2/imgproc.hpp>

#include <cstdlib>

#include "handpose/core/error.h"

namespace handpose {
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

// The paper's section 3.1: the HSV difference against the mean background,
// then an opening against noise.
class HsvExtractor : public HandExtractor {
 public:
  HsvExtractor(const ExtractorOptions& options, const BackgroundModel& background)
      : options_(options), bg_(background.hsv_planes()), size_(background.size()) {
    if (options_.opening_size > 1) {
      kernel_ =
          cv::getStructuringElement(cv::MORPH_RECT, {options_.opening_size, options_.opening_size});
    }
  }
  ExtractionStats Extract(const cv::Mat& bgr, cv::Mat* mask) override;

 private:
  ExtractorOptions options_;
  std::array<cv::Mat, 3> bg_;  // the mean background in HSV
  cv::Size size_;
  cv::Mat hsv_, raw_, kernel_, diff_, tmp_, gate_, bg_gate_;
  std::array<cv::Mat, 3> planes_;
};

ExtractionStats HsvExtractor::Extract(const cv::Mat& bgr, cv::Mat* mask) {
  CheckFrame(bgr, size_);
  // Whole-image operations (vectorised by OpenCV) rather than a per-pixel loop:
  // three times faster on 320x240.
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
  cv::split(hsv_, planes_.data());
  const std::array<cv::Mat, 3>& bg = bg_;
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

}  // namespace

std::unique_ptr<HandExtractor> MakeHsvExtractor(const ExtractorOptions& options,
                                                const BackgroundModel& background) {
  return std::make_unique<HsvExtractor>(options, background);
}

}  // namespace handpose
