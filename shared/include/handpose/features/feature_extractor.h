// The whole feature step, identical for a rendered silhouette and a camera frame's
// hand mask: largest component -> forearm inclination and wrist line -> reference
// point -> upright hand -> cutout -> 3 proportions + 64 cells. docs/features.md
// documents every choice the paper leaves open.
#pragma once

#include <string>

#include "handpose/features/forearm.h"
#include "handpose/features/hand_features.h"

namespace handpose {

struct FeatureOptions {
  ForearmOptions forearm;
  // Inclinations smaller than this are left uncorrected: rotating a binary mask
  // resamples it, which costs more than a degree or two of tilt.
  double min_correction_deg = 2.0;
  int min_component_area = 150;  // pixels; smaller: kTooSmall
  int min_cutout_size = 8;       // pixels per side; the 8x8 grid needs at least 8

  void Check() const;          // throws InputError
  std::string ToJson() const;  // saved into databases
};

class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureOptions& options = {});
  // `mask`: CV_8UC1, non-zero = foreground.
  HandFeatures Extract(const cv::Mat& mask) const;
  // Also returns the upright hand mask and its cutout rectangle (for pictures).
  // `content` (LargestComponent's): a box holding every set pixel, or empty.
  HandFeatures Extract(const cv::Mat& mask, cv::Mat* upright, cv::Rect* cutout,
                       const cv::Rect& content = {}) const;
  const FeatureOptions& options() const { return options_; }

 private:
  FeatureOptions options_;
};

}  // namespace handpose
