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
  std::array<bool, 2> mirror{false, false};
  std::array<double, 4> mean_distance{};  // per candidate (mirror0 + 2 * mirror1)
  int frames = 0;                         // frame pairs with a hand that were used
};

// Tries the four combinations of flips on the mask pairs and keeps the one whose
// best database matches (over the whole database) are closest on average.
Placement DetectPlacement(const PoseDatabase& db, const EstimatorOptions& options,
                          const std::vector<std::array<cv::Mat, 2>>& masks);
// The same from frame pairs, extracted against the background first.
Placement DetectPlacement(const PoseDatabase& db, const EstimatorOptions& options,
                          const std::vector<StereoFrame>& frames,
                          const std::array<BackgroundModel, 2>& background);

std::string DescribePlacement(const std::array<bool, 2>& mirror);
// "placement from N frames: ... (mean match distance d; others a b c d)"
std::string DescribeDetectedPlacement(const Placement& p);

}  // namespace handpose
