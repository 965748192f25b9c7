#include "handpose/builder/offscreen_renderer.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>

#include "handpose/features/feature_extractor.h"
#include "handpose/render/silhouette_rasterizer.h"
#include "test_paths.h"

namespace handpose {
namespace {

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new HandModel(HandModel::Load(test::MeshPath()));
    rig_ = new CameraRig(CameraRig::Load(test::RigPath()));
    renderer_ = new OffscreenRenderer(320, 240);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete rig_;
    delete model_;
  }
  static cv::Mat Mask(const HandPose& pose, int cam, Handedness hand = Handedness::kRight) {
    PosedMesh mesh;
    model_->Pose(pose, hand, &mesh);
    cv::Mat mask;
    renderer_->RenderMask(mesh, rig_->cameras[cam], &mask);
    return mask.clone();
  }
  static HandPose RandomPose(std::mt19937& rng) {
    HandPose p;
    for (int d = 0; d < kNumDofs; ++d) {
      p.deg[d] =
          std::uniform_real_distribution<double>(DofTable()[d].min_deg, DofTable()[d].max_deg)(rng);
    }
    return p;
  }
  static HandModel* model_;
  static CameraRig* rig_;
  static OffscreenRenderer* renderer_;
};
HandModel* RendererTest::model_ = nullptr;
CameraRig* RendererTest::rig_ = nullptr;
OffscreenRenderer* RendererTest::renderer_ = nullptr;

double IoU(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat both, either;
  cv::bitwise_and(a, b, both);
  cv::bitwise_or(a, b, either);
  return static_cast<double>(cv::countNonZero(both)) / std::max(1, cv::countNonZero(either));
}

// The core's CPU rasterizer (what a fit renders) and OSMesa (what the database
// was built with) must draw the same silhouettes: the fit and the database
// live in one world.
TEST_F(RendererTest, TheCoreRasterizerAgreesWithOsMesa) {
  std::mt19937 rng(11);
  SilhouetteRasterizer rasterizer;
  PosedMesh mesh;
  cv::Mat ours;
  double worst = 1;
  for (int i = 0; i < 30; ++i) {
    const HandPose pose = RandomPose(rng);
    const Handedness hand = i % 2 ? Handedness::kLeft : Handedness::kRight;
    model_->Pose(pose, hand, &mesh);
    for (int cam = 0; cam < 2; ++cam) {
      rasterizer.Render(mesh, rig_->cameras[cam], &ours);
      worst = std::min(worst, IoU(ours, Mask(pose, cam, hand)));
    }
  }
  EXPECT_GE(worst, 0.99);
}

// The fit draws a pose's unchanged part once and only the moved part anew:
// the mesh drawn in parts must be the whole render, bit for bit, and the
// boxes the draws return those of what they set.
TEST_F(RendererTest, TheCoreRasterizerDrawsAMeshInPartsAsAWhole) {
  std::mt19937 rng(12);
  SilhouetteRasterizer rasterizer;
  PosedMesh mesh;
  cv::Mat whole, parts;
  for (int i = 0; i < 10; ++i) {
    const HandPose pose = RandomPose(rng);
    model_->Pose(pose, i % 2 ? Handedness::kLeft : Handedness::kRight, &mesh);
    // Every third triangle in one part, the rest in the other.
    std::array<std::vector<uint32_t>, 2> part;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      std::vector<uint32_t>& into = part[(t / 3) % 3 == 0];
      into.insert(into.end(), &mesh.indices[t], &mesh.indices[t] + 3);
    }
    for (int cam = 0; cam < 2; ++cam) {
      const PinholeCamera& camera = rig_->cameras[cam];
      const cv::Rect drawn = rasterizer.Render(mesh, camera, &whole);
      EXPECT_EQ(drawn, cv::boundingRect(whole)) << "pose " << i << ", camera " << cam;
      parts = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
      const cv::Rect first = rasterizer.Draw(mesh, part[0], camera, &parts);
      EXPECT_EQ(first, cv::boundingRect(parts));
      EXPECT_LT(cv::countNonZero(parts), cv::countNonZero(whole));
      // The second part projecting its own vertices alone, by a rasterizer
      // that has projected none before.
      std::vector<uint32_t> vertices(part[1]);
      std::sort(vertices.begin(), vertices.end());
      vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
      SilhouetteRasterizer fresh;
      const cv::Rect second = fresh.Draw(mesh, part[1], camera, &parts, &vertices);
      EXPECT_EQ(first | second, drawn);
      EXPECT_EQ(cv::countNonZero(whole != parts), 0) << "pose " << i << ", camera " << cam;
    }
  }
}

TEST_F(RendererTest, HandIsUprightWithTheForearmLeavingAtTheBottom) {
  for (int cam = 0; cam < 2; ++cam) {
    const cv::Mat mask = Mask(HandPose{}, cam);
    EXPECT_GT(cv::countNonZero(mask), 3000) << cam;
    EXPECT_GT(cv::countNonZero(mask.row(239)), 10) << "forearm at the bottom, camera " << cam;
    EXPECT_EQ(cv::countNonZero(mask.row(0)), 0) << "nothing at the top, camera " << cam;
    EXPECT_EQ(cv::countNonZero(mask.col(0)), 0);
    EXPECT_EQ(cv::countNonZero(mask.col(319)), 0);
  }
}

TEST_F(RendererTest, RenderMatchesThePinholeProjectionOfTheJoints) {
  std::mt19937 rng(7);
  int inside = 0, total = 0;
  for (int i = 0; i < 40; ++i) {
    const HandPose pose = RandomPose(rng);
    const auto joints = model_->JointPositions(pose, Handedness::kRight);
    for (int cam = 0; cam < 2; ++cam) {
      const cv::Mat mask = Mask(pose, cam);
      // Joints inside the fingers and palm project onto the silhouette (the skin
      // surrounds them); check the MCPs and PIPs, which are well inside.
      for (int j : {6, 7, 11, 12, 16, 17, 21, 22}) {
        const Eigen::Vector2d px = rig_->cameras[cam].Project(joints[j]);
        const cv::Point p(static_cast<int>(std::lround(px.x())),
                          static_cast<int>(std::lround(px.y())));
        if (p.x < 0 || p.y < 0 || p.x >= 320 || p.y >= 240) continue;
        ++total;
        inside += mask.at<uint8_t>(p) != 0;
      }
    }
  }
  EXPECT_GT(total, 500);
  EXPECT_GE(inside, total * 99 / 100) << inside << " of " << total;
}

TEST_F(RendererTest, LeftHandIsTheMirrorImageSeenByTheCentredCamera) {
  const HandPose pose =
      HandPose::Parse("index_pip_flexion=50,thumb_cm_flexion=20,wrist_deviation=10");
  const cv::Mat right = Mask(pose, 0, Handedness::kRight);
  const cv::Mat left = Mask(pose, 0, Handedness::kLeft);
  cv::Mat flipped, diff;
  cv::flip(right, flipped, 1);
  cv::absdiff(flipped, left, diff);
  // Rasterisation ties at pixel centres differ at the edge only.
  EXPECT_LT(cv::countNonZero(diff), cv::countNonZero(right) / 50);
  EXPECT_GT(cv::countNonZero(left), 3000);
}

// The probe's pitfall: the distance-transform maximum on the forearm, not the
// palm, in side views (from the side the forearm is as thick as the palm).
TEST_F(RendererTest, ReferencePointStaysOnTheHandInPalmAndSideViews) {
  const FeatureExtractor extractor;
  std::mt19937 rng(11);
  std::array<int, 2> off_hand{0, 0}, count{0, 0};
  for (int i = 0; i < 200; ++i) {
    const HandPose pose = RandomPose(rng);
    for (int cam = 0; cam < 2; ++cam) {
      PosedMesh mesh;
      model_->Pose(pose, Handedness::kRight, &mesh);
      cv::Mat mask, hand_only;
      renderer_->RenderMask(mesh, rig_->cameras[cam], &mask);
      const HandFeatures f = extractor.Extract(mask);
      if (!f.ok()) continue;
      ++count[cam];
      // Where the hand alone (no forearm triangles) covers the image, with a pixel
      // of slack for the edge: the reference point must be there.
      mesh.indices.resize(mesh.hand_index_count);
      renderer_->RenderMask(mesh, rig_->cameras[cam], &hand_only);
      cv::dilate(hand_only, hand_only, cv::Mat());
      const cv::Point ref(static_cast<int>(f.reference_point.x),
                          static_cast<int>(f.reference_point.y));
      if (hand_only.at<uint8_t>(ref) == 0) ++off_hand[cam];
    }
  }
  EXPECT_GT(count[0], 190);
  EXPECT_GT(count[1], 190);
  std::printf("reference point off the hand: palm camera %d of %d, side camera %d of %d\n",
              off_hand[0], count[0], off_hand[1], count[1]);
  EXPECT_LE(off_hand[0], count[0] / 100) << "palm camera";
  EXPECT_LE(off_hand[1], count[1] / 100) << "side camera";
}

}  // namespace
}  // namespace handpose
