// The chessboard a rig is calibrated with (Zhang's method, as the paper does):
// what the builder renders views of and `handmatch calibrate` detects.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handpose {

struct CalibrationBoard {
  // Inner corners, as OpenCV counts them: a board of 10 x 7 squares is 9 x 6.
  int cols = 9;
  int rows = 6;
  double square_m = 0.025;  // the side of a square, metres
  void Check() const;       // throws InputError
  // "COLSxROWS", e.g. "9x6"; throws InputError naming `source`.
  static CalibrationBoard Parse(const std::string& text, double square_m,
                                const std::string& source);
  // The inner corners in the board's frame (metres; z = 0), in the order
  // cv::findChessboardCorners returns them: row by row from the first corner,
  // x along a row, y down the columns. The board's frame has its origin at the
  // first corner and z into the board.
  std::vector<cv::Point3f> Corners() const;
};

}  // namespace handpose
