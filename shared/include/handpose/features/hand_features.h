// What the features of one view are: the plain record both the builder stores and
// the matcher computes from a camera frame.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

namespace handpose {

inline constexpr int kNumProportions = 3;  // tall, top-heavy, right-biased
inline constexpr int kCellGrid = 8;
inline constexpr int kNumCells = kCellGrid * kCellGrid;  // HLAC M0 over an 8x8 grid

enum class FeatureStatus : uint8_t {
  kOk = 0,
  kNoHand = 1,    // no foreground at all
  kTooSmall = 2,  // a component, but under the minimum area or cutout size
};
const char* FeatureStatusName(FeatureStatus s);

struct HandFeatures {
  FeatureStatus status = FeatureStatus::kNoHand;
  // R_tall = H / (H + W), R_topheavy = H_upper / H, R_rightbiased = W_right / W.
  std::array<float, kNumProportions> proportions{};
  // Foreground fraction of each cell, row-major from the cutout's top-left.
  std::array<float, kNumCells> cells{};
  int component_area = 0;  // pixels of the largest component (hand and forearm)
  cv::Rect component_box;  // its bounding box, image coordinates
  int border_sides = 0;    // the image borders it touches (BorderSide bits)
  cv::Size image_size;     // of the mask
  int hand_area = 0;       // foreground pixels inside the cutout
  // Where things are, for looking and debugging (image coordinates).
  bool forearm_found = false;
  double inclination_deg = 0;    // forearm angle from upright, clockwise positive
  cv::Point2d reference_point;   // image coordinates
  double reference_radius = 0;   // N
  cv::Point s, s_end, e, e_end;  // S, S', E, E'
  cv::Size cutout_size;          // W x H in the upright frame

  bool ok() const { return status == FeatureStatus::kOk; }
  // Cells as stored in the database: round(255 * fraction).
  std::array<uint8_t, kNumCells> QuantizedCells() const;
};

}  // namespace handpose
