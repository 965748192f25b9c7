// CutAtWrist against its definition pixel by pixel: a set pixel goes when
// (x - w.x) d.x + (y - w.y) d.y < 0, in the region's coordinates, and what is
// left is cropped to its pixels with a border of one.
#include "handpose/features/forearm.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

namespace handpose {
namespace {

TEST(CutAtWrist, KeepsExactlyTheHandSideOfTheWristLineCropped) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(-3.2, 3.2), unit(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    HandRegion region;
    region.offset = {static_cast<int>(rng() % 50), static_cast<int>(rng() % 50)};
    region.mask.create(1 + static_cast<int>(rng() % 90), 1 + static_cast<int>(rng() % 90), CV_8UC1);
    cv::randu(region.mask, 0, 2);
    region.mask *= 255;
    region.area = cv::countNonZero(region.mask);
    ForearmInclination forearm;
    forearm.found = true;
    // Every direction, the axes among them (d.x = 0 exactly, both signs).
    const double a = trial < 8 ? trial * 3.14159265358979323846 / 4 : angle(rng);
    forearm.direction = trial % 8 == 2 ? cv::Point2d(0, 1) : cv::Point2d(std::sin(a), -std::cos(a));
    forearm.wrist_point = cv::Point2d(region.offset) +
                          cv::Point2d(unit(rng) * region.mask.cols, unit(rng) * region.mask.rows);
    cv::Mat expected = region.mask.clone();
    const cv::Point2d d = forearm.direction;
    const cv::Point2d w = forearm.wrist_point - cv::Point2d(region.offset);
    for (int y = 0; y < expected.rows; ++y) {
      for (int x = 0; x < expected.cols; ++x) {
        if ((y - w.y) * d.y - w.x * d.x + x * d.x < 0) expected.at<uint8_t>(y, x) = 0;
      }
    }
    const HandRegion hand = CutAtWrist(forearm, region);
    ASSERT_EQ(hand.area, cv::countNonZero(expected)) << "trial " << trial;
    if (hand.area == 0) {
      EXPECT_TRUE(hand.mask.empty()) << "trial " << trial;
      continue;
    }
    const cv::Rect kept = cv::boundingRect(expected);
    const cv::Rect padded =
        (kept + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect({}, expected.size());
    EXPECT_EQ(hand.offset, region.offset + padded.tl()) << "trial " << trial;
    EXPECT_EQ(hand.box, kept + region.offset) << "trial " << trial;
    ASSERT_EQ(hand.mask.size(), padded.size()) << "trial " << trial;
    EXPECT_EQ(cv::countNonZero(hand.mask != expected(padded)), 0) << "trial " << trial;
  }
}

TEST(CutAtWrist, WithoutAForearmIsTheRegion) {
  HandRegion region;
  region.mask = cv::Mat(20, 30, CV_8UC1, cv::Scalar(255));
  region.area = 600;
  region.offset = {4, 5};
  const HandRegion hand = CutAtWrist(ForearmInclination{}, region);
  EXPECT_EQ(hand.area, 600);
  EXPECT_EQ(hand.offset, region.offset);
  EXPECT_EQ(hand.mask.data, region.mask.data);
}

}  // namespace
}  // namespace handpose
