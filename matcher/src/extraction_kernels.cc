#include "extraction_kernels.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <optional>

namespace handpose {

void ToPlanes(const uint8_t* bgr, int n, const cv::Vec3f& gain, float* b, float* g, float* r) {
  int x = 0;
#if CV_SIMD
  const std::array<cv::v_float32, 3> k = {cv::vx_setall_f32(gain[0]), cv::vx_setall_f32(gain[1]),
                                          cv::vx_setall_f32(gain[2])};
  const int q = cv::v_float32::nlanes;
  for (; x + cv::v_uint8::nlanes <= n; x += cv::v_uint8::nlanes) {
    std::array<std::array<cv::v_float32, 4>, 3> f;
    LoadGained(bgr + 3 * x, k, &f);
    float* out[3] = {b + x, g + x, r + x};
    for (int c = 0; c < 3; ++c) {
      for (int j = 0; j < 4; ++j) cv::v_store(out[c] + j * q, f[c][j]);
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

void OutlinePixels(const cv::Mat& mask, const cv::Rect& box, std::vector<cv::Point>* out) {
  out->clear();
  const int width = mask.cols;
  std::vector<uint8_t> edge(box.width);
  for (int y = box.y; y < box.br().y; ++y) {
    // A row or column past the image's edge stands in as the pixel's own:
    // where the pixel is set, that is "set".
    const uint8_t* m = mask.ptr<uint8_t>(y);
    const uint8_t* up = y > 0 ? mask.ptr<uint8_t>(y - 1) : m;
    const uint8_t* down = y + 1 < mask.rows ? mask.ptr<uint8_t>(y + 1) : m;
    uint8_t* __restrict e = edge.data() - box.x;
    const auto at = [&](int x) {
      const uint8_t left = m[x > 0 ? x - 1 : x], right = m[x + 1 < width ? x + 1 : x];
      return static_cast<uint8_t>(m[x] & ~(up[x] & down[x] & left & right));
    };
    // The inner columns branch-free, so that they vectorise; the image's edge apart.
    const int from = std::max(box.x, 1), to = std::min(box.br().x, width - 1);
    for (int x = box.x; x < from; ++x) e[x] = at(x);
    for (int x = from; x < to; ++x) {
      e[x] = static_cast<uint8_t>(m[x] & ~(up[x] & down[x] & m[x - 1] & m[x + 1]));
    }
    for (int x = std::max(to, box.x); x < box.br().x; ++x) e[x] = at(x);
    for (int x = box.x; x < box.br().x; ++x) {
      if (e[x]) out->emplace_back(x, y);
    }
  }
}

WindowSums::WindowSums(const cv::Mat& a, const cv::Mat& b, int radius, const cv::Rect& area,
                       const cv::Rect& bounds)
    : a_(a), b_(b), radius_(radius), area_(area), bounds_(bounds), y_(area.y) {
  for (auto& c : columns_) c.assign(area.width + 2 * radius, 0.0f);
  for (int y = area.y - radius; y <= area.y + radius; ++y) SlideRows(y, std::nullopt);
}

void WindowSums::SlideRows(int in, std::optional<int> out) {
  const auto row = [this](const cv::Mat& m, int y) {
    return m.ptr<float>(std::clamp(y, bounds_.y, bounds_.br().y - 1));
  };
  const float *a_in = row(a_, in), *b_in = row(b_, in);
  const float *a_out = row(a_, out.value_or(in)), *b_out = row(b_, out.value_or(in));
  const float keep_out = out ? -1.0f : 0.0f;  // -1: subtract row `out`
  float* __restrict sa = columns_[0].data();
  float* __restrict saa = columns_[1].data();
  float* __restrict sab = columns_[2].data();
  const int n = static_cast<int>(columns_[0].size());
  const int from = area_.x - radius_;  // the column of index 0
  // Columns inside bounds, then those past its edges (repeating them). Row
  // `in` added before row `out` is taken off, each as a sum of its own: the
  // same arithmetic as two passes, in one.
  const int lo = std::max(0, bounds_.x - from), hi = std::min(n, bounds_.br().x - from);
  int i = lo;
#if CV_SIMD
  // By hand: seven arrays are too many for the compiler's alias checks.
  const cv::v_float32 vkeep = cv::vx_setall_f32(keep_out);
  for (; i + cv::v_float32::nlanes <= hi; i += cv::v_float32::nlanes) {
    const int j = from + i;
    const cv::v_float32 ai = cv::vx_load(a_in + j), ao = cv::vx_load(a_out + j);
    const cv::v_float32 vo = vkeep * ao;
    cv::v_store(sa + i, (cv::vx_load(sa + i) + ai) + vo);
    cv::v_store(saa + i, (cv::vx_load(saa + i) + ai * ai) + vo * ao);
    cv::v_store(sab + i,
                (cv::vx_load(sab + i) + ai * cv::vx_load(b_in + j)) + vo * cv::vx_load(b_out + j));
  }
#endif
  for (; i < hi; ++i) {
    const float ai = a_in[from + i], ao = a_out[from + i];
    const float vo = keep_out * ao;
    sa[i] = (sa[i] + ai) + vo;
    saa[i] = (saa[i] + ai * ai) + vo * ao;
    sab[i] = (sab[i] + ai * b_in[from + i]) + vo * b_out[from + i];
  }
  for (int e = 0; e < lo; ++e) {
    sa[e] = sa[lo], saa[e] = saa[lo], sab[e] = sab[lo];
  }
  for (int e = hi; e < n; ++e) {
    sa[e] = sa[hi - 1], saa[e] = saa[hi - 1], sab[e] = sab[hi - 1];
  }
}

void WindowSums::NextRow(float* sum_a, float* sum_aa, float* sum_ab) {
  if (y_ > area_.y) SlideRows(y_ + radius_, y_ - radius_ - 1);
  ++y_;
  float* out[3] = {sum_a, sum_aa, sum_ab};
  const int width = area_.width, taps = 2 * radius_ + 1;
  for (int k = 0; k < 3; ++k) {
    const float* c = columns_[k].data();
    float* __restrict o = out[k];
    int x = 0;
#if CV_SIMD
    // The window's columns added left to right, as in the tail.
    for (; x + cv::v_float32::nlanes <= width; x += cv::v_float32::nlanes) {
      cv::v_float32 sum = cv::vx_load(c + x);
      for (int d = 1; d < taps; ++d) sum = sum + cv::vx_load(c + x + d);
      cv::v_store(o + x, sum);
    }
#endif
    for (; x < width; ++x) {
      float sum = c[x];
      for (int d = 1; d < taps; ++d) sum += c[x + d];
      o[x] = sum;
    }
  }
}

}  // namespace handpose
