// ChamferDistance against OpenCV's distanceTransform (DIST_L2, 5x5 mask), the reference.
#include "handpose/features/chamfer_distance.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <random>

namespace handpose {
namespace {

void ExpectAsOpenCv(const cv::Mat& mask, const std::string& what) {
  cv::Mat expected, got;
  cv::distanceTransform(mask, expected, cv::DIST_L2, cv::DIST_MASK_5, CV_32F);
  ChamferDistance chamfer;
  const float largest = chamfer.Compute(mask, &got);
  ASSERT_EQ(got.size(), mask.size());
  double expected_largest = 0;
  cv::minMaxLoc(expected, nullptr, &expected_largest);
  EXPECT_EQ(largest, expected_largest) << what;
  ASSERT_EQ(got.type(), CV_32FC1);
  // Bit for bit: the database's reference points must not move.
  EXPECT_EQ(cv::countNonZero(got != expected), 0) << what;
}

TEST(ChamferDistance, IsOpenCvsToTheBit) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    const cv::Size size(std::uniform_int_distribution<int>(1, 90)(rng),
                        std::uniform_int_distribution<int>(1, 70)(rng));
    cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
    std::uniform_int_distribution<int> x(-5, size.width + 5), y(-5, size.height + 5), r(1, 30);
    for (int i = 0; i < 6; ++i) {
      cv::ellipse(mask, {x(rng), y(rng)}, {r(rng), r(rng)}, x(rng), 0, 360, 255, cv::FILLED);
    }
    for (int i = 0; i < 30; ++i) {
      const cv::Point p(x(rng), y(rng));
      if (cv::Rect({}, size).contains(p)) mask.at<uint8_t>(p) ^= 255;
    }
    ExpectAsOpenCv(mask, "trial " + std::to_string(trial));
  }
}

TEST(ChamferDistance, OfImagesWithoutBackgroundOrWithoutHand) {
  ExpectAsOpenCv(cv::Mat(20, 30, CV_8UC1, cv::Scalar(255)), "all set");  // the outside is far
  ExpectAsOpenCv(cv::Mat::zeros(20, 30, CV_8UC1), "none set");
  cv::Mat one = cv::Mat::zeros(9, 9, CV_8UC1);
  one.at<uint8_t>(4, 4) = 255;
  ExpectAsOpenCv(one, "one pixel");
  cv::Mat mask = cv::Mat::zeros(5, 5, CV_8UC1);
  mask(cv::Rect(1, 1, 3, 3)).setTo(255);
  cv::Mat d;
  ChamferDistance().Compute(mask, &d);
  EXPECT_FLOAT_EQ(d.at<float>(2, 2), 2.0f);  // two straight steps from the centre out
}

}  // namespace
}  // namespace handpose
