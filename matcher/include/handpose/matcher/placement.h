// Where the cameras stand. The database holds a right hand seen by camera 0 from
// the palm and by camera 1 from the little-finger side. A camera on the opposite
// side (the back of the hand, the thumb side) sees nearly the mirror image of
// that, and so does a camera of a left hand: flipping that camera's mask
// left-right makes it match. Which flips are needed can be told from the frames:
// the right ones match the database much better. The result is a value the
// estimator is then built with (EstimatorOptions::mirror).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handpose/matcher/pose_estimator.h"
#include "handpose/matcher/stereo_source.h"

namespace handpose {

struct Placement {
  std::array<bool, 2> mirror{false, false};  // the flips to use
  std::array<double, 4> mean_distance{};     // per candidate (mirror0 + 2 * mirror1)
  int frames = 0;                            // frame pairs with a hand that were used
  // How much farther the second-best candidate matches than the best, as a
  // fraction of the best's distance.
  double margin = 0;
  // False: the margin was below the minimum (or no frame had a hand), and
  // `mirror` is the estimator's own (the defaults the caller passed in).
  bool decided = false;
};

// Below this margin the frames do not tell the placement apart: on the tuning
// test set (seed 1, each clip and its three flips, told from 10 frames), answers
// with a margin under 0.075 were wrong about as often as right; every one above
// 0.1 was right.
constexpr double kMinPlacementMargin = 0.1;
// Frame pairs with a hand that placement is told from (handmatch run's first
// frames; handmatch eval's check takes as many).
constexpr int kPlacementFrames = 20;

// Tries the four combinations of flips on the mask pairs and keeps the one whose
// best database matches (over the whole database) are closest on average, when
// it wins by kMinPlacementMargin; otherwise keeps options.mirror.
Placement DetectPlacement(const PoseDatabase& db, const EstimatorOptions& options,
                          const std::vector<std::array<cv::Mat, 2>>& masks);
// The same from frame pairs, extracted against the background first.
Placement DetectPlacement(const PoseDatabase& db, const EstimatorOptions& options,
                          const std::vector<StereoFrame>& frames,
                          const std::array<BackgroundModel, 2>& background);

// The flips the estimator applies (EstimatorOptions::mirror) for cameras on the
// far side (`far_side`: --mirror0/--mirror1) and the operator's `hand`: a left
// hand is the mirror image of the database's right one in both cameras. The
// same function takes a detected EstimatorOptions::mirror back to far sides.
std::array<bool, 2> CameraFlips(const std::array<bool, 2>& far_side, Handedness hand);

std::string DescribePlacement(const std::array<bool, 2>& mirror);
// "placement from N frames: ... (margin m; mean match distances a b c d)", or
// that the frames do not tell and which placement is kept.
std::string DescribeDetectedPlacement(const Placement& p);

}  // namespace handpose
