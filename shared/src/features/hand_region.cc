#include "handpose/features/hand_region.h"

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

HandRegion LargestComponent(const cv::Mat& mask) {
  HANDPOSE_CHECK(mask.type() == CV_8UC1);
  HandRegion region;
  region.image_size = mask.size();
  if (mask.empty()) return region;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (best == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) {
      best = i;
    }
  }
  if (best == 0) return region;
  const cv::Rect box(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
                     stats.at<int>(best, cv::CC_STAT_WIDTH),
                     stats.at<int>(best, cv::CC_STAT_HEIGHT));
  region.area = stats.at<int>(best, cv::CC_STAT_AREA);
  region.offset = box.tl() - cv::Point(1, 1);
  region.mask = cv::Mat::zeros(box.height + 2, box.width + 2, CV_8UC1);
  cv::Mat inner = region.mask(cv::Rect(1, 1, box.width, box.height));
  cv::compare(labels(box), best, inner, cv::CMP_EQ);
  return region;
}

}  // namespace handpose
