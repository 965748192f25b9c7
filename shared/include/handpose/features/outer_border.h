// The outer border of a region's one piece, traced as cv::findContours
// (RETR_EXTERNAL, CHAIN_APPROX_NONE) traces it (Suzuki and Abe 1985): the same
// points in the same order, from the piece's first pixel in raster order. It
// follows the border alone, where findContours first copies the image and
// scans every pixel of it; the forearm's inclination starts from it.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace handpose {

// `mask` CV_8UC1 with its edge rows and columns unset (HandRegion::mask's
// background border); non-zero is set, its pieces 8-connected. The border of
// the first piece in raster order, in the mask's coordinates plus `offset`,
// into `border` (empty when nothing is set).
void TraceOuterBorder(const cv::Mat& mask, cv::Point offset, std::vector<cv::Point>* border);

}  // namespace handpose
