#include "handpose/matcher/hand_extractor.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <vector>

#include "handpose/core/error.h"
#include "handpose/features/run_pieces.h"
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

ExtractorOptions Method(ExtractionMethod method) {
  ExtractorOptions o;
  o.method = method;
  return o;
}

// Both implementations must pass the basic cases.
class EveryExtractor : public testing::TestWithParam<ExtractionMethod> {};

TEST_P(EveryExtractor, FindsTheHandAgainstTheBackground) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  for (int i = 0; i < 5; ++i) model.Add(bg);
  const cv::Mat hand = test::SyntheticHand(10);
  cv::Mat mask;
  HandExtractor::Create(Method(GetParam()), model)->Extract(Frame(bg, hand, 1.0), &mask);
  EXPECT_GT(IoU(mask, hand), 0.97);
}

TEST_P(EveryExtractor, ToleratesABrightnessChange) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  model.Add(bg);
  const cv::Mat hand = test::SyntheticHand(-20);
  cv::Mat mask;
  for (double brightness : {0.8, 1.2}) {
    HandExtractor::Create(Method(GetParam()), model)->Extract(Frame(bg, hand, brightness), &mask);
    EXPECT_GT(IoU(mask, hand), 0.9) << brightness;
  }
}

TEST_P(EveryExtractor, IgnoresSpeckleNoise) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  model.Add(bg);
  cv::Mat frame = bg.clone();
  cv::RNG rng(1);
  for (int i = 0; i < 300; ++i) {  // isolated hot pixels
    frame.at<cv::Vec3b>(rng.uniform(0, 240), rng.uniform(0, 320)) = cv::Vec3b(255, 255, 255);
  }
  cv::Mat mask;
  HandExtractor::Create(Method(GetParam()), model)->Extract(frame, &mask);
  EXPECT_EQ(cv::countNonZero(mask), 0);
}

TEST_P(EveryExtractor, RefusesAFrameOfAnotherSize) {
  BackgroundModel model;
  model.Add(Background());
  cv::Mat mask;
  EXPECT_THROW(HandExtractor::Create(Method(GetParam()), model)
                   ->Extract(cv::Mat::zeros(120, 160, CV_8UC3), &mask),
               InputError);
}

INSTANTIATE_TEST_SUITE_P(HandExtractor, EveryExtractor,
                         testing::Values(ExtractionMethod::kStatistical, ExtractionMethod::kHsv));

// What reads the mask next reads only the box the extractor says holds it.
void ExpectContentHoldsTheMask(const ExtractionStats& stats, const cv::Mat& mask) {
  const cv::Rect set = cv::boundingRect(mask);
  EXPECT_EQ(set & stats.content, set) << "content " << stats.content << ", mask " << set;
}

// Once it has found a hand the statistical extractor works round it; that
// must only save time: over a sequence of hands, the masks are those of an
// extractor that sees each frame afresh, whole.
void ExpectTheWholeFrameMasks(const std::vector<cv::Mat>& hands) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  for (int i = 0; i < 5; ++i) model.Add(bg);
  ExtractorOptions o;
  o.adapt_rate = 0;  // the fresh extractor has not adapted either
  const auto tracking = HandExtractor::Create(o, model);
  cv::Mat tracked, fresh;
  for (size_t i = 0; i < hands.size(); ++i) {
    const cv::Mat frame = Frame(bg, hands[i], 1.0);
    const ExtractionStats stats = tracking->Extract(frame, &tracked);
    HandExtractor::Create(o, model)->Extract(frame, &fresh);
    ASSERT_GT(IoU(tracked, hands[i]), 0.97) << "frame " << i;
    EXPECT_EQ(cv::norm(tracked, fresh, cv::NORM_L1), 0) << "frame " << i;
    ExpectContentHoldsTheMask(stats, tracked);
  }
}

TEST(StatisticalExtractor, WorkingRoundTheHandGivesTheWholeFrameMask) {
  std::vector<cv::Mat> hands;
  for (int step = 0; step < 20; ++step) {  // 7 pixels a frame: within the region
    hands.push_back(
        test::SyntheticHand(-30 + 3 * step, {320, 240}, cv::Point2d(90.0 + 7 * step, 165)));
  }
  ExpectTheWholeFrameMasks(hands);
}

// A hand that moved further than the region reaches (or a cut in the video)
// is found again at once, not lost; the frame is then done whole, the part
// done first kept.
TEST(StatisticalExtractor, FindsAHandThatJumped) {
  std::vector<cv::Mat> hands;
  // 80 -> 240: nothing where the hand was; 120 -> 150: past the reach.
  for (const int wrist_x : {80, 240, 240, 120, 150}) {
    hands.push_back(test::SyntheticHand(0, {320, 240}, cv::Point2d(wrist_x, 165)));
  }
  ExpectTheWholeFrameMasks(hands);
}

// A hand still for a while and then moving a little past the region kept
// round it (the fingers opening, a start) is looked for in a larger region
// before the whole frame.
TEST(StatisticalExtractor, FollowsAHandThatOutgrewItsRegion) {
  std::vector<cv::Mat> hands;
  // Still, so that the region is the least reach round it; then 12 and 20
  // pixels up, past that reach.
  for (const double wrist_y : {165.0, 165.0, 165.0, 165.0, 153.0, 153.0, 133.0}) {
    hands.push_back(test::SyntheticHand(10, {320, 240}, cv::Point2d(150, wrist_y)));
  }
  ExpectTheWholeFrameMasks(hands);
}

// The region reaches least behind a hand moving sideways (its trailing side
// moved in): a hand that turns back at the same speed moves past that side's
// reach, and is found in the region grown on that side.
TEST(StatisticalExtractor, FollowsAHandThatTurnsBack) {
  std::vector<cv::Mat> hands;
  for (int step = 0; step < 16; ++step) {  // right 7 pixels a frame, then left
    const int x = step < 8 ? 7 * step : 7 * (16 - step);
    hands.push_back(test::SyntheticHand(0, {320, 240}, cv::Point2d(100.0 + x, 165)));
  }
  ExpectTheWholeFrameMasks(hands);
}

// The box of the largest piece of a mask, as the features take it.
cv::Rect LargestPieceBox(const cv::Mat& mask) {
  RunPieces pieces;
  FindRunPieces(mask, &pieces);
  cv::Rect box;
  for (const PixelRun& run : pieces.runs) {
    if (run.piece == pieces.Largest()) box |= cv::Rect(run.from, run.y, run.to - run.from, 1);
  }
  return box;
}

// A wrist over a background of its own colour cuts the hand from its forearm:
// the gap is closed, so that the hand still enters from the border; a shape
// farther from a piece at the border stays apart.
TEST(StatisticalExtractor, JoinsAHandToItsForearmAcrossACamouflagedWrist) {
  const cv::Mat bg = Background();
  BackgroundModel model;
  for (int i = 0; i < 5; ++i) model.Add(bg);
  const cv::Mat hand = test::SyntheticHand(0);
  cv::Mat frame = Frame(bg, hand, 1.0);
  const cv::Rect wrist(0, 168, 320, 8);  // below the wrist point: the forearm only
  bg(wrist).copyTo(frame(wrist));
  cv::Mat mask;
  const ExtractionStats stats = HandExtractor::Create({}, model)->Extract(frame, &mask);
  EXPECT_EQ(LargestPieceBox(mask).br().y, 240);
  EXPECT_GT(IoU(mask, hand), 0.95);
  ExpectContentHoldsTheMask(stats, mask);  // what the bridge closed too

  cv::Mat apart = bg.clone(), shapes = cv::Mat::zeros(bg.size(), CV_8UC1);
  cv::circle(shapes, {160, 80}, 40, cv::Scalar(255), cv::FILLED);
  cv::rectangle(shapes, cv::Rect(150, 150, 20, 90), cv::Scalar(255), cv::FILLED);  // 30 px below
  apart.setTo(cv::Scalar(140, 170, 220), shapes);
  HandExtractor::Create({}, model)->Extract(apart, &mask);
  EXPECT_LT(LargestPieceBox(mask).br().y, 130);
}

// A hole in the mask where the background has the hand's colour is the hand
// over it, and is filled; one where the frame shows the background (the gap
// of a pinch) stays.
TEST(StatisticalExtractor, FillsAHoleOfTheHandsColourNotAGapShowingTheBackground) {
  cv::Mat bg = Background();
  const cv::Point patch(130, 120), gap(190, 120);
  cv::circle(bg, patch, 8, cv::Scalar(140, 170, 220), cv::FILLED);  // Frame's skin
  BackgroundModel model;
  for (int i = 0; i < 5; ++i) model.Add(bg);
  cv::Mat hand = cv::Mat::zeros(bg.size(), CV_8UC1);
  cv::rectangle(hand, cv::Rect(100, 60, 120, 180), cv::Scalar(255), cv::FILLED);
  cv::circle(hand, gap, 8, cv::Scalar(0), cv::FILLED);
  cv::Mat mask;
  HandExtractor::Create({}, model)->Extract(Frame(bg, hand, 1.0), &mask);
  EXPECT_EQ(mask.at<uint8_t>(patch), 255);
  EXPECT_EQ(mask.at<uint8_t>(gap), 0);
  EXPECT_GT(IoU(mask, hand), 0.97);
}

TEST(HandExtractor, RefusesBadOptionsAndNoBackground) {
  BackgroundModel model;
  model.Add(Background());
  ExtractorOptions bad;
  bad.hue_threshold = 500;
  EXPECT_THROW(HandExtractor::Create(bad, model), InputError);
  bad = {};
  bad.weak_sigmas = bad.strong_sigmas + 1;
  EXPECT_THROW(HandExtractor::Create(bad, model), InputError);
  EXPECT_THROW(HandExtractor::Create({}, BackgroundModel{}), InputError);
}

}  // namespace
}  // namespace handpose
