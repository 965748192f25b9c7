// The reference point against OpenCV's distance transform, maximum and ridge
// (cv::distanceTransform, minMaxLoc, compare, findNonZero) as the oracle.
#include "handpose/features/reference_point.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace handpose {
namespace {

ReferencePoint Oracle(const cv::Mat& mask) {
  cv::Mat dist, near_max;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_5, CV_32F);
  double max_value = 0;
  cv::minMaxLoc(dist, nullptr, &max_value);
  cv::compare(dist, max_value - kReferenceRidgeTolerance, near_max, cv::CMP_GE);
  std::vector<cv::Point> ridge;
  cv::findNonZero(near_max, ridge);
  // The centroid from integer sums (exact, as the double sums are), and the
  // first ridge pixel nearest it.
  const cv::Point sum = std::accumulate(ridge.begin(), ridge.end(), cv::Point(0, 0));
  const cv::Point2d centroid = cv::Point2d(sum) / static_cast<double>(ridge.size());
  const auto d2 = [&](const cv::Point& p) {
    const cv::Point2d d = cv::Point2d(p) - centroid;
    return d.dot(d);
  };
  const cv::Point best =
      *std::min_element(ridge.begin(), ridge.end(),
                        [&](const cv::Point& a, const cv::Point& b) { return d2(a) < d2(b); });
  return {best, max_value};
}

TEST(ReferencePoint, IsTheOpenCvRidgesCentre) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 80; ++trial) {
    const cv::Size size(std::uniform_int_distribution<int>(8, 160)(rng),
                        std::uniform_int_distribution<int>(8, 120)(rng));
    cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
    std::uniform_int_distribution<int> x(0, size.width), y(0, size.height), r(2, 40);
    // Palms (ellipses, long ridges among them) and fingers (lines), inside a
    // background border as HandRegion's masks have.
    for (int i = 0; i < 1 + trial % 3; ++i) {
      cv::ellipse(mask, {x(rng), y(rng)}, {r(rng), r(rng)}, x(rng), 0, 360, 255, cv::FILLED);
    }
    for (int i = 0; i < trial % 5; ++i) cv::line(mask, {x(rng), y(rng)}, {x(rng), y(rng)}, 255, 3);
    cv::rectangle(mask, cv::Rect({}, size), 0, 1);
    const ReferencePoint got = FindReferencePoint(mask), expected = Oracle(mask);
    EXPECT_EQ(got.point, expected.point) << "trial " << trial;
    EXPECT_EQ(got.radius, expected.radius) << "trial " << trial;
  }
}

}  // namespace
}  // namespace handpose
