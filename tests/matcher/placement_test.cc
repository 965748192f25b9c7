#include "handpose/matcher/placement.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "handpose/builder/natural_pose_prior.h"
#include "handpose/builder/offscreen_renderer.h"
#include "small_database.h"
#include "test_paths.h"

namespace handpose {
namespace {

// The small database and masks of natural poses it does not contain.
class PlacementTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = test::NewSmallDatabase("placement_small.h5");
    const HandModel model = HandModel::Load(test::MeshPath());
    const CameraRig rig = CameraRig::Load(test::RigPath());
    OffscreenRenderer renderer(320, 240);
    masks_ = new std::vector<std::array<cv::Mat, 2>>();
    PosedMesh mesh;
    for (int i = 0; i < 12; ++i) {
      model.Pose(SampleNaturalPose(777, i), Handedness::kRight, &mesh);
      std::array<cv::Mat, 2> pair;
      for (int cam = 0; cam < 2; ++cam) renderer.RenderMask(mesh, rig.cameras[cam], &pair[cam]);
      masks_->push_back({pair[0].clone(), pair[1].clone()});
    }
  }
  static void TearDownTestSuite() {
    delete masks_;
    delete db_;
  }
  static PoseDatabase* db_;
  static std::vector<std::array<cv::Mat, 2>>* masks_;
};
PoseDatabase* PlacementTest::db_ = nullptr;
std::vector<std::array<cv::Mat, 2>>* PlacementTest::masks_ = nullptr;

TEST_F(PlacementTest, DetectsWhichCamerasAreMirrored) {
  for (int combo = 0; combo < 4; ++combo) {
    const bool flip0 = combo & 1, flip1 = combo & 2;
    std::vector<std::array<cv::Mat, 2>> seen;
    for (const auto& pair : *masks_) {
      std::array<cv::Mat, 2> s;
      if (flip0)
        cv::flip(pair[0], s[0], 1);
      else
        s[0] = pair[0];
      if (flip1)
        cv::flip(pair[1], s[1], 1);
      else
        s[1] = pair[1];
      seen.push_back(s);
    }
    const Placement p = DetectPlacement(*db_, EstimatorOptions{}, seen);
    EXPECT_EQ(p.mirror[0], flip0) << "combination " << combo;
    EXPECT_EQ(p.mirror[1], flip1) << "combination " << combo;
    EXPECT_EQ(p.frames, 12);
  }
}

TEST_F(PlacementTest, EstimateHasAHandStateAndAConfidence) {
  PoseEstimator estimator(*db_, EstimatorOptions{});
  const Estimate e = estimator.FromMasks((*masks_)[0], 0.0);
  EXPECT_TRUE(e.hand);
  EXPECT_GT(e.candidates, 0u);
  EXPECT_GT(e.confidence, 0.3f);
  EXPECT_LE(e.confidence, 1.0f);
  const std::array<cv::Mat, 2> empty = {cv::Mat::zeros(240, 320, CV_8UC1),
                                        cv::Mat::zeros(240, 320, CV_8UC1)};
  const Estimate none = estimator.FromMasks(empty, 0.033);
  EXPECT_FALSE(none.hand);
  EXPECT_EQ(none.status[0], FeatureStatus::kNoHand);
}

}  // namespace
}  // namespace handpose
