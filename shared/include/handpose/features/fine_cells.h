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
// cutout's top-left: each the share of its rectangle of the cutout (a
// grid-th of the cutout's width and height, in fractions of pixels) that set
// pixels cover, what cv::resize with INTER_AREA gives a downscaled float
// image (a cutout smaller than the grid keeps its area too).
void FineCells(const cv::Mat& upright, const cv::Rect& cutout, int grid, std::vector<float>* out);

}  // namespace handpose
