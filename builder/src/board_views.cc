#include "handpose/builder/board_views.h"

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>

#include "counter_random.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "handpose/core/text_file.h"

namespace handpose {
namespace {

constexpr int kSamples = 2;  // per pixel, each way

// The board's grey at (x, y) of its frame, or -1 off the board.
int BoardGrey(const CalibrationBoard& board, double x, double y) {
  const double s = board.square_m;
  // Squares run from one square before the first corner to one after the last;
  // the white margin is one more square round them.
  if (x < -2 * s || y < -2 * s || x > (board.cols + 1) * s || y > (board.rows + 1) * s) return -1;
  if (x < -s || y < -s || x > board.cols * s || y > board.rows * s) return 235;
  const int i = static_cast<int>(std::floor(x / s)), j = static_cast<int>(std::floor(y / s));
  return ((i + j) & 1) == 0 ? 25 : 235;
}

// A pose of the board within `spread` metres of `centre` (rig frame) each way,
// facing `towards` (a unit direction), turned by up to `tilt_deg` about two
// axes and spun about its normal.
Eigen::Isometry3d BoardPose(const Eigen::Vector3d& centre, const Eigen::Vector3d& towards,
                            double tilt_deg, double spread, const CalibrationBoard& board,
                            CounterRandom* r) {
  const double rad = M_PI / 180;
  const Eigen::Vector3d z = -towards;  // the board's z points into it, away from the cameras
  Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z);
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rig_from_board;
  rig_from_board << x, y, z;
  rig_from_board = Eigen::AngleAxisd(r->Uniform(-tilt_deg, tilt_deg) * rad, x).toRotationMatrix() *
                   Eigen::AngleAxisd(r->Uniform(-tilt_deg, tilt_deg) * rad, y).toRotationMatrix() *
                   rig_from_board *
                   Eigen::AngleAxisd(r->Uniform(-20, 20) * rad, Eigen::Vector3d::UnitZ());
  // Spread over the field of view, so that the corners reach the image's
  // edges, where the distortion is strongest.
  const Eigen::Vector3d offset(r->Uniform(-spread, spread), r->Uniform(-spread, spread),
                               r->Uniform(-spread, spread));
  const Eigen::Vector3d middle(board.cols * board.square_m / 2, board.rows * board.square_m / 2, 0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rig_from_board;
  pose.translation() = centre + offset - rig_from_board * middle;
  return pose;  // rig (hand) frame from board frame
}

}  // namespace

cv::Mat RenderBoard(const PinholeCamera& camera, const Eigen::Isometry3d& camera_from_board,
                    const CalibrationBoard& board) {
  const int w = camera.width, h = camera.height;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<size_t>(w) * h * kSamples * kSamples);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      for (int k = 0; k < kSamples * kSamples; ++k) {
        pixels.emplace_back(u - 0.25f + 0.5f * (k % kSamples), v - 0.25f + 0.5f * (k / kSamples));
      }
    }
  }
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  std::vector<cv::Point2f> rays;
  cv::undistortPoints(pixels, rays, K, camera.distortion, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-9));
  const Eigen::Matrix3d r = camera_from_board.linear();
  const Eigen::Vector3d t = camera_from_board.translation(), n = r.col(2);
  cv::Mat image(h, w, CV_8UC1);
  for (int v = 0, i = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      int sum = 0;
      for (int k = 0; k < kSamples * kSamples; ++k, ++i) {
        const Eigen::Vector3d d(rays[i].x, rays[i].y, 1);
        const double along = n.dot(d);
        int grey = -1;
        if (std::abs(along) > 1e-9) {
          const double s = n.dot(t) / along;  // the ray meets the plane at s d
          if (s > 0) {
            const Eigen::Vector3d p = r.transpose() * (s * d - t);
            grey = BoardGrey(board, p.x(), p.y());
          }
        }
        sum += grey < 0 ? 120 + (u + v) / 16 : grey;  // the wall: a soft gradient
      }
      image.at<uint8_t>(v, u) = static_cast<uint8_t>(sum / (kSamples * kSamples));
    }
  }
  return image;
}

void BoardViewsOptions::Check() const {
  board.Check();
  if (out_dir.empty()) throw InputError("--out", "is required");
  if (views < 1 || views > 1000) throw InputError("--views", "must be 1 to 1000");
  if (!(noise_sigma >= 0 && noise_sigma <= 50)) throw InputError("--noise", "must be 0 to 50");
}

void RenderBoardViews(const BoardViewsOptions& o) {
  o.Check();
  const CameraRig rig = CameraRig::Load(o.rig_path);
  if (std::filesystem::exists(o.out_dir)) {
    throw InputError(o.out_dir, "exists already; board views go to a new folder");
  }
  const std::string tmp = o.out_dir + ".partial";
  std::filesystem::remove_all(tmp);
  for (int cam = 0; cam < 2; ++cam)
    std::filesystem::create_directories(fmt::format("{}/cam{}", tmp, cam));
  // Where the cameras look: the point nearest both optical axes (the hand).
  std::array<Eigen::Vector3d, 2> position, axis;
  for (int cam = 0; cam < 2; ++cam) {
    const Eigen::Isometry3d hand_from_camera = rig.cameras[cam].camera_from_hand.inverse();
    position[cam] = hand_from_camera.translation();
    axis[cam] = hand_from_camera.linear().col(2);
  }
  const Eigen::Vector3d w0 = position[0] - position[1];
  const double b = axis[0].dot(axis[1]), d = axis[0].dot(w0), e = axis[1].dot(w0);
  const double den = std::max(1e-9, 1 - b * b);
  const Eigen::Vector3d centre =
      0.5 * (position[0] + axis[0] * (b * e - d) / den + position[1] + axis[1] * (e - b * d) / den);
  // About a third of the field's half-width at the board, so that the board
  // reaches the image's edges and mostly stays in view.
  double half_width = 1e9;  // at unit distance
  for (const PinholeCamera& c : rig.cameras)
    half_width = std::min(half_width, c.width / (2 * c.fx));
  const double spread =
      0.35 * half_width * std::min((position[0] - centre).norm(), (position[1] - centre).norm());
  for (int i = 0; i < o.views; ++i) {
    CounterRandom r(o.seed, static_cast<uint64_t>(i));
    // Two views in three face both cameras (the stereo pose), the rest one of
    // them (more of that camera's field for its intrinsics).
    const int facing = i % 3 == 2 ? (i / 3) % 2 : -1;
    Eigen::Vector3d towards = position[std::max(facing, 0)] - centre;
    if (facing < 0) towards = towards.normalized() + (position[1] - centre).normalized();
    towards.normalize();
    const Eigen::Isometry3d rig_from_board =
        BoardPose(centre, towards, facing < 0 ? 15 : 30, spread, o.board, &r);
    for (int cam = 0; cam < 2; ++cam) {
      cv::Mat image = RenderBoard(rig.cameras[cam],
                                  rig.cameras[cam].camera_from_hand * rig_from_board, o.board);
      cv::Mat noise(image.size(), CV_16SC1);
      cv::RNG noise_random(o.seed * 1000003u + static_cast<uint64_t>(i * 2 + cam));
      noise_random.fill(noise, cv::RNG::NORMAL, 0, o.noise_sigma);
      cv::Mat noisy;
      cv::add(image, noise, noisy, cv::noArray(), CV_8U);
      WriteImage(fmt::format("{}/cam{}/{:06d}.png", tmp, cam, i), noisy);
    }
  }
  WriteTextFile(tmp + "/rig.yaml",
                "# The rig these board views were rendered through (the truth).\n" + rig.ToYaml());
  std::filesystem::rename(tmp, o.out_dir);
  LogInfo("wrote {} board view pairs to {}", o.views, o.out_dir);
}

}  // namespace handpose
