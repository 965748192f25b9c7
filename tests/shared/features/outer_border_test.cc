// TraceOuterBorder against cv::findContours (RETR_EXTERNAL, CHAIN_APPROX_NONE)
// as the oracle: the same points in the same order.
#include "handpose/features/outer_border.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <random>

#include "handpose/features/hand_region.h"

namespace handpose {
namespace {

void ExpectAsOpenCv(const HandRegion& region, const std::string& what) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region.mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, region.offset);
  ASSERT_EQ(contours.size(), 1u) << what;
  std::vector<cv::Point> got;
  TraceOuterBorder(region.mask, region.offset, &got);
  EXPECT_EQ(got, contours[0]) << what;
}

TEST(OuterBorder, IsFindContoursToThePoint) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 300; ++trial) {
    const cv::Size size(2 + static_cast<int>(rng() % 60), 2 + static_cast<int>(rng() % 50));
    cv::Mat mask(size, CV_8UC1);
    // Speckle (one-pixel pieces, corners, spurs) to blobs with holes and bays.
    cv::randu(mask, 0, 256);
    cv::threshold(mask, mask, 255.0 * (trial % 7 + 1) / 8, 255, cv::THRESH_BINARY);
    if (trial % 3 == 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::Mat());
    if (trial % 3 == 1) cv::dilate(mask, mask, cv::Mat());
    const HandRegion region = LargestComponent(mask);
    if (region.empty()) continue;
    ExpectAsOpenCv(region, "trial " + std::to_string(trial));
  }
}

TEST(OuterBorder, OfOnePixelALineAndNothing) {
  cv::Mat mask = cv::Mat::zeros(5, 7, CV_8UC1);
  mask.at<uint8_t>(2, 3) = 255;
  ExpectAsOpenCv(LargestComponent(mask), "one pixel");
  cv::line(mask, {1, 1}, {5, 3}, 255);
  ExpectAsOpenCv(LargestComponent(mask), "a diagonal line");
  std::vector<cv::Point> border{{1, 1}};
  TraceOuterBorder(cv::Mat::zeros(4, 4, CV_8UC1), {0, 0}, &border);
  EXPECT_TRUE(border.empty());
}

}  // namespace
}  // namespace handpose
