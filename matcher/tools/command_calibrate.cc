// handmatch calibrate --cam0 SRC --cam1 SRC --board COLSxROWS --square MM --out RIG.yaml
//                     [--corners CORNERS.png] [--min-views N]
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/log.h"
#include "handpose/core/text_file.h"
#include "handpose/matcher/calibration.h"
#include "handpose/matcher/frame_source.h"

namespace handpose::cli {
namespace {

struct CalibrateArgs {
  std::string cam0, cam1, out, corners;
  std::string board = "9x6";
  double square_mm = 25;
  int min_views = 6;
  long long max_frames = -1;
};

constexpr int kProgressEvery = 25;  // frame pairs between progress lines

// The first view both cameras see, corners drawn, beside each camera's
// coverage: every corner found, as a dot where it was.
void WriteCornersPicture(const std::string& path, const std::array<cv::Mat, 2>& origin_frames,
                         const std::vector<std::array<BoardDetection, 2>>& views,
                         const RigCalibration& c, const CalibrationBoard& board) {
  std::array<cv::Mat, 2> columns;
  for (int cam = 0; cam < 2; ++cam) {
    cv::Mat view = origin_frames[cam].clone();
    cv::drawChessboardCorners(view, {board.cols, board.rows}, views[c.origin_view][cam].corners,
                              true);
    cv::Mat cover(view.size(), CV_8UC3, cv::Scalar(40, 40, 40));
    for (const auto& v : views) {
      for (const cv::Point2f& p : v[cam].corners) cv::circle(cover, p, 1, {80, 220, 80}, -1);
    }
    cv::putText(cover,
                fmt::format("camera {}: {} views, rms {:.2f} px", cam, c.cameras[cam].views,
                            c.cameras[cam].rms_px),
                {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {255, 255, 255});
    cv::vconcat(view, cover, columns[cam]);
  }
  cv::Mat sheet;
  cv::hconcat(columns[0], columns[1], sheet);
  WriteImage(path, sheet);
}

void WriteRig(const std::string& path, const RigCalibration& c, const CalibrateArgs& a) {
  const std::string text =
      fmt::format(
          "# handmatch calibrate: board {} of {} mm; {} and {} views, {} shared;\n"
          "# reprojection rms {:.3f} and {:.3f} px, stereo {:.3f} px. The origin is the\n"
          "# board's first corner in view {} (docs/rig.md).\n",
          a.board, a.square_mm, c.cameras[0].views, c.cameras[1].views, c.shared_views,
          c.cameras[0].rms_px, c.cameras[1].rms_px, c.stereo_rms_px, c.origin_view) +
      c.rig.ToYaml();
  WriteTextFile(path, text);  // a rig half-written by a full disk must not stay
}

int Calibrate(const CalibrateArgs& a) {
  CalibrationOptions o;
  o.board = CalibrationBoard::Parse(a.board, a.square_mm / 1000, "--board");
  o.min_views = a.min_views;
  o.Check();
  FrameSource s0(a.cam0), s1(a.cam1);
  if (s0.size() != s1.size()) {
    throw InputError(
        a.cam1, fmt::format("is {}x{}, camera 0 {}x{}: calibrate both at one size", s1.size().width,
                            s1.size().height, s0.size().width, s0.size().height));
  }
  std::vector<std::array<BoardDetection, 2>> views;
  std::array<Coverage, 2> coverage;
  std::array<cv::Mat, 2> frames, origin_frames;
  std::array<int, 3> found{};  // camera 0, camera 1, both
  while ((a.max_frames < 0 || static_cast<long long>(views.size()) < a.max_frames) &&
         s0.Read(&frames[0]) && s1.Read(&frames[1])) {
    std::array<BoardDetection, 2> v;
    for (int cam = 0; cam < 2; ++cam) {
      if (frames[cam].empty()) continue;  // a frame that could not be decoded
      v[cam] = DetectBoard(frames[cam], o.board);
      coverage[cam].Add(v[cam], frames[cam].size());
      found[cam] += v[cam].found();
    }
    if (v[0].found() && v[1].found() && found[2]++ == 0) {
      origin_frames = {frames[0].clone(), frames[1].clone()};
    }
    views.push_back(std::move(v));
    if (views.size() % kProgressEvery == 0) {
      LogInfo(
          "{} frame pairs: the board in {} (camera 0), {} (camera 1), {} (both); not yet "
          "covered: camera 0 [{}], camera 1 [{}]",
          views.size(), found[0], found[1], found[2], coverage[0].Missing(), coverage[1].Missing());
    }
  }
  const RigCalibration c = CalibrateRig(views, s0.size(), o, a.cam0 + " and " + a.cam1);
  for (int cam = 0; cam < 2; ++cam) {
    const PinholeCamera& k = c.rig.cameras[cam];
    LogInfo(
        "camera {}: fx {:.2f} fy {:.2f} cx {:.2f} cy {:.2f}, distortion [{:.4f} {:.4f} "
        "{:.5f} {:.5f} {:.4f}], {} views, rms {:.3f} px{}",
        cam, k.fx, k.fy, k.cx, k.cy, k.distortion[0], k.distortion[1], k.distortion[2],
        k.distortion[3], k.distortion[4], c.cameras[cam].views, c.cameras[cam].rms_px,
        coverage[cam].Missing().empty()
            ? ""
            : fmt::format("; no corners at the image's {}: the distortion there is guessed",
                          coverage[cam].Missing()));
  }
  const Eigen::Isometry3d rel =
      c.rig.cameras[1].camera_from_hand * c.rig.cameras[0].camera_from_hand.inverse();
  LogInfo(
      "stereo: {} shared views ({} left out: they disagree with the others), rms {:.3f} px; "
      "baseline {:.4f} m, {:.2f} degrees between the optical axes",
      c.shared_views, c.rejected_views, c.stereo_rms_px, rel.translation().norm(),
      std::acos(std::clamp(rel.linear()(2, 2), -1.0, 1.0)) * 180 / M_PI);
  WriteRig(a.out, c, a);
  const std::string corners =
      a.corners.empty() ? std::filesystem::path(a.out).replace_extension(".corners.png").string()
                        : a.corners;
  WriteCornersPicture(corners, origin_frames, views, c, o.board);
  LogInfo("wrote {} and {}", a.out, corners);
  return kExitOk;
}

}  // namespace

Action AddCalibrateCommand(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "calibrate the two cameras from views of a chessboard (Zhang's method) into a rig file");
  cmd->add_option("--cam0", a->cam0, "camera 0: video, image sequence (dir/%06d.png) or device")
      ->required();
  cmd->add_option("--cam1", a->cam1, "camera 1, the same")->required();
  cmd->add_option("--board", a->board, "inner corners COLSxROWS (10 x 7 squares: 9x6)")
      ->capture_default_str();
  cmd->add_option("--square", a->square_mm, "the side of a square, mm")->capture_default_str();
  cmd->add_option("--out", a->out, "the rig file to write (YAML, docs/rig.md)")->required();
  cmd->add_option("--corners", a->corners, "picture of the corners (default: OUT.corners.png)");
  cmd->add_option("--min-views", a->min_views, "views needed per camera and shared")
      ->capture_default_str();
  cmd->add_option("--max-frames", a->max_frames, "stop after this many frame pairs (live)");
  return [a]() { return Calibrate(*a); };
}

}  // namespace handpose::cli
