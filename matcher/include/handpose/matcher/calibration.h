// Calibrating a two-camera rig from views of a chessboard (Zhang's method,
// through OpenCV, as the paper does): corners with sub-pixel refinement, each
// camera's intrinsics and distortion, the two cameras' relative pose from the
// views both see, and the rig's origin at the board's first corner in the
// first view both see. `handmatch calibrate` runs it; docs/rig.md says how.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handpose/rig/calibration_board.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

// The board's inner corners in one camera's frame (empty: not found).
struct BoardDetection {
  std::vector<cv::Point2f> corners;  // CalibrationBoard::Corners() order
  bool found() const { return !corners.empty(); }
};

// Finds the whole board in a BGR or grey image, corners refined to sub-pixel.
BoardDetection DetectBoard(const cv::Mat& image, const CalibrationBoard& board);

// Which ninths of the image (3 x 3) the corners found so far have covered:
// the views should reach every one for the distortion to be measured.
struct Coverage {
  std::array<int, 9> corners{};  // per ninth, row-major from the top left
  void Add(const BoardDetection& d, cv::Size image_size);
  std::string Missing() const;  // "top left, bottom right" or "" when all are covered
};

struct CalibrationOptions {
  CalibrationBoard board;
  int min_views = 6;   // views of the board per camera, and seen by both
  void Check() const;  // throws InputError
};

struct CameraFit {
  int views = 0;      // views of the board used
  double rms_px = 0;  // reprojection error over them
};

struct RigCalibration {
  CameraRig rig;  // in the board's frame of the first view both cameras see
  std::array<CameraFit, 2> cameras;
  int shared_views = 0;      // views both cameras see that agree on their relative pose
  int rejected_views = 0;    // views both see that do not (left out of the joint fit)
  double stereo_rms_px = 0;  // reprojection error of the joint fit
  int origin_view = -1;      // the view whose board gives the rig's origin
};

// From the detections of every frame pair (index = frame). Throws InputError
// naming `source` when a camera never found the board, has too few views, or
// the two share too few.
RigCalibration CalibrateRig(const std::vector<std::array<BoardDetection, 2>>& views,
                            cv::Size image_size, const CalibrationOptions& options,
                            const std::string& source);

}  // namespace handpose
