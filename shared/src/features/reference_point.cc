#include "handpose/features/reference_point.h"

#include <opencv2/imgproc.hpp>

#include <vector>

#include "handpose/features/chamfer_distance.h"

namespace handpose {

ReferencePoint FindReferencePoint(const cv::Mat& mask) {
  // Kept between calls: the matcher calls this per frame.
  thread_local ChamferDistance chamfer;
  thread_local cv::Mat dist;
  chamfer.Compute(mask, &dist);
  double max_value = 0;
  cv::minMaxLoc(dist, nullptr, &max_value);
  // The maximum is often a ridge (a palm is longer than wide): every pixel within
  // half a pixel of it counts, and the one nearest their centroid is the point.
  // Unlike "the first maximum in raster order", this does not move along the
  // ridge when the image is rotated.
  cv::Mat near_max;
  cv::compare(dist, max_value - kReferenceRidgeTolerance, near_max, cv::CMP_GE);
  std::vector<cv::Point> ridge;
  cv::findNonZero(near_max, ridge);
  cv::Point2d centroid(0, 0);
  for (const cv::Point& p : ridge) centroid += cv::Point2d(p);
  centroid /= static_cast<double>(ridge.size());
  cv::Point best = ridge.front();
  double best_d2 = 1e300;
  for (const cv::Point& p : ridge) {
    const cv::Point2d d = cv::Point2d(p) - centroid;
    const double d2 = d.dot(d);
    if (d2 < best_d2) {  // strict: ties go to the first in raster order
      best_d2 = d2;
      best = p;
    }
  }
  return {best, max_value};
}

}  // namespace handpose
