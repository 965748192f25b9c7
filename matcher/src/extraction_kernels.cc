#include "extraction_kernels.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>

namespace handpose {

void ToPlanes(const uint8_t* bgr, int n, const cv::Vec3f& gain, float* b, float* g, float* r) {
  int x = 0;
#if CV_SIMD
  const std::array<cv::v_float32, 3> k = {cv::vx_setall_f32(gain[0]), cv::vx_setall_f32(gain[1]),
                                          cv::vx_setall_f32(gain[2])};
  const int q = cv::v_float32::nlanes;
  for (; x + cv::v_uint8::nlanes <= n; x += cv::v_uint8::nlanes) {
    std::array<cv::v_uint8, 3> v;
    cv::v_load_deinterleave(bgr + 3 * x, v[0], v[1], v[2]);
    float* out[3] = {b + x, g + x, r + x};
    for (int c = 0; c < 3; ++c) {
      cv::v_uint16 lo, hi;
      cv::v_expand(v[c], lo, hi);
      std::array<cv::v_uint32, 4> w;
      cv::v_expand(lo, w[0], w[1]);
      cv::v_expand(hi, w[2], w[3]);
      for (int i = 0; i < 4; ++i) {
        cv::v_store(out[c] + i * q, cv::v_cvt_f32(cv::v_reinterpret_as_s32(w[i])) * k[c]);
      }
    }
  }
#endif
  for (; x < n; ++x) {
    b[x] = bgr[3 * x] * gain[0];
    g[x] = bgr[3 * x + 1] * gain[1];
    r[x] = bgr[3 * x + 2] * gain[2];
  }
}

void MedianOrSeed(const cv::Mat& weak, const cv::Mat& strong, const cv::Rect& region,
                  cv::Mat* out) {
  const int w = region.width, width = weak.cols, height = weak.rows;
  std::vector<uint8_t> column(w + 2);  // set pixels of the 3 rows, per column from x - 1
  const int x0 = std::max(region.x - 1, 0), x1 = std::min(region.br().x + 1, width);
  uint8_t* c = column.data() + (x0 - (region.x - 1));
  for (int y = region.y; y < region.br().y; ++y) {
    std::fill(column.begin(), column.end(), 0);
    for (int yy = y - 1; yy <= y + 1; ++yy) {
      const uint8_t* p = weak.ptr<uint8_t>(std::clamp(yy, 0, height - 1)) + x0;
      for (int x = 0; x < x1 - x0; ++x) c[x] += p[x] >> 7;  // 255 -> 1
    }
    if (region.x == 0) column[0] = column[1];
    if (region.br().x == width) column[w + 1] = column[w];
    const uint8_t* k = column.data();
    const uint8_t* s = strong.ptr<uint8_t>(y) + region.x;
    uint8_t* o = out->ptr<uint8_t>(y - region.y);
    for (int x = 0; x < w; ++x) {  // branch-free, so that it vectorises
      const int set = (k[x] + k[x + 1] + k[x + 2] >= 5) | (s[x] >> 7);
      o[x] = static_cast<uint8_t>(-set);
    }
  }
}

WindowSums::WindowSums(const cv::Mat& a, const cv::Mat& b, int radius, const cv::Rect& area,
                       const cv::Rect& bounds)
    : a_(a), b_(b), radius_(radius), area_(area), bounds_(bounds), y_(area.y) {
  for (auto& c : columns_) c.assign(area.width + 2 * radius, 0.0f);
  for (int y = area.y - radius; y <= area.y + radius; ++y) AddRow(y, 1);
}

void WindowSums::AddRow(int y, float sign) {
  y = std::clamp(y, bounds_.y, bounds_.br().y - 1);
  const float* a = a_.ptr<float>(y);
  const float* b = b_.ptr<float>(y);
  float* __restrict sa = columns_[0].data();
  float* __restrict saa = columns_[1].data();
  float* __restrict sab = columns_[2].data();
  const int n = static_cast<int>(columns_[0].size());
  const int from = area_.x - radius_;  // the column of index 0
  // Columns inside bounds, then those past its edges (repeating them).
  const int lo = std::max(0, bounds_.x - from), hi = std::min(n, bounds_.br().x - from);
  for (int i = lo; i < hi; ++i) {
    const float v = sign * a[from + i];
    sa[i] += v;
    saa[i] += v * a[from + i];
    sab[i] += v * b[from + i];
  }
  for (int i = 0; i < lo; ++i) {
    sa[i] = sa[lo], saa[i] = saa[lo], sab[i] = sab[lo];
  }
  for (int i = hi; i < n; ++i) {
    sa[i] = sa[hi - 1], saa[i] = saa[hi - 1], sab[i] = sab[hi - 1];
  }
}

void WindowSums::NextRow(float* sum_a, float* sum_aa, float* sum_ab) {
  if (y_ > area_.y) {
    AddRow(y_ + radius_, 1);
    AddRow(y_ - radius_ - 1, -1);
  }
  ++y_;
  float* out[3] = {sum_a, sum_aa, sum_ab};
  for (int k = 0; k < 3; ++k) {
    const float* c = columns_[k].data();
    float* __restrict o = out[k];
    // A pass per offset: each vectorises, where one loop over the offsets inside would not.
    std::copy(c, c + area_.width, o);
    for (int d = 1; d <= 2 * radius_; ++d) {
      for (int x = 0; x < area_.width; ++x) o[x] += c[x + d];
    }
  }
}

}  // namespace handpose
