// The upright cutout's foreground fractions on a finer grid than the database's
// 8x8 cells: what the pose refinement (matcher/pose_refiner.h) compares between
// a camera's mask and a render of the model, through the same FeatureExtractor
// so that both are normalised for placement, size and forearm inclination alike.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace handpose {

// `upright` and `cutout` as FeatureExtractor::Extract returns them for a view
// whose status is kOk; grid x grid fractions in [0, 1], row-major from the
// cutout's top-left (an area average: a cutout smaller than the grid is
// interpolated).
void FineCells(const cv::Mat& upright, const cv::Rect& cutout, int grid, std::vector<float>* out);

}  // namespace handpose
