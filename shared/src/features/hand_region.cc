#include "handpose/features/hand_region.h"

#include <opencv2/imgproc.hpp>

#include <vector>

#include "handpose/core/error.h"

namespace handpose {

int BorderSides(const cv::Rect& box, cv::Size image_size) {
  if (box.empty()) return 0;
  return (box.x <= 0 ? kBorderLeft : 0) | (box.y <= 0 ? kBorderTop : 0) |
         (box.x + box.width >= image_size.width ? kBorderRight : 0) |
         (box.y + box.height >= image_size.height ? kBorderBottom : 0);
}

HandRegion LargestComponent(const cv::Mat& mask) {
  HANDPOSE_CHECK(mask.type() == CV_8UC1);
  HandRegion region;
  region.image_size = mask.size();
  if (mask.empty()) return region;
  // Label only inside the foreground's bounding box, and count areas ourselves:
  // connectedComponentsWithStats costs ten times as much as the labelling alone.
  const cv::Rect roi = cv::boundingRect(mask);
  if (roi.empty()) return region;
  cv::Mat labels;
  const int n = cv::connectedComponents(mask(roi), labels, 8, CV_32S);
  std::vector<int> areas(n, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* row = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) ++areas[row[x]];
  }
  // Labels are numbered in raster order of their first pixel, so the first of
  // equal areas wins.
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (best == 0 || areas[i] > areas[best]) best = i;
  }
  if (best == 0) return region;
  cv::Mat component;
  cv::compare(labels, best, component, cv::CMP_EQ);
  const cv::Rect box = cv::boundingRect(component);
  region.area = areas[best];
  region.box = box + roi.tl();
  region.offset = roi.tl() + box.tl() - cv::Point(1, 1);
  cv::copyMakeBorder(component(box), region.mask, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  return region;
}

}  // namespace handpose
