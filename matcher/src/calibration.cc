#include "handpose/matcher/calibration.h"

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <algorithm>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// A transform from OpenCV's 3x3 rotation matrix and translation.
Eigen::Isometry3d IsometryOf(const cv::Mat& rotation, const cv::Mat& translation) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose.linear()(i, j) = rotation.at<double>(i, j);
    pose.translation()(i) = translation.at<double>(i);
  }
  return pose;
}

// The board's pose in a camera (camera from board), from its corners.
Eigen::Isometry3d BoardPose(const std::vector<cv::Point3f>& board,
                            const std::vector<cv::Point2f>& corners, const cv::Mat& k,
                            const cv::Mat& d) {
  cv::Mat rvec, tvec, r;
  cv::solvePnP(board, corners, k, d, rvec, tvec);
  cv::Rodrigues(rvec, r);
  return IsometryOf(r, tvec);
}

// The largest set of relative poses within 2 degrees and 2% of the baseline
// of one of them (in the order given): the consensus of the shared views.
std::vector<size_t> AgreeingViews(const std::vector<Eigen::Isometry3d>& relative) {
  std::vector<size_t> best;
  for (const Eigen::Isometry3d& candidate : relative) {
    std::vector<size_t> agree;
    const double baseline = candidate.translation().norm();
    for (size_t j = 0; j < relative.size(); ++j) {
      const double angle =
          Eigen::AngleAxisd(candidate.linear().transpose() * relative[j].linear()).angle();
      const double shift = (relative[j].translation() - candidate.translation()).norm();
      if (angle < 2 * M_PI / 180 && shift < 0.02 * baseline) agree.push_back(j);
    }
    if (agree.size() > best.size()) best = std::move(agree);
  }
  return best;
}

void SetIntrinsics(const cv::Mat& k, const cv::Mat& d, PinholeCamera* c) {
  c->fx = k.at<double>(0, 0);
  c->fy = k.at<double>(1, 1);
  c->cx = k.at<double>(0, 2);
  c->cy = k.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) c->distortion[i] = d.at<double>(i);
}

}  // namespace

BoardDetection DetectBoard(const cv::Mat& image, const CalibrationBoard& board) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  BoardDetection d;
  const cv::Size pattern(board.cols, board.rows);
  if (!cv::findChessboardCorners(grey, pattern, d.corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    d.corners.clear();
    return d;
  }
  cv::cornerSubPix(grey, d.corners, {5, 5}, {-1, -1},
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 0.01));
  // OpenCV may start from either end of the board (it is the same pattern
  // turned by 180 degrees); the first corner is the one whose outer diagonal
  // square is dark (docs/rig.md), so that both cameras number alike.
  const auto outer = [&](size_t corner, size_t inner) {
    const cv::Point2f p = d.corners[corner] + 0.5f * (d.corners[corner] - d.corners[inner]);
    const cv::Point q(std::clamp(cvRound(p.x), 0, grey.cols - 1),
                      std::clamp(cvRound(p.y), 0, grey.rows - 1));
    return static_cast<int>(grey.at<uint8_t>(q));
  };
  const size_t last = d.corners.size() - 1, step = static_cast<size_t>(board.cols) + 1;
  if (outer(0, step) > outer(last, last - step)) std::reverse(d.corners.begin(), d.corners.end());
  return d;
}

void Coverage::Add(const BoardDetection& d, cv::Size size) {
  for (const cv::Point2f& p : d.corners) {
    const int col = std::clamp(static_cast<int>(3 * p.x / size.width), 0, 2);
    const int row = std::clamp(static_cast<int>(3 * p.y / size.height), 0, 2);
    ++corners[row * 3 + col];
  }
}

std::string Coverage::Missing() const {
  static const char* kNames[9] = {"top left", "top",         "top right", "left",        "middle",
                                  "right",    "bottom left", "bottom",    "bottom right"};
  std::string out;
  for (int i = 0; i < 9; ++i) {
    if (corners[i] > 0) continue;
    out += out.empty() ? "" : ", ";
    out += kNames[i];
  }
  return out;
}

void CalibrationOptions::Check() const {
  board.Check();
  if (min_views < 3) throw InputError("--min-views", "must be at least 3");
}

RigCalibration CalibrateRig(const std::vector<std::array<BoardDetection, 2>>& views,
                            cv::Size image_size, const CalibrationOptions& options,
                            const std::string& source) {
  options.Check();
  const std::vector<cv::Point3f> board = options.board.Corners();
  RigCalibration out;
  std::array<cv::Mat, 2> k, d;
  for (int cam = 0; cam < 2; ++cam) {
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> image;
    for (const auto& v : views) {
      if (!v[cam].found()) continue;
      object.push_back(board);
      image.push_back(v[cam].corners);
    }
    if (image.empty()) {
      throw InputError(source,
                       fmt::format("camera {} never shows the whole {}x{} board ({} "
                                   "frames)",
                                   cam, options.board.cols, options.board.rows, views.size()));
    }
    if (static_cast<int>(image.size()) < options.min_views) {
      throw InputError(source, fmt::format("camera {} shows the board in {} views; {} are needed",
                                           cam, image.size(), options.min_views));
    }
    std::vector<cv::Mat> rvecs, tvecs;
    // k3 stays 0: webcam lenses need k1, k2 and the tangential terms, and a
    // free k3 over a few views fits noise at the image corners.
    out.cameras[cam].rms_px = cv::calibrateCamera(object, image, image_size, k[cam], d[cam], rvecs,
                                                  tvecs, cv::CALIB_FIX_K3);
    out.cameras[cam].views = static_cast<int>(image.size());
    PinholeCamera& c = out.rig.cameras[cam];
    c.name = fmt::format("camera{}", cam);
    c.width = image_size.width;
    c.height = image_size.height;
    SetIntrinsics(k[cam], d[cam], &c);
  }
  // The views both cameras see, each camera's pose of the board in them, and
  // the relative pose each view gives; a view that disagrees with most (a
  // board numbered from the other end in one camera, frames not taken at once)
  // is left out of the joint fit.
  std::vector<size_t> shared;
  std::vector<Eigen::Isometry3d> in_camera0, relative;  // per shared view
  for (size_t i = 0; i < views.size(); ++i) {
    if (!views[i][0].found() || !views[i][1].found()) continue;
    shared.push_back(i);
    in_camera0.push_back(BoardPose(board, views[i][0].corners, k[0], d[0]));
    relative.push_back(BoardPose(board, views[i][1].corners, k[1], d[1]) *
                       in_camera0.back().inverse());
  }
  const std::vector<size_t> agreeing = AgreeingViews(relative);
  std::vector<std::vector<cv::Point3f>> object;
  std::array<std::vector<std::vector<cv::Point2f>>, 2> image;
  for (const size_t a : agreeing) {
    const size_t i = shared[a];
    if (out.origin_view < 0) out.origin_view = static_cast<int>(i);
    object.push_back(board);
    for (int cam = 0; cam < 2; ++cam) image[cam].push_back(views[i][cam].corners);
  }
  out.shared_views = static_cast<int>(object.size());
  out.rejected_views = static_cast<int>(shared.size() - agreeing.size());
  if (out.shared_views < options.min_views) {
    throw InputError(source, fmt::format("the two cameras see the board together in {} views "
                                         "that agree on their relative pose ({} do not); {} are "
                                         "needed",
                                         out.shared_views, out.rejected_views, options.min_views));
  }
  cv::Mat r, t, e, f;
  out.stereo_rms_px = cv::stereoCalibrate(object, image[0], image[1], k[0], d[0], k[1], d[1],
                                          image_size, r, t, e, f, cv::CALIB_FIX_INTRINSIC);
  // The rig's origin: the board in the first view both cameras see, placed by camera 0.
  const Eigen::Isometry3d origin = in_camera0[agreeing.front()];
  out.rig.cameras[0].camera_from_hand = origin;
  out.rig.cameras[1].camera_from_hand = IsometryOf(r, t) * origin;
  return out;
}

}  // namespace handpose
