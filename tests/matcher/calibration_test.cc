#include "handpose/matcher/calibration.h"

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "handpose/builder/board_views.h"
#include "handpose/core/error.h"
#include "test_paths.h"

namespace handpose {
namespace {

// A webcam-like rig: 640 x 480, 65 degrees across, barrel distortion, the two
// cameras 0.6 m from the hand and 90 degrees apart.
constexpr char kWebcamRig[] = R"(format: handpose-rig
version: 2
cameras:
  - name: palm
    width: 640
    height: 480
    fx: 500
    fy: 500
    cx: 322.5
    cy: 236.0
    distortion: [-0.28, 0.09, 0.0008, -0.0005, 0]
    position: [0.0, 0.05, 0.6]
    look_at: [0.0, 0.05, 0.0]
    up: [0.0, 1.0, 0.0]
  - name: side
    width: 640
    height: 480
    fx: 505
    fy: 505
    cx: 317.0
    cy: 242.5
    distortion: [-0.22, 0.05, -0.0006, 0.0004, 0]
    position: [-0.6, 0.05, 0.0]
    look_at: [0.0, 0.05, 0.0]
    up: [0.0, 1.0, 0.0]
)";

class CalibrationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string rig_path = test::TempPath("webcam_rig.yaml");
    std::ofstream(rig_path) << kWebcamRig;
    BoardViewsOptions o;
    o.out_dir = test::TempPath("board_views");
    std::filesystem::remove_all(o.out_dir);
    o.rig_path = rig_path;
    o.views = 24;
    RenderBoardViews(o);
    views_ = new std::vector<std::array<BoardDetection, 2>>();
    for (int i = 0; i < o.views; ++i) {
      std::array<BoardDetection, 2> v;
      for (int cam = 0; cam < 2; ++cam) {
        const cv::Mat image = cv::imread(fmt::format("{}/cam{}/{:06d}.png", o.out_dir, cam, i));
        v[cam] = DetectBoard(image, o.board);
      }
      views_->push_back(v);
    }
    truth_ = new CameraRig(CameraRig::Load(rig_path));
  }
  static void TearDownTestSuite() {
    delete views_;
    delete truth_;
  }
  static std::vector<std::array<BoardDetection, 2>>* views_;
  static CameraRig* truth_;
};
std::vector<std::array<BoardDetection, 2>>* CalibrationTest::views_ = nullptr;
CameraRig* CalibrationTest::truth_ = nullptr;

TEST_F(CalibrationTest, RecoversTheRigThatRenderedTheViews) {
  const RigCalibration c = CalibrateRig(*views_, {640, 480}, CalibrationOptions{}, "views");
  for (int cam = 0; cam < 2; ++cam) {
    const PinholeCamera &got = c.rig.cameras[cam], &want = truth_->cameras[cam];
    EXPECT_NEAR(got.fx, want.fx, 0.005 * want.fx) << cam;
    EXPECT_NEAR(got.fy, want.fy, 0.005 * want.fy) << cam;
    EXPECT_NEAR(got.cx, want.cx, 2.0) << cam;
    EXPECT_NEAR(got.cy, want.cy, 2.0) << cam;
    EXPECT_NEAR(got.distortion[0], want.distortion[0], 0.03) << cam;
    EXPECT_LT(c.cameras[cam].rms_px, 0.5) << cam;
  }
  // The relative pose is what the rig's origin cannot change.
  const Eigen::Isometry3d got =
      c.rig.cameras[1].camera_from_hand * c.rig.cameras[0].camera_from_hand.inverse();
  const Eigen::Isometry3d want =
      truth_->cameras[1].camera_from_hand * truth_->cameras[0].camera_from_hand.inverse();
  EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * want.linear()).angle() * 180 / M_PI, 0.5);
  EXPECT_LT((got.translation() - want.translation()).norm(), 0.01 * want.translation().norm());
  EXPECT_GE(c.shared_views, 6);
}

TEST_F(CalibrationTest, SaysWhatIsMissing) {
  const auto message = [](const std::vector<std::array<BoardDetection, 2>>& views) {
    try {
      CalibrateRig(views, {640, 480}, CalibrationOptions{}, "views");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::vector<std::array<BoardDetection, 2>> none(10), few, apart;
  EXPECT_NE(message(none).find("camera 0 never shows the whole 9x6 board"), std::string::npos);
  for (const auto& v : *views_) {
    if (few.size() < 4 && v[0].found() && v[1].found()) few.push_back(v);
    // Each camera's views without the other's: nothing shared.
    apart.push_back({v[0], BoardDetection{}});
    apart.push_back({BoardDetection{}, v[1]});
  }
  EXPECT_NE(message(few).find("shows the board in 4 views; 6 are needed"), std::string::npos);
  EXPECT_NE(message(apart).find("together in 0 views"), std::string::npos);
}

}  // namespace
}  // namespace handpose
