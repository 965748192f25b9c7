// The reference point: the hand pixel farthest from the outline (the maximum of
// the distance transform), the paper's "largest labeling". The paper peels the
// outline pixel by pixel, a chessboard or city-block distance; we use the 5x5
// chamfer approximation of the Euclidean distance (chamfer_distance.h: OpenCV's
// DIST_L2 with a 5x5 mask, to the bit), which changes less when the hand
// rotates. The maximum is often a ridge rather than a point (a palm is longer
// than wide); all pixels within kReferenceRidgeTolerance of it form the ridge,
// and the reference point is the ridge pixel nearest the ridge's centroid
// (ties: the first in raster order), which stays put when the image rotates.
#pragma once

#include <opencv2/core.hpp>

namespace handpose {

inline constexpr double kReferenceRidgeTolerance = 0.5;  // pixels

struct ReferencePoint {
  cv::Point point;    // in the coordinates of the mask given
  double radius = 0;  // distance to the nearest background pixel: the paper's N
};

// `mask` must have a background border (HandRegion::mask has one).
ReferencePoint FindReferencePoint(const cv::Mat& mask);

}  // namespace handpose
