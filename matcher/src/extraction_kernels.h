// Pixel loops of the statistical extractor (statistical_extractor.cc) that
// are not about hands: format conversion, a binary median, window sums.
// Internal to the matcher library.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <optional>
#include <vector>

namespace handpose {

// A row of n 8-bit BGR pixels as three float planes, each times its gain.
void ToPlanes(const uint8_t* bgr, int n, const cv::Vec3f& gain, float* b, float* g, float* r);

#if CV_SIMD
// The next v_uint8::nlanes pixels of 8-bit BGR as float vectors, each channel
// times its gain: (*out)[c][j] holds channel c of pixels j * v_float32::nlanes
// on. The arithmetic of ToPlanes.
inline void LoadGained(const uint8_t* bgr, const std::array<cv::v_float32, 3>& gain,
                       std::array<std::array<cv::v_float32, 4>, 3>* out) {
  std::array<cv::v_uint8, 3> v;
  cv::v_load_deinterleave(bgr, v[0], v[1], v[2]);
  for (int c = 0; c < 3; ++c) {
    cv::v_uint16 lo, hi;
    cv::v_expand(v[c], lo, hi);
    std::array<cv::v_uint32, 4> w;
    cv::v_expand(lo, w[0], w[1]);
    cv::v_expand(hi, w[2], w[3]);
    for (int j = 0; j < 4; ++j)
      (*out)[c][j] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(w[j])) * gain[c];
  }
}
#endif

// Over `region` of the frame-sized binary images `weak` and `strong` (0 or
// 255): 255 where `weak`'s 3x3 median is (5 of the 9 set, the frame's edge
// replicated, as cv::medianBlur gives it) or `strong` is set. `weak` must be
// valid one pixel round `region` inside the frame. `out` is region-sized.
void MedianOrSeed(const cv::Mat& weak, const cv::Mat& strong, const cv::Rect& region, cv::Mat* out);

// The pixels of `box` set in the binary image `mask` (0 or 255) with a
// 4-neighbour not set, in raster order, into `out`; past the image's edge
// counts as set. Pixels round `box` are read where the image has them.
void OutlinePixels(const cv::Mat& mask, const cv::Rect& box, std::vector<cv::Point>* out);

// Sums of a, a * a and a * b over the square windows of the pixels of `area`,
// row after row, for float images a and b of the same size. The sums slide
// down the rows (two rows a step, whatever the window). Rows and columns past
// `bounds` (which holds `area`) repeat its edge; a and b are read inside it.
class WindowSums {
 public:
  WindowSums(const cv::Mat& a, const cv::Mat& b, int radius, const cv::Rect& area,
             const cv::Rect& bounds);
  // The next row's sums for area's columns, from area.y on; each array area.width long.
  void NextRow(float* sum_a, float* sum_aa, float* sum_ab);

 private:
  // Row `in` into the column sums and row `out`, if any, out of them; rows
  // are clamped into bounds_.
  void SlideRows(int in, std::optional<int> out);

  const cv::Mat &a_, &b_;
  int radius_;
  cv::Rect area_, bounds_;
  int y_;  // the row NextRow gives next
  // Per column from area_.x - radius_ to area_.br().x + radius_: the sums over
  // the window's rows of a, aa and ab.
  std::array<std::vector<float>, 3> columns_;
};

}  // namespace handpose
