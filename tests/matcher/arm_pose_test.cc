#include "handpose/matcher/arm_pose.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace handpose {
namespace {

TEST(TraceCentreLineTest, FollowsABarFromTheBorderWithItsHalfWidth) {
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(mask, cv::Rect(140, 60, 31, 180), cv::Scalar(255), cv::FILLED);  // x 140..170
  const CentreLine line = TraceCentreLine(mask);
  ASSERT_GT(line.centres.size(), 150u);
  // Away from the far end, where the sections are cut short.
  for (size_t i = 0; i + 20 < line.centres.size(); ++i) {
    EXPECT_NEAR(line.centres[i].x(), 155, 0.6) << i;
    EXPECT_NEAR(line.radii[i], 15.5, 0.6) << i;
  }
  // From the entry at the bottom, upwards.
  EXPECT_GT(line.centres.front().y(), line.centres.back().y());
  EXPECT_LT(line.centres.back().y(), 64);
}

TEST(TraceCentreLineTest, FollowsABend) {
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::line(mask, {60, 239}, {160, 150}, cv::Scalar(255), 30);
  cv::line(mask, {160, 150}, {170, 30}, cv::Scalar(255), 24);
  const CentreLine line = TraceCentreLine(mask);
  ASSERT_FALSE(line.centres.empty());
  EXPECT_LT(line.centres.back().y(), 50);  // round the bend to the far end
}

TEST(TraceCentreLineTest, NothingWithoutAnArmAcrossTheBorder) {
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
  EXPECT_TRUE(TraceCentreLine(mask).centres.empty());
  cv::circle(mask, {160, 120}, 40, cv::Scalar(255), cv::FILLED);
  EXPECT_TRUE(TraceCentreLine(mask).centres.empty());
}

TEST(ArmEstimatorTest, SaysWhyWhenThereIsNoArm) {
  CameraRig rig;
  rig.cameras[0].camera_from_hand = PinholeCamera::LookAt({0, 0, 1}, {0, 0, 0}, {0, 1, 0});
  rig.cameras[1].camera_from_hand = PinholeCamera::LookAt({-1, 0, 0}, {0, 0, 0}, {0, 1, 0});
  const ArmEstimator estimator(rig, {320, 240}, ArmOptions{});
  const cv::Mat empty = cv::Mat::zeros(240, 320, CV_8UC1);
  const ArmEstimate none = estimator.Estimate({empty, empty});
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.note, "camera 0: no arm enters the image");
  EXPECT_EQ(estimator.Estimate({cv::Mat(), empty}).note, "camera 0: no mask");
}

TEST(ArmOptionsTest, RefusesAnAbsurdForearm) {
  ArmOptions o;
  o.forearm_length = 2;
  EXPECT_THROW(o.Check(), std::exception);
  o.forearm_length = 0.26;
  EXPECT_NO_THROW(o.Check());
}

}  // namespace
}  // namespace handpose
