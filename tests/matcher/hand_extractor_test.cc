#include "handpose/matcher/hand_extractor.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "synthetic_masks.h"

namespace handpose {
namespace {

double IoU(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat i, u;
  cv::bitwise_and(a, b, i);
  cv::bitwise_or(a, b, u);
  return static_cast<double>(cv::countNonZero(i)) / cv::countNonZero(u);
}

// A frame: a textured background with a skin-coloured hand pasted in.
cv::Mat Frame(const cv::Mat& background, const cv::Mat& hand, double brightness) {
  cv::Mat frame;
  background.convertTo(frame, -1, brightness);
  cv::Mat skin(frame.size(), CV_8UC3, cv::Scalar(140, 170, 220));  // BGR skin
  cv::Mat shade;
  skin.convertTo(shade, -1, brightness);
  shade.copyTo(frame, hand);
  return frame;
}

cv::Mat Background() {
  cv::Mat bg(240, 320, CV_8UC3);
  cv::RNG rng(4);
  rng.fill(bg, cv::RNG::UNIFORM, cv::Scalar(40, 90, 40), cv::Scalar(90, 160, 90));
  cv::GaussianBlur(bg, bg, {9, 9}, 0);
  return bg;
}

TEST(HandExtractor, FindsTheHandAgainstTheBackground) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  for (int i = 0; i < 5; ++i) model.Add(bg);
  const cv::Mat hand = test::SyntheticHand(10);
  HandExtractor extractor;
  cv::Mat mask;
  extractor.Extract(Frame(bg, hand, 1.0), model, &mask);
  EXPECT_GT(IoU(mask, hand), 0.97);
}

TEST(HandExtractor, ToleratesABrightnessChange) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  model.Add(bg);
  const cv::Mat hand = test::SyntheticHand(-20);
  HandExtractor extractor;
  cv::Mat mask;
  for (double brightness : {0.8, 1.2}) {
    extractor.Extract(Frame(bg, hand, brightness), model, &mask);
    EXPECT_GT(IoU(mask, hand), 0.9) << brightness;
  }
}

TEST(HandExtractor, OpeningRemovesSpeckleNoise) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  model.Add(bg);
  cv::Mat frame = bg.clone();
  cv::RNG rng(1);
  for (int i = 0; i < 300; ++i) {  // isolated hot pixels
    frame.at<cv::Vec3b>(rng.uniform(0, 240), rng.uniform(0, 320)) = cv::Vec3b(255, 255, 255);
  }
  HandExtractor extractor;
  cv::Mat mask;
  extractor.Extract(frame, model, &mask);
  EXPECT_EQ(cv::countNonZero(mask), 0);
  ExtractorOptions bad;
  bad.hue_threshold = 500;
  EXPECT_THROW(HandExtractor{bad}, std::exception);
}

}  // namespace
}  // namespace handpose
