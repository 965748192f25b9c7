#include "handpose/features/outer_border.h"

#include <cstddef>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Direction s (0: right, then counter-clockwise on the screen in steps of 45
// degrees: 2 is up, 4 left, 6 down), as OpenCV numbers its chain codes.
const cv::Point kStep[8] = {{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}};

bool EdgesUnset(const cv::Mat& mask) {
  const int last_row = mask.rows - 1, last_col = mask.cols - 1;
  for (int x = 0; x < mask.cols; ++x) {
    if (mask.at<uint8_t>(0, x) != 0 || mask.at<uint8_t>(last_row, x) != 0) return false;
  }
  for (int y = 0; y < mask.rows; ++y) {
    if (mask.at<uint8_t>(y, 0) != 0 || mask.at<uint8_t>(y, last_col) != 0) return false;
  }
  return true;
}

}  // namespace

void TraceOuterBorder(const cv::Mat& mask, cv::Point offset, std::vector<cv::Point>* border) {
  HANDPOSE_CHECK(mask.type() == CV_8UC1 && EdgesUnset(mask));
  border->clear();
  // The first set pixel in raster order: nothing of the piece above it or to
  // its left, so it is on the outer border.
  cv::Point start(-1, -1);
  for (int y = 0; y < mask.rows && start.y < 0; ++y) {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (row[x] != 0) {
        start = {x, y};
        break;
      }
    }
  }
  if (start.y < 0) return;
  const ptrdiff_t step = mask.step;
  ptrdiff_t delta[16];  // the address step of direction s % 8
  for (int s = 0; s < 16; ++s) delta[s] = kStep[s % 8].x + kStep[s % 8].y * step;
  const uint8_t* const first = mask.ptr<uint8_t>(start.y) + start.x;
  // The first neighbour clockwise from the left (the tracer arrives from the
  // background on the left); none: a piece of one pixel.
  int s = 4;
  const uint8_t* second = nullptr;
  do {
    s = (s - 1) & 7;
    second = first + delta[s];
  } while (*second == 0 && s != 4);
  cv::Point p = start + offset;
  if (s == 4) {
    border->push_back(p);
    return;
  }
  // From each border pixel, the next is the first set neighbour counter-
  // clockwise after the direction back to the previous one.
  const uint8_t* here = first;
  for (;;) {
    const uint8_t* next = nullptr;
    do {
      next = here + delta[++s];
    } while (*next == 0);
    s &= 7;
    border->push_back(p);
    p += kStep[s];
    if (next == first && here == second) break;
    here = next;
    s = (s + 4) & 7;
  }
}

}  // namespace handpose
