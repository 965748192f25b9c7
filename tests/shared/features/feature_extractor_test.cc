#include "handpose/features/feature_extractor.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "synthetic_masks.h"

namespace handpose {
namespace {

const FeatureExtractor& Extractor() {
  static const FeatureExtractor extractor;
  return extractor;
}

TEST(FeatureExtractor, FloatingRectangleHasExactAnswers) {
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
  mask(cv::Rect(140, 60, 40, 120)).setTo(255);
  const HandFeatures f = Extractor().Extract(mask);
  ASSERT_TRUE(f.ok());
  EXPECT_FALSE(f.forearm_found);
  EXPECT_EQ(f.component_area, 40 * 120);
  // The DT maximum, 20, is a ridge: columns 159-160, rows 79-160. Its centroid is
  // (159.5, 119.5); the first of the four ridge pixels nearest it is (159, 119).
  EXPECT_EQ(f.reference_point, cv::Point2d(159, 119));
  EXPECT_FLOAT_EQ(f.reference_radius, 20);
  // Cutout: rows 60..139 (bottom = 119 + 20), columns 140..179.
  EXPECT_EQ(f.cutout_size, cv::Size(40, 80));
  EXPECT_FLOAT_EQ(f.proportions[0], 80.0f / 120.0f);  // tall
  EXPECT_FLOAT_EQ(f.proportions[1], 59.0f / 80.0f);   // top-heavy
  EXPECT_FLOAT_EQ(f.proportions[2], 20.0f / 40.0f);   // right-biased
  for (float c : f.cells) EXPECT_FLOAT_EQ(c, 1.0f);
  EXPECT_EQ(f.hand_area, 3200);
}

TEST(FeatureExtractor, LShape) {
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
  mask(cv::Rect(100, 40, 30, 150)).setTo(255);   // the bar
  mask(cv::Rect(100, 140, 100, 50)).setTo(255);  // the foot, 50 thick
  const HandFeatures f = Extractor().Extract(mask);
  ASSERT_TRUE(f.ok());
  // The widest place is the foot: radius 25 there, against 15 in the bar.
  EXPECT_GE(f.reference_radius, 25);
  EXPECT_LE(f.reference_radius, 26.5);
  EXPECT_GE(f.reference_point.y, 160);
  EXPECT_LE(f.reference_point.y, 166);
  EXPECT_GE(f.reference_point.x, 120);
  EXPECT_LE(f.reference_point.x, 176);
  EXPECT_EQ(f.cutout_size, cv::Size(100, 150));  // the foot reaches the bottom: all of it
  EXPECT_FLOAT_EQ(f.proportions[0], 150.0f / 250.0f);
  EXPECT_NEAR(f.proportions[1], (f.reference_point.y - 40) / 150.0, 1e-6);
  EXPECT_NEAR(f.proportions[2], (199 - f.reference_point.x) / 100.0, 1e-6);
  EXPECT_FLOAT_EQ(f.cells[0], 1.0f);   // top-left: the bar
  EXPECT_FLOAT_EQ(f.cells[7], 0.0f);   // top-right: empty
  EXPECT_FLOAT_EQ(f.cells[63], 1.0f);  // bottom-right: the foot
}

TEST(FeatureExtractor, RectangleFromTheBorderIsAnUprightForearm) {
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8UC1);
  mask(cv::Rect(140, 100, 40, 140)).setTo(255);
  const HandFeatures f = Extractor().Extract(mask);
  EXPECT_TRUE(f.forearm_found);
  EXPECT_NEAR(f.inclination_deg, 0, 0.5);
  // S and E: the first outline points off the bottom border.
  EXPECT_EQ(f.s.y, 238);
  EXPECT_EQ(f.e.y, 238);
  // The straight edges end near the top corners.
  EXPECT_LT(f.s_end.y, 115);
  EXPECT_LT(f.e_end.y, 115);
}

TEST(FeatureExtractor, SyntheticHandKeepsTheReferencePointOnThePalm) {
  const cv::Mat mask = test::SyntheticHand(0);
  const HandFeatures f = Extractor().Extract(mask);
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f.forearm_found);
  EXPECT_NEAR(f.inclination_deg, 0, 1.0);
  // Palm spans y in [103, 167] (wrist at 165); the forearm is below.
  EXPECT_LT(f.reference_point.y, 165);
  EXPECT_GT(f.reference_point.y, 103);
  EXPECT_NEAR(f.reference_point.x, 160, 6);
  // The cutout stops at the palm: no forearm inside it.
  EXPECT_LT(f.cutout_size.height, 165 - (165 - 62 - 54) + 6);
}

TEST(FeatureExtractor, InclinationCorrectionUndoesA30DegreeForearm) {
  const HandFeatures upright = Extractor().Extract(test::SyntheticHand(0));
  for (double angle : {30.0, -30.0, 15.0}) {
    const HandFeatures tilted = Extractor().Extract(test::SyntheticHand(angle));
    ASSERT_TRUE(tilted.ok()) << angle;
    EXPECT_NEAR(tilted.inclination_deg, angle, 2.0);
    for (int k = 0; k < kNumProportions; ++k) {
      EXPECT_NEAR(tilted.proportions[k], upright.proportions[k], 0.03) << angle << " " << k;
    }
    double diff = 0;
    for (int k = 0; k < kNumCells; ++k) diff += std::abs(tilted.cells[k] - upright.cells[k]);
    EXPECT_LT(diff / kNumCells, 0.05) << angle;
  }
}

TEST(FeatureExtractor, NoHandAndTooSmall) {
  EXPECT_EQ(Extractor().Extract(cv::Mat::zeros(240, 320, CV_8UC1)).status, FeatureStatus::kNoHand);
  cv::Mat speck = cv::Mat::zeros(240, 320, CV_8UC1);
  speck(cv::Rect(10, 10, 5, 5)).setTo(255);
  EXPECT_EQ(Extractor().Extract(speck).status, FeatureStatus::kTooSmall);
}

TEST(FeatureExtractor, LargestComponentWinsOverNoise) {
  cv::Mat mask = test::SyntheticHand(0);
  const HandFeatures clean = Extractor().Extract(mask);
  mask(cv::Rect(5, 5, 12, 12)).setTo(255);
  mask(cv::Rect(290, 20, 8, 30)).setTo(255);
  const HandFeatures noisy = Extractor().Extract(mask);
  EXPECT_EQ(noisy.component_area, clean.component_area);
  EXPECT_EQ(noisy.cells, clean.cells);
  EXPECT_EQ(noisy.proportions, clean.proportions);
}

// A render knows the box it drew: features over that box alone are those of
// the whole mask.
TEST(FeatureExtractor, AContentBoxGivesTheFeaturesOfTheWholeMask) {
  for (const double angle : {0.0, 25.0, -40.0}) {
    cv::Mat mask = test::SyntheticHand(angle);
    mask(cv::Rect(30, 30, 9, 9)).setTo(255);  // a second piece, smaller
    cv::Mat upright, upright_in_box;
    cv::Rect cutout, cutout_in_box;
    const HandFeatures whole = Extractor().Extract(mask, &upright, &cutout);
    const HandFeatures in_box =
        Extractor().Extract(mask, &upright_in_box, &cutout_in_box, cv::boundingRect(mask));
    EXPECT_EQ(in_box.component_box, whole.component_box) << angle;
    EXPECT_EQ(in_box.border_sides, whole.border_sides) << angle;
    EXPECT_EQ(in_box.reference_point, whole.reference_point) << angle;
    EXPECT_EQ(in_box.cells, whole.cells) << angle;
    EXPECT_EQ(cutout_in_box, cutout) << angle;
    EXPECT_EQ(cv::countNonZero(upright_in_box != upright), 0) << angle;
  }
}

// A fit's finger trial is featured in the frame of the pose it moved from: in
// the mask's own frame that is Extract, and the frame given is the one used.
TEST(FeatureExtractor, InTheFrameItFoundItGivesTheSameFeatures) {
  for (const double angle : {0.0, 25.0, -40.0}) {
    const cv::Mat mask = test::SyntheticHand(angle);
    HandFrame frame;
    cv::Mat upright, upright_in_frame;
    cv::Rect cutout, cutout_in_frame;
    const HandFeatures own = Extractor().Extract(mask, &upright, &cutout, {}, &frame);
    ASSERT_TRUE(own.ok()) << angle;
    EXPECT_EQ(cv::Point2d(frame.reference), own.reference_point) << angle;
    EXPECT_EQ(frame.forearm.angle_deg, own.inclination_deg) << angle;
    const HandFeatures given =
        Extractor().ExtractInFrame(mask, frame, &upright_in_frame, &cutout_in_frame);
    EXPECT_EQ(given.cells, own.cells) << angle;
    EXPECT_EQ(given.proportions, own.proportions) << angle;
    EXPECT_EQ(cutout_in_frame, cutout) << angle;
    EXPECT_EQ(cv::countNonZero(upright_in_frame != upright), 0) << angle;

    // The reference point 6 pixels nearer the fingers: the cutout's bottom with it.
    HandFrame moved = frame;
    moved.reference +=
        cv::Point(cvRound(6 * frame.forearm.direction.x), cvRound(6 * frame.forearm.direction.y));
    const HandFeatures shifted = Extractor().ExtractInFrame(mask, moved, nullptr, nullptr);
    ASSERT_TRUE(shifted.ok()) << angle;
    EXPECT_EQ(shifted.reference_point, cv::Point2d(moved.reference)) << angle;
    EXPECT_NEAR(shifted.cutout_size.height, own.cutout_size.height - 6, 1) << angle;
  }
}

// A fit asks for the upright cutout alone: the same cutout, frame and
// proportions, the cells not counted.
TEST(FeatureExtractor, WithoutCellsTheRestIsTheSame) {
  for (const double angle : {0.0, -40.0}) {
    const cv::Mat mask = test::SyntheticHand(angle);
    HandFrame frame, frame_alone;
    cv::Mat upright, upright_alone;
    cv::Rect cutout, cutout_alone;
    const HandFeatures all = Extractor().Extract(mask, &upright, &cutout, {}, &frame);
    const HandFeatures alone =
        Extractor().Extract(mask, &upright_alone, &cutout_alone, {}, &frame_alone, false);
    ASSERT_TRUE(all.ok() && alone.ok()) << angle;
    EXPECT_GT(all.hand_area, 0) << angle;
    EXPECT_EQ(alone.hand_area, 0) << angle;
    EXPECT_EQ(alone.cells, decltype(alone.cells){}) << angle;
    EXPECT_EQ(alone.proportions, all.proportions) << angle;
    EXPECT_EQ(alone.reference_point, all.reference_point) << angle;
    EXPECT_EQ(frame_alone.reference, frame.reference) << angle;
    EXPECT_EQ(cutout_alone, cutout) << angle;
    EXPECT_EQ(cv::countNonZero(upright_alone != upright), 0) << angle;
  }
}

}  // namespace
}  // namespace handpose
