// Where the cameras stand. The database holds a right hand seen by camera 0 from
// the palm and by camera 1 from the little-finger side. A camera on the opposite
// side (the back of the hand, the thumb side) sees nearly the mirror image of
// that, and so does a camera of a left hand: flipping that camera's mask
// left-right makes it match. Which flips are needed can be told from the frames:
// the right ones match the database much better.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handpose/matcher/pose_estimator.h"

namespace handpose {

struct Placement {
  std::array<bool, 2> mirror{false, false};
  std::array<double, 4> mean_distance{};  // per candidate (mirror0 + 2 * mirror1)
  int frames = 0;                         // frame pairs with a hand that were used
};

// Tries the four combinations of flips on the mask pairs and keeps the one whose
// best database matches are closest on average. Leaves the estimator's mirror
// setting at the choice.
Placement DetectPlacement(PoseEstimator* estimator,
                          const std::vector<std::array<cv::Mat, 2>>& masks);

std::string DescribePlacement(const std::array<bool, 2>& mirror);

}  // namespace handpose
