#include "handpose/rig/calibration_board.h"

#include <fmt/format.h>

#include "handpose/core/error.h"
#include "handpose/core/image_io.h"

namespace handpose {

void CalibrationBoard::Check() const {
  if (cols < 3 || rows < 3 || cols > 50 || rows > 50 || cols == rows) {
    // Equal counts make the board symmetric: its first corner is ambiguous.
    throw InputError("--board", "needs 3 to 50 inner corners each way, not as many cols as rows");
  }
  if (!(square_m > 0.001 && square_m < 1)) {
    throw InputError("--square", "the square must be between 1 and 1000 mm");
  }
}

CalibrationBoard CalibrationBoard::Parse(const std::string& text, double square_m,
                                         const std::string& source) {
  const std::optional<cv::Size> corners = ParseWxH(text);
  if (!corners) {
    throw InputError(source, fmt::format("'{}' is not COLSxROWS (inner corners, e.g. 9x6)", text));
  }
  CalibrationBoard b;
  b.cols = corners->width;
  b.rows = corners->height;
  b.square_m = square_m;
  b.Check();
  return b;
}

std::vector<cv::Point3f> CalibrationBoard::Corners() const {
  std::vector<cv::Point3f> corners;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      corners.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.f);
    }
  }
  return corners;
}

}  // namespace handpose
