// Calibration material with a known answer: views of a chessboard through both
// cameras of a rig, lens distortion included, so that `handmatch calibrate`
// can be tested against the rig that made them (handdb board-views).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "handpose/rig/calibration_board.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

// One grey image of `board` (white squares first, a white margin of a square)
// over a mid-grey wall, as `camera` sees it through its distortion: each
// pixel's 2x2 samples are undistorted to rays and met with the board's plane.
// `camera_from_board`: the board's frame (CalibrationBoard::Corners) to the camera's.
cv::Mat RenderBoard(const PinholeCamera& camera, const Eigen::Isometry3d& camera_from_board,
                    const CalibrationBoard& board);

struct BoardViewsOptions {
  std::string out_dir;   // gets cam0/%06d.png, cam1/%06d.png and rig.yaml (the truth)
  std::string rig_path;  // the rig to render through (its distortion too)
  CalibrationBoard board;
  int views = 20;  // frame pairs: two in three face both cameras, the rest one
  uint64_t seed = 1;
  double noise_sigma = 2;  // grey levels of sensor noise
  void Check() const;      // throws InputError
};

// Writes the views (a folder that exists is refused, so nothing is mixed).
void RenderBoardViews(const BoardViewsOptions& options);

}  // namespace handpose
