// Hand extraction from a camera frame (paper section 3.1): a background model
// averaged over hand-free frames, background subtraction in HSV (which separates
// colour from brightness, so lighting changes matter less), a morphological
// opening against noise. The largest connected component is taken by the shared
// FeatureExtractor, as for rendered silhouettes.
#pragma once

#include <array>
#include <opencv2/core.hpp>

namespace handpose {

struct ExtractorOptions {
  // A pixel is hand when it differs from the background in any of these ways.
  int hue_threshold = 12;         // hue difference (OpenCV hue, 0..179, circular) ...
  int hue_min_saturation = 50;    // ... counted only where both are this saturated
  int saturation_threshold = 60;  // saturation difference, 0..255
  int value_threshold = 80;       // brightness difference, 0..255: large, so that a
                                  // lighting change alone is not taken for a hand
  int opening_size = 3;           // square kernel of the opening, pixels (0: none)
  void Check() const;             // throws InputError
};

// The background: the per-pixel mean of hand-free frames, kept in HSV.
class BackgroundModel {
 public:
  // A hand-free frame; InputError when it is not CV_8UC3 or not of the size of the first.
  void Add(const cv::Mat& bgr);
  bool empty() const { return count_ == 0; }
  int frames() const { return count_; }
  cv::Size size() const { return sum_.size(); }
  // The mean in HSV, as three planes (computed when asked).
  const std::array<cv::Mat, 3>& hsv_planes() const;

 private:
  cv::Mat sum_;  // CV_32FC3
  int count_ = 0;
  mutable std::array<cv::Mat, 3> planes_;
  mutable int planes_count_ = -1;
};

// What extraction saw besides the mask.
struct ExtractionStats {
  // Mean brightness of the frame over the background's, where the mask is not:
  // about 1 while the lighting is as when the background was taken.
  double brightness_ratio = 1;
};

class HandExtractor {
 public:
  explicit HandExtractor(const ExtractorOptions& options = {});
  // The foreground mask (CV_8UC1, 255 = hand) of a frame against the background.
  // `mask` and the scratch buffers are reused between calls. A frame of another
  // size or type than the background's is an InputError.
  ExtractionStats Extract(const cv::Mat& bgr, const BackgroundModel& background, cv::Mat* mask);
  const ExtractorOptions& options() const { return options_; }

 private:
  ExtractorOptions options_;
  cv::Mat hsv_, raw_, kernel_, diff_, tmp_, gate_, bg_gate_;
  std::array<cv::Mat, 3> planes_;
};

}  // namespace handpose
