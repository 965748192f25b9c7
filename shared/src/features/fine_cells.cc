#include "handpose/features/fine_cells.h"

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

void FineCells(const cv::Mat& upright, const cv::Rect& cutout, int grid, std::vector<float>* out) {
  HANDPOSE_CHECK(grid > 0 && !cutout.empty() && upright.type() == CV_8UC1);
  out->resize(static_cast<size_t>(grid) * grid);
  // Resized straight into `out`: the cutout's bytes, averaged, scaled to [0, 1].
  cv::Mat fractions(grid, grid, CV_32FC1, out->data());
  cv::Mat area;
  cv::resize(upright(cutout), area, fractions.size(), 0, 0, cv::INTER_AREA);
  area.convertTo(fractions, CV_32F, 1.0 / 255);
}

}  // namespace handpose
