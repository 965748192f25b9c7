// The distance of each set pixel of a binary image to the nearest unset one,
// by the 5x5 chamfer (Borgefors 1986: steps of 1, 1.4 and 2.1969 for the
// straight, diagonal and knight's moves), the approximation of the Euclidean
// distance that cv::distanceTransform(DIST_L2, DIST_MASK_5) makes, with the
// same result to the bit (the test holds it to OpenCV): distances in 1/65536
// pixel steps, the image's outside counting as set (far from anything unset;
// a pixel that nothing unset reaches gets 8,192).
// Two passes like OpenCV's, with the moves to the rows before (or after)
// taken for a whole row at once, so that they vectorise, and the move along
// the row as a running minimum, eight pixels at a time.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace handpose {

class ChamferDistance {
 public:
  // `mask` CV_8UC1 (non-zero: set) into `distance` (CV_32FC1, the mask's
  // size; 0 where unset). Returns the largest distance (0 for an empty mask).
  float Compute(const cv::Mat& mask, cv::Mat* distance);

 private:
  // The distances in 1/65536 pixel, with a border of two pixels round the
  // image; reused between calls.
  std::vector<uint32_t> steps_;
  std::vector<uint32_t> across_;  // a row's best move from the other rows
  std::vector<int32_t> along_;    // a row's distances during the move along it, padded
};

}  // namespace handpose
