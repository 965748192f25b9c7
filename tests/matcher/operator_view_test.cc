#include "handpose/matcher/operator_view.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"
#include "test_paths.h"

namespace handpose {
namespace {

// A frame pair with a rectangular "hand" mask in both cameras, and an
// estimate of the rest pose but for one angle.
class OperatorViewTest : public ::testing::Test {
 protected:
  OperatorViewTest()
      : model_(HandModel::Load(test::MeshPath())), rig_(CameraRig::Load(test::RigPath())) {
    input_.usable = true;
    input_.index = 7;
    for (int cam = 0; cam < 2; ++cam) {
      input_.images[cam] = cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
      masks_[cam] = cv::Mat::zeros(240, 320, CV_8UC1);
      masks_[cam](hand_box_).setTo(255);
    }
    result_.input = &input_;
    result_.masks = &masks_;
    result_.estimate.hand = true;
    result_.estimate.confidence = 0.8f;
  }

  // Pixels of the picture inside `r` within `tolerance` of `colour` in every channel.
  static int Count(const cv::Mat& picture, const cv::Rect& r, const cv::Scalar& colour,
                   double tolerance = 0) {
    cv::Mat hits;
    const cv::Scalar t = cv::Scalar::all(tolerance);
    cv::inRange(picture(r), colour - t, colour + t, hits);
    return cv::countNonZero(hits);
  }

  HandModel model_;
  CameraRig rig_;
  cv::Rect hand_box_{100, 60, 80, 120};
  StereoFrame input_;
  std::array<cv::Mat, 2> masks_;
  FrameResult result_;
  const cv::Scalar green_{0, 255, 0}, silhouette_{90, 110, 140};
};

TEST_F(OperatorViewTest, OutlinesTheMaskWhereItIsAtTheViewsScale) {
  OperatorView view({}, model_, rig_, {false, false});
  const cv::Mat& picture = view.Compose(result_, 30);
  // Two 480x360 camera panels over two estimate panels, the side column, a status line.
  EXPECT_EQ(picture.size(), cv::Size(1280, 744));
  for (int cam = 0; cam < 2; ++cam) {
    // The mask's left edge, x = 100 at scale 1.5, below a 24-pixel status line.
    const int x = cam * 480 + cvRound(100.5 * 1.5 - 0.5), y = 24 + cvRound(120.5 * 1.5 - 0.5);
    // An antialiased line: nearly green along it, a pixel either side allowed.
    EXPECT_GE(Count(picture, {x - 1, y - 5, 3, 11}, green_, 60), 11) << "camera " << cam;
    // Nothing green inside the mask or away from it.
    EXPECT_EQ(Count(picture, {x + 20, y - 5, 40, 11}, green_, 60), 0);
    EXPECT_EQ(Count(picture, {x - 60, y - 5, 40, 11}, green_, 60), 0);
  }
}

TEST_F(OperatorViewTest, DrawsTheEstimateOnlyWithAHand) {
  OperatorView view({}, model_, rig_, {false, false});
  const cv::Rect estimate0(0, 24 + 360, 480, 360);
  EXPECT_GT(Count(view.Compose(result_, 30), estimate0, silhouette_), 10000);
  result_.estimate.hand = false;
  result_.estimate.note = "camera 0: no hand";
  EXPECT_EQ(Count(view.Compose(result_, 30), estimate0, silhouette_), 0);
}

TEST_F(OperatorViewTest, MirroredCameraShowsTheMirrorImage) {
  OperatorView plain({}, model_, rig_, {false, false});
  OperatorView mirrored({}, model_, rig_, {false, true});
  // Below the panel's caption.
  const cv::Rect estimate1(480, 24 + 360 + 24, 480, 336);
  cv::Mat a = plain.Compose(result_, 30)(estimate1).clone();
  cv::Mat b = mirrored.Compose(result_, 30)(estimate1).clone();
  cv::flip(a, a, 1);
  cv::Mat same_a, same_b;
  cv::inRange(a, silhouette_, silhouette_, same_a);
  cv::inRange(b, silhouette_, silhouette_, same_b);
  const int area = cv::countNonZero(same_a);
  ASSERT_GT(area, 10000);
  // The same silhouette up to a pixel's rounding along its outline.
  EXPECT_LT(cv::countNonZero(same_a ^ same_b), area / 20);
  // And not what the unmirrored camera shows (the hand is not symmetric).
  cv::flip(same_a, same_a, 1);
  EXPECT_GT(cv::countNonZero(same_a ^ same_b), area / 10);
}

TEST_F(OperatorViewTest, AngleBarsGrowWithTheAngle) {
  OperatorView view({}, model_, rig_, {false, false});
  const int row = DofIndex("index_pip_flexion");
  // The side column's bar of that angle: 20 pixels a row from 24 below the status line.
  const cv::Rect bar(960 + 130, 24 + 24 + row * 20, 130, 20);
  result_.estimate.pose[Dof::kIndexPipFlexion] = 20;
  const int small = Count(view.Compose(result_, 30), bar, green_);
  result_.estimate.pose[Dof::kIndexPipFlexion] = 80;
  const int large = Count(view.Compose(result_, 30), bar, green_);
  EXPECT_GT(small, 0);
  EXPECT_GT(large, 3 * small);
}

TEST_F(OperatorViewTest, SmallPanelsKeepTheSideColumnWhole) {
  OperatorViewOptions o;
  o.scale = 0.5;  // 160x120 camera panels: the side column sets the height
  OperatorView view(o, model_, rig_, {false, false});
  const cv::Mat& picture = view.Compose(result_, 30);
  EXPECT_EQ(picture.cols, 2 * 160 + 320);
  EXPECT_GE(picture.rows, 24 + 24 + 21 * 20 + 250);
}

TEST(OperatorViewOptions, RefusesAbsurdScales) {
  OperatorViewOptions o;
  o.scale = 0.1;
  EXPECT_THROW(o.Check(), InputError);
  o.scale = 2;
  EXPECT_NO_THROW(o.Check());
}

}  // namespace
}  // namespace handpose
