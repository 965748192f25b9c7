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

// Where the hand lies in a view: the forearm's line and the reference point
// (image coordinates), which set the upright cutout's rotation and bottom.
struct HandFrame {
  ForearmInclination forearm;
  cv::Point reference;  // image coordinates
  double radius = 0;    // N, the reference point's distance to the outline
};

class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureOptions& options = {});
  // `mask`: CV_8UC1, non-zero = foreground.
  HandFeatures Extract(const cv::Mat& mask) const;
  // Also returns the upright hand mask and its cutout rectangle (for pictures).
  // `content` (LargestComponent's): a box holding every set pixel, or empty.
  // `frame`, when given, is set to the frame the hand was found in. Without
  // `cells` the 64 cells and the hand's area in the cutout are left zero: a
  // fit compares the upright cutout on a finer grid of its own.
  HandFeatures Extract(const cv::Mat& mask, cv::Mat* upright, cv::Rect* cutout,
                       const cv::Rect& content = {}, HandFrame* frame = nullptr,
                       bool cells = true) const;
  // As Extract, in a given frame instead of the mask's own: no forearm line or
  // reference point is looked for. A fit's trial that moves a finger leaves
  // the forearm and the palm where they were, and this skips the costliest
  // half of the step.
  HandFeatures ExtractInFrame(const cv::Mat& mask, const HandFrame& frame, cv::Mat* upright,
                              cv::Rect* cutout, const cv::Rect& content = {},
                              bool cells = true) const;
  const FeatureOptions& options() const { return options_; }

 private:
  // From the largest component on: the frame found (`given` null) or given.
  HandFeatures ExtractFrom(const cv::Mat& mask, const HandFrame* given, cv::Mat* upright,
                           cv::Rect* cutout, const cv::Rect& content, HandFrame* found,
                           bool cells) const;
  // The upright hand and its cutout's features, into `f`, for the hand's
  // region (forearm cut off, cropped) and the reference point in it.
  void UprightFeatures(const cv::Mat& hand, bool rotate, double angle_deg, cv::Point reference,
                       double radius, bool cells, HandFeatures* f, cv::Mat* upright,
                       cv::Rect* cutout) const;
  // The 64 cells of the cutout and the hand's area in it, into `f`.
  static void CountCells(const cv::Mat& upright, const cv::Rect& cutout, HandFeatures* f);

  FeatureOptions options_;
};

}  // namespace handpose
