#include "handpose/matcher/calibration.h"

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "handpose/builder/board_views.h"
#include "handpose/core/error.h"
#include "handpose/matcher/stereo_source.h"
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
    // A board big enough to reach the image's edges, where the distortion is.
    o.board = Board();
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
    rig_path_ = new std::string(rig_path);
    views_dir_ = new std::string(o.out_dir);
  }
  static void TearDownTestSuite() {
    delete views_;
    delete truth_;
    delete rig_path_;
    delete views_dir_;
  }
  static CalibrationBoard Board() { return {11, 8, 0.035}; }
  static CalibrationOptions Options() {
    CalibrationOptions o;
    o.board = Board();
    return o;
  }
  static std::vector<std::array<BoardDetection, 2>>* views_;
  static CameraRig* truth_;
  static std::string *rig_path_, *views_dir_;
};
std::string* CalibrationTest::rig_path_ = nullptr;
std::string* CalibrationTest::views_dir_ = nullptr;
std::vector<std::array<BoardDetection, 2>>* CalibrationTest::views_ = nullptr;
CameraRig* CalibrationTest::truth_ = nullptr;

TEST_F(CalibrationTest, RecoversTheRigThatRenderedTheViews) {
  const RigCalibration c = CalibrateRig(*views_, {640, 480}, Options(), "views");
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
      CalibrateRig(views, {640, 480}, Options(), "views");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::vector<std::array<BoardDetection, 2>> none(10), few, apart;
  EXPECT_NE(message(none).find("camera 0 never shows the whole 11x8 board"), std::string::npos);
  for (const auto& v : *views_) {
    if (few.size() < 4 && v[0].found() && v[1].found()) few.push_back(v);
    // Each camera's views without the other's: nothing shared.
    apart.push_back({v[0], BoardDetection{}});
    apart.push_back({BoardDetection{}, v[1]});
  }
  EXPECT_NE(message(few).find("shows the board in 4 views; 6 are needed"), std::string::npos);
  EXPECT_NE(message(apart).find("together in 0 views"), std::string::npos);
}

// How far the corners are from a pinhole's picture of a plane: the rms pixel
// residual of the best homography from the board to them. A lens's distortion
// bends the picture; undistorted, what is left is the corners' own noise.
double OffPlane(const BoardDetection& d, const CalibrationBoard& board) {
  std::vector<cv::Point2f> plane;
  for (const cv::Point3f& p : board.Corners()) plane.emplace_back(p.x, p.y);
  const cv::Mat h = cv::findHomography(plane, d.corners, 0);
  std::vector<cv::Point2f> mapped;
  cv::perspectiveTransform(plane, mapped, h);
  double sum = 0;
  for (size_t i = 0; i < mapped.size(); ++i) sum += std::pow(cv::norm(mapped[i] - d.corners[i]), 2);
  return std::sqrt(sum / mapped.size());
}

TEST_F(CalibrationTest, UndistortedFramesAreAPinholesPictures) {
  CameraSourceOptions o;
  o.background_frames = 1;
  const std::string cam0 = *views_dir_ + "/cam0/%06d.png", cam1 = *views_dir_ + "/cam1/%06d.png";
  CameraStereoSource raw(cam0, cam1, o);
  o.cameras_rig = *rig_path_;
  CameraStereoSource straight(cam0, cam1, o);
  const CalibrationBoard board = Board();
  double raw_off = 0, straight_off = 0;
  int compared = 0;
  for (StereoFrame a, b; raw.Next(&a) && straight.Next(&b);) {
    for (int cam = 0; cam < 2; ++cam) {
      const BoardDetection da = DetectBoard(a.images[cam], board),
                           db = DetectBoard(b.images[cam], board);
      if (!da.found() || !db.found()) continue;
      raw_off += OffPlane(da, board);
      straight_off += OffPlane(db, board);
      ++compared;
    }
  }
  ASSERT_GE(compared, 10);
  raw_off /= compared, straight_off /= compared;
  std::printf("corners off a plane's picture: %.3f px, undistorted %.3f\n", raw_off, straight_off);
  EXPECT_GT(raw_off, 0.5);
  EXPECT_LT(straight_off, 0.25 * raw_off);
}

}  // namespace
}  // namespace handpose
