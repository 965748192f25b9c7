#include "handpose/matcher/view_plausibility.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <random>

#include "handpose/features/feature_extractor.h"
#include "handpose/matcher/skin_colour.h"
#include "synthetic_masks.h"

namespace handpose {
namespace {

ViewCheck Check(const cv::Mat& mask, double brightness = 1.0) {
  return CheckView(FeatureExtractor().Extract(mask), {brightness, 1.0}, PlausibilityOptions{});
}

TEST(ViewPlausibility, AHandWithItsForearmPasses) {
  EXPECT_EQ(Check(test::SyntheticHand(0)), ViewCheck::kPlausible);
  EXPECT_EQ(Check(test::SyntheticHand(35)), ViewCheck::kPlausible);  // from a corner
}

TEST(ViewPlausibility, WhatAFailedCameraMakesIsRefused) {
  const cv::Mat full(240, 320, CV_8UC1, cv::Scalar(255));  // lens cap, glare: all foreground
  EXPECT_EQ(Check(full), ViewCheck::kTooLarge);
  cv::Mat frame = cv::Mat::zeros(240, 320, CV_8UC1);  // a thin frame round the image
  cv::rectangle(frame, {0, 0}, {319, 239}, 255, 6);
  EXPECT_EQ(Check(frame), ViewCheck::kFramesImage);
  EXPECT_EQ(Check(test::SyntheticHand(0), 0.5), ViewCheck::kLightingChanged);
  EXPECT_EQ(Check(test::SyntheticHand(0), 1.6), ViewCheck::kLightingChanged);
  EXPECT_EQ(Check(test::SyntheticHand(0), 0.8), ViewCheck::kPlausible);  // within 1.3
}

TEST(ViewPlausibility, ShapesThatAreNoArmAreRefused) {
  cv::Mat floating = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::ellipse(floating, {160, 110}, {40, 55}, 0, 0, 360, 255, cv::FILLED);
  EXPECT_EQ(Check(floating), ViewCheck::kNoBorder);
  cv::Mat across = cv::Mat::zeros(240, 320, CV_8UC1);  // a bar from left to right and down
  cv::rectangle(across, {0, 100}, {319, 130}, 255, cv::FILLED);
  cv::rectangle(across, {150, 100}, {170, 239}, 255, cv::FILLED);
  EXPECT_EQ(Check(across), ViewCheck::kTooManyBorders);
  cv::Mat speck = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(speck, {0, 225}, {10, 239}, 255, cv::FILLED);  // 0.2% of the image
  EXPECT_EQ(Check(speck), ViewCheck::kTooSmall);
  EXPECT_EQ(Check(cv::Mat::zeros(240, 320, CV_8UC1)), ViewCheck::kNoHand);
}

TEST(ViewPlausibility, AShapeWithoutSkinIsRefused) {
  const HandFeatures hand = FeatureExtractor().Extract(test::SyntheticHand(0));
  EXPECT_EQ(CheckView(hand, {1.0, 0.1}, PlausibilityOptions{}), ViewCheck::kNotSkin);
  EXPECT_EQ(CheckView(hand, {1.0, 0.5}, PlausibilityOptions{}), ViewCheck::kPlausible);
}

TEST(SkinColour, SkinOfEveryToneIsSkinAndObjectColoursAreNot) {
  // BGR: light, medium and dark skin, and skin under warm light.
  for (const cv::Vec3b& skin : {cv::Vec3b(150, 175, 225), cv::Vec3b(95, 130, 180),
                                cv::Vec3b(45, 65, 100), cv::Vec3b(120, 160, 230)}) {
    EXPECT_TRUE(IsSkinColour(skin)) << skin;
  }
  // Blue, green, grey, black, saturated red paint, white.
  for (const cv::Vec3b& other :
       {cv::Vec3b(200, 80, 40), cv::Vec3b(60, 180, 60), cv::Vec3b(128, 128, 128),
        cv::Vec3b(5, 5, 10), cv::Vec3b(10, 10, 230), cv::Vec3b(250, 250, 250)}) {
    EXPECT_FALSE(IsSkinColour(other)) << other;
  }
  cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(200, 80, 40));
  const cv::Mat mask = test::SyntheticHand(0);
  EXPECT_EQ(SkinFraction(frame, mask), 0.0);
  frame.setTo(cv::Scalar(95, 130, 180), mask);
  EXPECT_EQ(SkinFraction(frame, mask), 1.0);
  EXPECT_EQ(SkinFraction(frame, cv::Mat::zeros(240, 320, CV_8UC1)), 0.0);
}

TEST(ViewPlausibility, SkinFractionSamplesEveryOtherPixelOfEveryOtherRow) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    // Odd sizes too: the mask is read eight bytes a step, then to its end.
    const cv::Size size(1 + static_cast<int>(rng() % 90), 1 + static_cast<int>(rng() % 40));
    cv::Mat frame(size, CV_8UC3), mask(size, CV_8UC1);
    cv::randu(frame, 0, 256);
    cv::randu(mask, 0, 256);
    cv::threshold(mask, mask, trial % 2 == 0 ? 250 : 100, 255, cv::THRESH_BINARY);
    int pixels = 0, skin = 0;
    for (int y = 0; y < size.height; y += 2) {
      for (int x = 0; x < size.width; x += 2) {
        if (mask.at<uint8_t>(y, x) == 0) continue;
        ++pixels;
        skin += IsSkinColour(frame.at<cv::Vec3b>(y, x));
      }
    }
    const double expected = pixels > 0 ? static_cast<double>(skin) / pixels : 0.0;
    EXPECT_EQ(SkinFraction(frame, mask), expected) << "trial " << trial;
    // Within a box that holds every set pixel: the same samples.
    const cv::Rect box = cv::boundingRect(mask);
    EXPECT_EQ(SkinFraction(frame, mask, box), expected) << "trial " << trial << ", " << box;
  }
}

TEST(ViewPlausibility, DisabledGatesPassAnyComponent) {
  PlausibilityOptions off;
  off.enabled = false;
  const cv::Mat full(240, 320, CV_8UC1, cv::Scalar(255));
  EXPECT_EQ(CheckView(FeatureExtractor().Extract(full), {0.2, 0.0}, off), ViewCheck::kPlausible);
}

}  // namespace
}  // namespace handpose
