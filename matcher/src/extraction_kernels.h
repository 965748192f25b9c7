// Pixel loops of the statistical extractor (statistical_extractor.cc): the
// colour and texture tests, the background's update, a binary median, holes,
// the outline, window sums of the frame's brightness, a window's maximum, the
// hand's core and its window sums. Internal to the matcher library.
//
// Written as plain loops that GCC vectorises, each compiled for AVX-512, AVX2
// and the baseline (handpose/core/vector_clones.h): every machine gives the
// same bits.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <vector>

#include "handpose/features/run_pieces.h"

namespace handpose {

// The statistical extractor's per-pixel test against its background model
// (statistical_extractor.cc says what it means). The constants of a run:
struct ColourTest {
  float shadow = 0;    // alpha below this: darker than a shadow
  float brighter = 0;  // alpha above this: brighter than the background can get
  float strong2 = 0;   // colour distortion^2 over noise^2 above this: strong
  float weak2 = 0;     // ... above this: weak
  float dark3 = 0;     // a background whose channels sum to less: a plain difference
};

// The k-th smallest of `values` (k < its size), the value std::nth_element
// puts at k; `values` is reordered and `spare` used. Its partitions do not
// branch on the data: over a noisy frame the gain's ratios are random, and
// std::nth_element's branches, mispredicted about every other element, cost
// several times what they do over a clean one.
float KthSmallest(std::vector<float>* values, size_t k, std::vector<float>* spare);

// One row of n pixels: `bgr` the frame's bytes, `gain` per channel; the
// background's mean channels mb, mg, mr, noise variance and brightness margin
// per pixel. Out: strong and weak (0 or 255), the squared colour distance to
// the mean and the brightness, per pixel.
void ClassifyRow(int n, const uint8_t* bgr, const cv::Vec3f& gain, const float* mb, const float* mg,
                 const float* mr, const float* noise2, const float* bright_margin,
                 const ColourTest& test, uint8_t* strong, uint8_t* weak, float* distance,
                 float* brightness);

// n pixels of the background's mean (channels mb, mg, mr) moved towards the
// frame's (`bgr`, times `gain`) by `rate`.
void BlendTowards(int n, const uint8_t* bgr, const cv::Vec3f& gain, float rate, float* mb,
                  float* mg, float* mr);

// Over `region` of the frame-sized binary images `weak` and `strong` (0 or
// 255): 255 where `weak`'s 3x3 median is (5 of the 9 set, the frame's edge
// replicated, as cv::medianBlur gives it) or `strong` is set. `weak` must be
// valid one pixel round `region` inside the frame. `out` is region-sized.
void MedianOrSeed(const cv::Mat& weak, const cv::Mat& strong, const cv::Rect& region, cv::Mat* out);

// The background that the set pixels of `runs` (in raster order, inside
// `area`, their bounding box) enclose: the 4-connected pieces of the area's
// unset pixels that reach none of its edges, what cv::findContours with
// RETR_CCOMP gives as holes of the area's image (it takes the set pixels
// 8-connected, and past the image's edge as unset). Into `holes` (cleared),
// numbered in the order their first runs come: their runs, hole by hole and
// each hole's in raster order, `piece` the hole's number; their bounding
// boxes. A hand's mask has none in most frames, and this costs a small part
// of findContours's pass.
struct Holes {
  std::vector<PixelRun> runs;
  std::vector<size_t> first;  // hole i's runs are runs[first[i]] to runs[first[i + 1]]
  std::vector<cv::Rect> boxes;
  size_t count() const { return boxes.size(); }
  std::span<const PixelRun> Runs(size_t i) const {
    return {runs.data() + first[i], runs.data() + first[i + 1]};
  }
};
void FindHoles(const std::vector<PixelRun>& runs, const cv::Rect& area, Holes* holes);

// Whether p is on the outline of the binary image `mask`: set, with a
// 4-neighbour not set; past the image's edge counts as set: a neighbour past
// the edge is clamped to p itself.
inline bool OnOutline(const cv::Mat& mask, cv::Point p) {
  const int left = std::max(p.x - 1, 0), right = std::min(p.x + 1, mask.cols - 1);
  const int up = std::max(p.y - 1, 0), down = std::min(p.y + 1, mask.rows - 1);
  const uint8_t* row = mask.ptr<uint8_t>(p.y);
  const bool unset_neighbour = (row[left] == 0) | (row[right] == 0) |
                               (mask.at<uint8_t>(up, p.x) == 0) |
                               (mask.at<uint8_t>(down, p.x) == 0);
  return (row[p.x] != 0) & unset_neighbour;
}

// The outline pixels (OnOutline) of `box` of `mask` (0 or 255), in raster
// order, into `out`. Pixels round `box` are read where the image has them.
void OutlinePixels(const cv::Mat& mask, const cv::Rect& box, std::vector<cv::Point>* out);

// Sums of a, a * a and a * b over the 5x5 windows of the pixels of `area`,
// row after row, for float images a and b of the same size. The sums slide
// down the rows (two rows a step). Rows and columns past `bounds` (which holds
// `area`) repeat its edge; a and b are read inside it.
class WindowSums {
 public:
  // The window's half side. A constant, so that the row's sums across the
  // window compile to one vector pass.
  static constexpr int kRadius = 2;

  // A row's sums over the window's rows of a, a * a and a * b, per column
  // from area.x - kRadius to area.br().x + kRadius: a pixel's window sum is
  // the sum of the 5 from its column - kRadius, added left to right.
  struct Columns {
    const float *a, *aa, *ab;
  };

  WindowSums(const cv::Mat& a, const cv::Mat& b, const cv::Rect& area, const cv::Rect& bounds);
  // The next row's column sums, from area.y on; valid until the next call.
  Columns NextColumns();

 private:
  // Row `in` into the column sums and row `out`, if any, out of them; rows
  // are clamped into bounds_.
  void SlideRows(int in, std::optional<int> out);

  const cv::Mat &a_, &b_;
  cv::Rect area_, bounds_;
  int y_;  // the row NextColumns gives next
  // Per column from area_.x - kRadius to area_.br().x + kRadius: the sums over
  // the window's rows of a, aa and ab.
  std::array<std::vector<float>, 3> columns_;
};

// One row of n pixels of the texture test: from the frame's brightness window
// sums (over `columns` of WindowSums with a the frame's brightness and b the
// background's), the background's window mean mb and variance vb,
// `per_pixel` 1 / the window's pixels: where the background is textured (vb
// >= min_var) and the frame's normalised correlation with it is under
// sqrt(max_ncc2), `weak` is set (255).
void TextureHiddenRow(int n, const WindowSums::Columns& columns, const float* mb, const float* vb,
                      float per_pixel, float min_var, float max_ncc2, uint8_t* weak);

// The largest value of a float image (no NaN) in the 7x7 window round each
// of `points`, the window cut to `area` (which holds them): what cv::dilate of
// src(area) by a 7x7 rectangle with BORDER_CONSTANT | BORDER_ISOLATED gives
// there, bit for bit. Into out[i] for points[i]. TrimRim asks this at about a
// thousand outline pixels a frame: a window each costs less than filtering
// the area they lie in.
void WindowMaxima7x7(const cv::Mat& src, const cv::Rect& area, std::span<const cv::Point> points,
                     float* out);

// The hand's core and, round pixels of a box, its pixels and their colours.
// The core is the mask's pixels whose 5x5 window is all set: cv::erode of
// mask(box) by a 5x5 rectangle, which reads the pixels round the box (past
// the image's edge counts as set), bit for bit. TrimRim asks the core's
// pixels and colour sums in the 5x5 window round each of about a thousand
// outline pixels a frame, inside the box; the box's column sums once (the 5
// rows round each pixel) make a window 5 columns' sums. The four sums of a
// pixel are four 16-bit lanes side by side (a window holds at most 25 x 255,
// so no lane carries into the next), read as one 64-bit word, and a window
// is 5 words added. Integer sums: the same as pixel by pixel, bit for bit.
// The filters run their passes over the box's rows laid end to end in one
// array, each pass one long loop: the boxes are a hundred pixels wide, and a
// loop that short spends most of its time on its tail (nor OpenCV's filter
// engine, which costs more to set up than such a box takes to filter).
class CoreWindowSums {
 public:
  static constexpr int kRadius = 2;  // the window's half side
  static constexpr int kLanes = 4;   // a pixel's sums: the core's pixels, blue, green, red

  // Makes room for boxes up to `most` (a frame) and touches it: Compute then
  // allocates nothing and faults in no page (a frame-sized array is larger
  // than the allocator keeps, and a new one costs a page fault every 4 KiB).
  void Reserve(cv::Size most);
  // `mask` is the frame's (0 or 255), `bgr` the frame.
  void Compute(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& box);
  // Whether p (frame coordinates, inside the box) is in the core.
  bool InCore(cv::Point p) const {
    return core_[static_cast<size_t>(p.y - box_.y) * stride_ + (p.x - box_.x)] != 0;
  }
  // The core's pixels in the window round p (frame coordinates, inside the
  // box), and the sums of their blue, green and red.
  cv::Vec4i Window(cv::Point p) const {
    // The columns past the box's sides are zero: the window is cut there.
    const uint16_t* c =
        &columns_[kLanes * (static_cast<size_t>(p.y - box_.y) * stride_ + (p.x - box_.x))];
    uint64_t sums = 0;
    for (int i = 0; i < 2 * kRadius + 1; ++i) {
      uint64_t word;
      std::memcpy(&word, c + kLanes * i, sizeof word);
      sums += word;
    }
    return {static_cast<int>(sums & 0xffff), static_cast<int>((sums >> 16) & 0xffff),
            static_cast<int>((sums >> 32) & 0xffff), static_cast<int>(sums >> 48)};
  }

 private:
  void Erode(const cv::Mat& mask);  // into core_

  cv::Rect box_;
  // A row of the arrays below: the box's width and the window's padding
  // (kRadius each side).
  int stride_ = 0;
  // The mask's rows round the box, padded (past the image's edge: set), their
  // minima along the rows; then down the columns (the core over the box, from
  // each row's first element).
  std::vector<uint8_t> padded_, rows_, core_;
  // Per pixel of the box, from each row's kRadius-th pixel (zero in the
  // padding), kLanes lanes: 1 and its blue, green and red if in the core (0
  // otherwise); then their sums over the window's rows (column sums), in the
  // same layout. In memory the lanes of a pixel are a little-endian word's
  // 16-bit lanes from the lowest.
  std::vector<uint16_t> pixels_, columns_;
};

}  // namespace handpose
