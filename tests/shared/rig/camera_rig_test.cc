#include "handpose/rig/camera_rig.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "test_paths.h"

namespace handpose {
namespace {

TEST(CameraRig, DefaultRigLooksAtTheHandFromPalmAndLittleFingerSide) {
  const CameraRig rig = CameraRig::Load(test::RigPath());
  const PinholeCamera& palm = rig.cameras[0];
  const PinholeCamera& side = rig.cameras[1];
  EXPECT_EQ(palm.width, 320);
  EXPECT_EQ(palm.height, 240);
  // The point looked at projects to the principal point.
  const Eigen::Vector2d c = palm.Project({0, 0.05, 0});
  EXPECT_NEAR(c.x(), palm.cx, 1e-9);
  EXPECT_NEAR(c.y(), palm.cy, 1e-9);
  // Up in the hand frame is up in the image; the fingers are above the wrist.
  EXPECT_LT(palm.Project({0, 0.15, 0}).y(), palm.Project({0, 0, 0}).y());
  EXPECT_LT(side.Project({0, 0.15, 0}).y(), side.Project({0, 0, 0}).y());
  // Camera 0 is on the palm side (+Z), camera 1 on the little-finger side (-X).
  EXPECT_NEAR((palm.camera_from_hand.inverse().translation() - Eigen::Vector3d(0, 0.05, 1)).norm(),
              0, 1e-9);
  EXPECT_NEAR((side.camera_from_hand.inverse().translation() - Eigen::Vector3d(-1, 0.05, 0)).norm(),
              0, 1e-9);
  // The thumb side (+X) appears on the right for camera 0.
  EXPECT_GT(palm.Project({0.05, 0.05, 0}).x(), palm.cx);
}

TEST(CameraRig, CanonicalYamlRoundTrips) {
  const CameraRig rig = CameraRig::Load(test::RigPath());
  const CameraRig again = CameraRig::Parse(rig.ToYaml(), "canonical");
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(again.cameras[i].name, rig.cameras[i].name);
    EXPECT_DOUBLE_EQ(again.cameras[i].fx, rig.cameras[i].fx);
    EXPECT_TRUE(again.cameras[i].camera_from_hand.isApprox(rig.cameras[i].camera_from_hand, 1e-15));
  }
  EXPECT_EQ(again.ToYaml(), rig.ToYaml());
}

TEST(CameraRig, BadRigsAreClearErrors) {
  const auto error = [](const std::string& text) {
    try {
      CameraRig::Parse(text, "rig.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("cameras: []").find("rig.yaml: a rig needs"), std::string::npos);
  EXPECT_NE(error("cameras: [\n  {name: a").find("rig.yaml: line"), std::string::npos);
  const std::string one =
      "  - {width: 320, height: 240, fx: 600, fy: 600, cx: 160, cy: 120, position: [0, 0, 1], "
      "look_at: [0, 0, 0], up: [0, 1, 0]}\n";
  EXPECT_TRUE(error("cameras:\n" + one + one).empty());
  EXPECT_NE(error("cameras:\n" + one + "  - {width: 320}\n").find("camera 1"), std::string::npos);
  std::string negative = one;
  negative.replace(negative.find("fx: 600"), 7, "fx: -1");
  EXPECT_NE(error("cameras:\n" + negative + one).find("focal"), std::string::npos);
  EXPECT_THROW(CameraRig::Load("/nonexistent/rig.yaml"), InputError);
  std::string distorted = one;
  distorted.replace(distorted.find("position"), 8, "distortion: [0.1, 0.2], position");
  EXPECT_NE(error("cameras:\n" + distorted + one).find("distortion must be 5 numbers"),
            std::string::npos);
  EXPECT_NE(error("version: 3\ncameras:\n" + one + one).find("rig version 3"), std::string::npos);
}

TEST(CameraRig, DistortionRoundTripsAndVersionOneRigsStillRead) {
  const std::string one =
      "  - {width: 320, height: 240, fx: 600, fy: 600, cx: 160, cy: 120, position: [0, 0, 1], "
      "look_at: [0, 0, 0], up: [0, 1, 0], distortion: [-0.25, 0.07, 0.001, -0.002, 0]}\n";
  const CameraRig rig = CameraRig::Parse("version: 2\ncameras:\n" + one + one, "rig.yaml");
  EXPECT_DOUBLE_EQ(rig.cameras[1].distortion[0], -0.25);
  EXPECT_DOUBLE_EQ(rig.cameras[1].distortion[3], -0.002);
  const CameraRig again = CameraRig::Parse(rig.ToYaml(), "canonical");
  EXPECT_EQ(again.cameras[0].distortion, rig.cameras[0].distortion);
  // The bundled rig is version 1, without distortion: an ideal pinhole.
  const CameraRig old = CameraRig::Load(test::RigPath());
  EXPECT_EQ(old.cameras[0].distortion, (std::array<double, 5>{}));
}

}  // namespace
}  // namespace handpose
