#include "handpose/builder/lens_renderer.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "test_paths.h"

namespace handpose {
namespace {

double Iou(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a & b)) / std::max(1, cv::countNonZero(a | b));
}

// Through a barrel lens the hand is drawn as OpenCV's model of that lens says:
// undistorting the render (as handmatch run --cameras does a frame) gives the
// pinhole's picture back.
TEST(LensRendererTest, UndistortingTheLensRenderGivesThePinholes) {
  const HandModel model = HandModel::Load(test::MeshPath());
  PosedMesh mesh;
  model.Pose(HandPose::Parse("index_pip_flexion=40,wrist_flexion=20"), Handedness::kRight, &mesh);
  PinholeCamera pinhole = CameraRig::Load(test::RigPath()).cameras[0];
  pinhole.fx = pinhole.fy = 250;  // a webcam's 65 degrees
  pinhole.camera_from_hand = PinholeCamera::LookAt({0.06, 0.02, 0.42}, {0.06, 0.02, 0}, {0, 1, 0});
  PinholeCamera lens = pinhole;
  lens.distortion = {-0.30, 0.10, 0, 0, 0};
  cv::Mat straight, bent;
  LensRenderer(pinhole).RenderMask(mesh, &straight);
  LensRenderer through_lens(lens);
  ASSERT_TRUE(through_lens.distorted());
  through_lens.RenderMask(mesh, &bent);
  ASSERT_EQ(bent.size(), straight.size());
  const cv::Matx33d k(lens.fx, 0, lens.cx, 0, lens.fy, lens.cy, 0, 0, 1);
  cv::Mat undistorted;
  cv::undistort(bent, undistorted, k, lens.distortion);
  cv::threshold(undistorted, undistorted, 127, 255, cv::THRESH_BINARY);
  EXPECT_LT(Iou(bent, straight), 0.9);  // the lens matters here (the hand off centre)
  EXPECT_GT(Iou(undistorted, straight), 0.97);
  // The forearm still leaves the image: the canvas covers the lens's wider view.
  EXPECT_GT(cv::countNonZero(bent.row(bent.rows - 1)), 5);
}

TEST(LensRendererTest, WithoutDistortionItIsThePlainRender) {
  const HandModel model = HandModel::Load(test::MeshPath());
  PosedMesh mesh;
  model.Pose(HandPose{}, Handedness::kRight, &mesh);
  const PinholeCamera camera = CameraRig::Load(test::RigPath()).cameras[1];
  cv::Mat plain, through;
  OffscreenRenderer(camera.width, camera.height).RenderMask(mesh, camera, &plain);
  LensRenderer lens(camera);
  EXPECT_FALSE(lens.distorted());
  lens.RenderMask(mesh, &through);
  EXPECT_EQ(cv::countNonZero(plain != through), 0);
}

}  // namespace
}  // namespace handpose
