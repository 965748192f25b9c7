#include "extraction_kernels.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>

#include "handpose/core/union_find.h"
#include "handpose/core/vector_clones.h"

namespace handpose {

float KthSmallest(std::vector<float>* values, size_t k, std::vector<float>* spare) {
  std::vector<float>& v = *values;
  spare->resize(v.size());
  size_t lo = 0, hi = v.size();  // k is in [lo, hi)
  constexpr size_t kFew = 16;    // left to std::nth_element
  while (hi - lo > kFew) {
    // The median of three as the pivot; those below it to the front of the
    // spare, those above it to its back, each element stored at both ends'
    // next slot and the ends moved by the comparisons.
    const float a = v[lo], b = v[lo + (hi - lo) / 2], c = v[hi - 1];
    const float pivot = std::max(std::min(a, b), std::min(std::max(a, b), c));
    float* out = spare->data() + lo;
    size_t below = 0, above = 0;
    const size_t n = hi - lo;
    for (size_t i = lo; i < hi; ++i) {
      const float x = v[i];
      out[below] = x;
      out[n - 1 - above] = x;
      below += x < pivot;
      above += x > pivot;
    }
    if (k < lo + below) {
      std::copy_n(out, below, v.begin() + lo);
      hi = lo + below;
    } else if (k >= hi - above) {
      std::copy_n(out + n - above, above, v.begin() + (hi - above));
      lo = hi - above;
    } else {
      return pivot;  // among those equal to it
    }
  }
  std::nth_element(v.begin() + lo, v.begin() + k, v.begin() + hi);
  return v[k];
}

namespace {

// ClassifyRow's pixels from `at` to at + n.
[[gnu::always_inline]] inline void ClassifyPixels(
    int at, int n, const uint8_t* __restrict bgr, const cv::Vec3f& gain, const float* __restrict mb,
    const float* __restrict mg, const float* __restrict mr, const float* __restrict noise2,
    const float* __restrict bright_margin, const ColourTest& test, uint8_t* __restrict strong,
    uint8_t* __restrict weak, float* __restrict distance, float* __restrict brightness) {
  const float g0 = gain[0], g1 = gain[1], g2 = gain[2];
  const float shadow = test.shadow, brighter = test.brighter, strong2 = test.strong2,
              weak2 = test.weak2, dark3 = test.dark3;
  for (int i = at; i < at + n; ++i) {
    const float b = bgr[3 * i] * g0, g = bgr[3 * i + 1] * g1, r = bgr[3 * i + 2] * g2;
    // 1 / (mu . mu + 1) here rather than a stored array: the loop waits on
    // memory more than on a division.
    const float inv_mm = 1.0f / (mb[i] * mb[i] + mg[i] * mg[i] + mr[i] * mr[i] + 1.0f);
    const float raw = (b * mb[i] + g * mg[i] + r * mr[i]) * inv_mm;
    const float alpha = mb[i] + mg[i] + mr[i] < dark3 ? 1.0f : raw;
    const float db = b - alpha * mb[i], dg = g - alpha * mg[i], dr = r - alpha * mr[i];
    const float cd2 = db * db + dg * dg + dr * dr;
    const float eb = b - mb[i], eg = g - mg[i], er = r - mr[i];
    distance[i] = eb * eb + eg * eg + er * er;
    brightness[i] = b * 0.114f + g * 0.587f + r * 0.299f;
    // Non-short-circuit, so that the loop has no branch.
    const bool is_strong = (cd2 > strong2 * noise2[i]) | (alpha < shadow) | (alpha > brighter);
    const bool is_weak = is_strong | (cd2 > weak2 * noise2[i]) | (alpha - 1.0f > bright_margin[i]);
    strong[i] = static_cast<uint8_t>(-static_cast<int>(is_strong));
    weak[i] = static_cast<uint8_t>(-static_cast<int>(is_weak));
  }
}

}  // namespace

HANDPOSE_VECTOR_CLONES
void ClassifyRow(int n, const uint8_t* bgr, const cv::Vec3f& gain, const float* mb, const float* mg,
                 const float* mr, const float* noise2, const float* bright_margin,
                 const ColourTest& test, uint8_t* strong, uint8_t* weak, float* distance,
                 float* brightness) {
  InOverlappingBlocks(n, [&](int at, int count) {
    ClassifyPixels(at, count, bgr, gain, mb, mg, mr, noise2, bright_margin, test, strong, weak,
                   distance, brightness);
  });
}

// The sum of a window row's 5 columns' sums from c, added left to right.
static_assert(WindowSums::kRadius == 2, "Taps5 adds 5 columns");
inline float Taps5(const float* c) { return (((c[0] + c[1]) + c[2]) + c[3]) + c[4]; }

namespace {

// Whether all n bytes from p are 255 (0 or 255 each).
[[gnu::always_inline]] inline bool AllSet(const uint8_t* __restrict p, int n) {
  uint8_t all = 255;
  for (int i = 0; i < n; ++i) all &= p[i];
  return all == 255;
}

// Whether any of the n floats from p is at least `bound`.
[[gnu::always_inline]] inline bool AnyAtLeast(const float* __restrict p, int n, float bound) {
  int any = 0;
  for (int i = 0; i < n; ++i) any |= p[i] >= bound;
  return any != 0;
}

// TextureHiddenRow's pixels from `at` to at + n.
[[gnu::always_inline]] inline void TextureHiddenPixels(int at, int n,
                                                       const WindowSums::Columns& columns,
                                                       const float* __restrict mb,
                                                       const float* __restrict vb, float per_pixel,
                                                       float min_var, float max_ncc2,
                                                       uint8_t* __restrict weak) {
  const float* __restrict ca = columns.a;
  const float* __restrict caa = columns.aa;
  const float* __restrict cab = columns.ab;
  for (int x = at; x < at + n; ++x) {
    // The window sums from the column sums here, not from a row of them
    // stored first (the taps written out: as a loop over them GCC vectorises
    // none of it for AVX2 or AVX-512).
    const float mi = Taps5(ca + x) * per_pixel;
    const float vi = std::max(Taps5(caa + x) * per_pixel - mi * mi, 0.0f);
    const float cov = Taps5(cab + x) * per_pixel - mi * mb[x];
    // ncc < max_ncc, without a root or a division: cov < max * sqrt(vi * vb);
    // over a textured background only (a plain one tells nothing).
    const int hidden = (vb[x] >= min_var) & ((cov <= 0) | (cov * cov < max_ncc2 * vi * vb[x]));
    weak[x] |= static_cast<uint8_t>(-hidden);
  }
}

}  // namespace

HANDPOSE_VECTOR_CLONES
void TextureHiddenRow(int n, const WindowSums::Columns& columns, const float* mb, const float* vb,
                      float per_pixel, float min_var, float max_ncc2, uint8_t* weak) {
  InOverlappingBlocks(n, [&](int at, int count) {
    // The test could only set pixels, and only over a textured background: a
    // block inside the hand (most pixels weak already) or over a plain
    // background (most of a smooth one, whose texture is a few edges) is skipped.
    if (!AllSet(weak + at, count) && AnyAtLeast(vb + at, count, min_var)) {
      TextureHiddenPixels(at, count, columns, mb, vb, per_pixel, min_var, max_ncc2, weak);
    }
  });
}

HANDPOSE_VECTOR_CLONES
void BlendTowards(int n, const uint8_t* __restrict bgr, const cv::Vec3f& gain, float rate,
                  float* __restrict mb, float* __restrict mg, float* __restrict mr) {
  const float g0 = gain[0], g1 = gain[1], g2 = gain[2];
  for (int x = 0; x < n; ++x) {
    mb[x] += rate * (bgr[3 * x] * g0 - mb[x]);
    mg[x] += rate * (bgr[3 * x + 1] * g1 - mg[x]);
    mr[x] += rate * (bgr[3 * x + 2] * g2 - mr[x]);
  }
}

namespace {

// MedianOrSeed's row: column sums from `at` to at + n of the three rows'
// set pixels (up, m, down: 0 or 255) into c.
[[gnu::always_inline]] inline void SumThreeRows(int at, int n, const uint8_t* __restrict up,
                                                const uint8_t* __restrict m,
                                                const uint8_t* __restrict down,
                                                uint8_t* __restrict c) {
  for (int x = at; x < at + n; ++x) c[x] = (up[x] >> 7) + (m[x] >> 7) + (down[x] >> 7);
}

// Then, from `at` to at + n: o set where the 3x3 window's columns (k from
// x - 1) hold 5 or more, or s is set.
[[gnu::always_inline]] inline void MajorityOrSeed(int at, int n, const uint8_t* __restrict k,
                                                  const uint8_t* __restrict s,
                                                  uint8_t* __restrict o) {
  for (int x = at; x < at + n; ++x) {  // branch-free, so that it vectorises
    const int set = (k[x] + k[x + 1] + k[x + 2] >= 5) | (s[x] >> 7);
    o[x] = static_cast<uint8_t>(-set);
  }
}

}  // namespace

HANDPOSE_VECTOR_CLONES
void MedianOrSeed(const cv::Mat& weak, const cv::Mat& strong, const cv::Rect& region,
                  cv::Mat* out) {
  const int w = region.width, width = weak.cols, height = weak.rows;
  std::vector<uint8_t> column(w + 2);  // set pixels of the 3 rows, per column from x - 1
  const int x0 = std::max(region.x - 1, 0), x1 = std::min(region.br().x + 1, width);
  uint8_t* c = column.data() + (x0 - (region.x - 1));
  const auto row = [&](int y) { return weak.ptr<uint8_t>(std::clamp(y, 0, height - 1)) + x0; };
  for (int y = region.y; y < region.br().y; ++y) {
    const uint8_t *up = row(y - 1), *m = row(y), *down = row(y + 1);
    InOverlappingBlocks(x1 - x0, [&](int at, int n) { SumThreeRows(at, n, up, m, down, c); });
    if (region.x == 0) column[0] = column[1];
    if (region.br().x == width) column[w + 1] = column[w];
    const uint8_t* k = column.data();
    const uint8_t* s = strong.ptr<uint8_t>(y) + region.x;
    uint8_t* o = out->ptr<uint8_t>(y - region.y);
    InOverlappingBlocks(w, [&](int at, int n) { MajorityOrSeed(at, n, k, s, o); });
  }
}

void FindHoles(const std::vector<PixelRun>& runs, const cv::Rect& area, Holes* holes) {
  // The unset runs of each row (between the set ones and the area's edges),
  // joined down the rows where they overlap (4-connected); a piece is open
  // when one of its runs is on the area's edge.
  struct Gap {
    int y, from, to;
    bool open;
  };
  std::vector<Gap> gaps;
  std::vector<int> parent;
  // A row has one gap more than set runs at most: room once, not a growth a row.
  gaps.reserve(runs.size() + area.height);
  parent.reserve(runs.size() + area.height);
  size_t next = 0, above = 0;  // the next set run; the first gap of the row above
  for (int y = area.y; y < area.br().y; ++y) {
    const size_t row = gaps.size();
    const bool edge_row = y == area.y || y == area.br().y - 1;
    int x = area.x;
    const auto add_gap = [&](int to) {
      if (to <= x) return;
      gaps.push_back({y, x, to, edge_row || x == area.x || to == area.br().x});
      parent.push_back(static_cast<int>(parent.size()));
    };
    for (; next < runs.size() && runs[next].y == y; ++next) {
      add_gap(runs[next].from);
      x = runs[next].to;
    }
    add_gap(area.br().x);
    size_t j = above;
    for (size_t i = row; i < gaps.size(); ++i) {
      while (j < row && gaps[j].to <= gaps[i].from) ++j;
      for (size_t k = j; k < row && gaps[k].from < gaps[i].to; ++k) {
        UnionFindJoin(parent, static_cast<int>(i), static_cast<int>(k));
      }
    }
    above = row;
  }
  std::vector<uint8_t> open(gaps.size(), 0);
  for (size_t i = 0; i < gaps.size(); ++i) {
    open[UnionFindRoot(parent, static_cast<int>(i))] |= gaps[i].open;
  }
  // The closed pieces, numbered in the order their first run comes, their
  // runs counted and then placed hole by hole (a counting sort).
  holes->boxes.clear();
  holes->first.assign(1, 0);
  std::vector<int> hole_of(gaps.size(), -1);  // per gap: its hole, or -1 (open)
  for (size_t i = 0; i < gaps.size(); ++i) {
    const int root = UnionFindRoot(parent, static_cast<int>(i));
    if (open[root]) continue;
    if (hole_of[root] < 0) {
      hole_of[root] = static_cast<int>(holes->boxes.size());
      holes->boxes.emplace_back();
      holes->first.push_back(0);
    }
    hole_of[i] = hole_of[root];
    const Gap& g = gaps[i];
    holes->boxes[hole_of[i]] |= cv::Rect(g.from, g.y, g.to - g.from, 1);
    ++holes->first[hole_of[i] + 1];
  }
  std::partial_sum(holes->first.begin(), holes->first.end(), holes->first.begin());
  holes->runs.resize(holes->first.back());
  std::vector<size_t> place(holes->first.begin(), holes->first.end() - 1);
  for (size_t i = 0; i < gaps.size(); ++i) {
    if (hole_of[i] < 0) continue;
    const Gap& g = gaps[i];
    holes->runs[place[hole_of[i]]++] = {g.y, g.from, g.to, hole_of[i]};
  }
}

namespace {

// e[x] = m[x] unless all four neighbours are set too (rows up and down, the
// row's x - 1 and x + 1); n columns from m's second.
[[gnu::always_inline]] inline void OutlinePixelsFrom(int at, int n, const uint8_t* __restrict up,
                                                     const uint8_t* __restrict m,
                                                     const uint8_t* __restrict down,
                                                     uint8_t* __restrict e) {
  for (int x = at + 1; x <= at + n; ++x) {
    e[x] = static_cast<uint8_t>(m[x] & ~(up[x] & down[x] & m[x - 1] & m[x + 1]));
  }
}

HANDPOSE_VECTOR_CLONES
void OutlineRow(int n, const uint8_t* up, const uint8_t* m, const uint8_t* down, uint8_t* e) {
  InOverlappingBlocks(n, [&](int at, int count) { OutlinePixelsFrom(at, count, up, m, down, e); });
}

}  // namespace

void OutlinePixels(const cv::Mat& mask, const cv::Rect& box, std::vector<cv::Point>* out) {
  out->clear();
  const int width = mask.cols;
  std::vector<uint8_t> edge(box.width + 8, 0);  // 8 past the end: read 8 at a time
  for (int y = box.y; y < box.br().y; ++y) {
    // The inner columns branch-free, so that they vectorise (a row past the
    // image's edge stands in as the pixel's own: where it is set, "set");
    // the image's first and last columns through OnOutline.
    const uint8_t* m = mask.ptr<uint8_t>(y);
    const uint8_t* up = y > 0 ? mask.ptr<uint8_t>(y - 1) : m;
    const uint8_t* down = y + 1 < mask.rows ? mask.ptr<uint8_t>(y + 1) : m;
    uint8_t* e = edge.data() - box.x;
    const int from = std::max(box.x, 1), to = std::min(box.br().x, width - 1);
    for (int x = box.x; x < from; ++x) e[x] = OnOutline(mask, {x, y});
    if (to > from) {
      OutlineRow(to - from, up + from - 1, m + from - 1, down + from - 1, e + from - 1);
    }
    for (int x = std::max(to, box.x); x < box.br().x; ++x) e[x] = OnOutline(mask, {x, y});
    // Eight bytes at a time, a set byte (1 or 255) found by its lowest bit: most
    // of a row is no outline, and a byte at a time mispredicts at every
    // outline pixel. The bytes past the box's end are zero (edge's padding).
    for (int x = box.x; x < box.br().x; x += 8) {
      uint64_t word;
      std::memcpy(&word, e + x, sizeof word);
      for (word &= 0x0101010101010101; word != 0; word &= word - 1) {
        out->emplace_back(x + std::countr_zero(word) / 8, y);
      }
    }
  }
}

namespace {

// The column sums of WindowSums: row `in` (a_in, b_in) added, then row `out`
// (a_out, b_out) times keep_out (-1, or 0 for none), each as a sum of its own.
HANDPOSE_VECTOR_CLONES
void SlideColumns(int n, const float* __restrict a_in, const float* __restrict b_in,
                  const float* __restrict a_out, const float* __restrict b_out, float keep_out,
                  float* __restrict sa, float* __restrict saa, float* __restrict sab) {
  for (int i = 0; i < n; ++i) {
    const float ai = a_in[i], ao = a_out[i];
    const float vo = keep_out * ao;
    sa[i] = (sa[i] + ai) + vo;
    saa[i] = (saa[i] + ai * ai) + vo * ao;
    sab[i] = (sab[i] + ai * b_in[i]) + vo * b_out[i];
  }
}

}  // namespace

WindowSums::WindowSums(const cv::Mat& a, const cv::Mat& b, const cv::Rect& area,
                       const cv::Rect& bounds)
    : a_(a), b_(b), area_(area), bounds_(bounds), y_(area.y) {
  for (auto& c : columns_) c.assign(area.width + 2 * kRadius, 0.0f);
  for (int y = area.y - kRadius; y <= area.y + kRadius; ++y) SlideRows(y, std::nullopt);
}

void WindowSums::SlideRows(int in, std::optional<int> out) {
  const auto row = [this](const cv::Mat& m, int y) {
    return m.ptr<float>(std::clamp(y, bounds_.y, bounds_.br().y - 1));
  };
  float* sa = columns_[0].data();
  float* saa = columns_[1].data();
  float* sab = columns_[2].data();
  const int n = static_cast<int>(columns_[0].size());
  const int from = area_.x - kRadius;  // the column of index 0
  // Columns inside bounds, then those past its edges (repeating them).
  const int lo = std::max(0, bounds_.x - from), hi = std::min(n, bounds_.br().x - from);
  const int x = from + lo;
  SlideColumns(hi - lo, row(a_, in) + x, row(b_, in) + x, row(a_, out.value_or(in)) + x,
               row(b_, out.value_or(in)) + x, out ? -1.0f : 0.0f, sa + lo, saa + lo, sab + lo);
  for (int e = 0; e < lo; ++e) {
    sa[e] = sa[lo], saa[e] = saa[lo], sab[e] = sab[lo];
  }
  for (int e = hi; e < n; ++e) {
    sa[e] = sa[hi - 1], saa[e] = saa[hi - 1], sab[e] = sab[hi - 1];
  }
}

WindowSums::Columns WindowSums::NextColumns() {
  if (y_ > area_.y) SlideRows(y_ + kRadius, y_ - kRadius - 1);
  ++y_;
  return {columns_[0].data(), columns_[1].data(), columns_[2].data()};
}

namespace {

// The passes of CoreWindowSums, each over n elements of rows laid end to end
// `stride` apart: along the rows (over a padded copy), then down the columns
// (`in` at the window's first row).
HANDPOSE_VECTOR_CLONES
void AlongRowsMin5(int n, const uint8_t* __restrict padded, uint8_t* __restrict out) {
  for (int i = 0; i < n; ++i) {
    const uint8_t* p = padded + i;
    out[i] = std::min(std::min(std::min(p[0], p[1]), std::min(p[2], p[3])), p[4]);
  }
}

HANDPOSE_VECTOR_CLONES
void DownColumnsMin5(int n, const uint8_t* __restrict in, int stride, uint8_t* __restrict out) {
  for (int i = 0; i < n; ++i) {
    uint8_t m = in[i];
    for (int d = 1; d < 5; ++d) m = std::min(m, in[i + d * stride]);
    out[i] = m;
  }
}

HANDPOSE_VECTOR_CLONES
void DownColumnsSum5(int n, const uint16_t* __restrict in, int stride, uint16_t* __restrict out) {
  for (int i = 0; i < n; ++i) {
    uint16_t sum = in[i];
    for (int d = 1; d < 5; ++d) sum += in[i + d * stride];
    out[i] = sum;
  }
}

// A box row's pixels (CoreWindowSums) from the core's row and the frame's:
// 1, blue, green and red where the core is set, 0 elsewhere, four lanes a
// pixel. Written lane by lane: GCC makes byte shuffles of it, and of the
// same word built by shifts a chain of widenings that costs twice as much.
[[gnu::always_inline]] inline void CorePixelsFrom(int at, int n, const uint8_t* __restrict bgr,
                                                  const uint8_t* __restrict core,
                                                  uint16_t* __restrict pixels) {
  for (int x = at; x < at + n; ++x) {
    const uint16_t in = core[x] >> 7;  // 255 -> 1
    const uint16_t keep = -in;
    pixels[4 * x] = in;
    pixels[4 * x + 1] = bgr[3 * x] & keep;
    pixels[4 * x + 2] = bgr[3 * x + 1] & keep;
    pixels[4 * x + 3] = bgr[3 * x + 2] & keep;
  }
}

HANDPOSE_VECTOR_CLONES
void CorePixelsRow(int n, const uint8_t* bgr, const uint8_t* core, uint16_t* pixels) {
  InOverlappingBlocks(n, [&](int at, int count) { CorePixelsFrom(at, count, bgr, core, pixels); });
}

// A column pass over h rows with a window of 2 radius + 1 rows: the rows whose
// window's rows all exist in one call, inner(first row, rows), and the rest,
// whose window is cut to the rows, one at a time, edge(row).
template <typename Inner, typename Edge>
void ByRows(int h, int radius, const Inner& inner, const Edge& edge) {
  const int first = std::min(radius, h), last = std::max(h - radius, first);
  for (int y = 0; y < first; ++y) edge(y);
  if (last > first) inner(first, last - first);
  for (int y = last; y < h; ++y) edge(y);
}

}  // namespace

HANDPOSE_VECTOR_CLONES
void WindowMaxima7x7(const cv::Mat& src, const cv::Rect& area, std::span<const cv::Point> points,
                     float* out) {
  typedef float Floats8 __attribute__((vector_size(32)));
  constexpr float kNone = -std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < points.size(); ++i) {
    const cv::Point p = points[i];
    const int x0 = std::max(p.x - 3, area.x), x1 = std::min(p.x + 4, area.br().x);
    const int y0 = std::max(p.y - 3, area.y), y1 = std::min(p.y + 4, area.br().y);
    float m = kNone;
    if (x1 - x0 == 7 && x0 + 8 <= src.cols) {
      // The window's 7 columns and the one past them, a row a load; that
      // lane is dropped at the end.
      Floats8 rows = Floats8{} + kNone;
      for (int y = y0; y < y1; ++y) {
        Floats8 v;
        __builtin_memcpy(&v, src.ptr<float>(y) + x0, sizeof v);
        rows = rows < v ? v : rows;
      }
      for (int k = 0; k < 7; ++k) m = std::max(m, rows[k]);
    } else {
      for (int y = y0; y < y1; ++y) {
        const float* row = src.ptr<float>(y);
        for (int x = x0; x < x1; ++x) m = std::max(m, row[x]);
      }
    }
    out[i] = m;
  }
}

void CoreWindowSums::Reserve(cv::Size most) {
  const size_t n = static_cast<size_t>(most.height + 2 * kRadius) * (most.width + 2 * kRadius);
  for (auto* v : {&padded_, &rows_, &core_}) v->resize(n);
  for (auto* v : {&pixels_, &columns_}) v->resize(kLanes * n);
}

void CoreWindowSums::Compute(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& box) {
  box_ = box;
  Erode(mask);
  const int w = box.width, h = box.height, r = kRadius, stride = kLanes * stride_;
  const size_t n = static_cast<size_t>(h) * stride;
  pixels_.resize(n);
  columns_.resize(n);
  for (int y = 0; y < h; ++y) {
    uint16_t* row = &pixels_[y * stride];
    std::fill_n(row, kLanes * r, 0);  // the padding; the box's pixels between
    std::fill_n(row + kLanes * (r + w), kLanes * r, 0);
    CorePixelsRow(w, bgr.ptr<uint8_t>(box.y + y) + 3 * box.x, &core_[y * stride_],
                  row + kLanes * r);
  }
  // Down the columns, lane by lane, the padding's zeros with them.
  ByRows(
      h, r,
      [&](int y, int rows) {
        DownColumnsSum5(rows * stride, &pixels_[(y - r) * stride], stride, &columns_[y * stride]);
      },
      [&](int y) {
        const int from = std::max(y - r, 0), to = std::min(y + r + 1, h);
        uint16_t* o = &columns_[y * stride];
        std::fill_n(o, stride, 0);
        for (int k = from; k < to; ++k) {
          for (int x = 0; x < stride; ++x) o[x] += pixels_[k * stride + x];
        }
      });
}

void CoreWindowSums::Erode(const cv::Mat& mask) {
  const cv::Rect& box = box_;
  const int w = box.width, r = kRadius;
  stride_ = w + 2 * r;
  // The mask's rows from 2 above the box to 2 below, inside the image: past
  // its edge counts as set, and a window cut there is the same minimum.
  const int y0 = std::max(box.y - r, 0), y1 = std::min(box.br().y + r, mask.rows);
  const int x0 = std::max(box.x - r, 0), x1 = std::min(box.br().x + r, mask.cols);
  const size_t n = static_cast<size_t>(y1 - y0) * stride_;
  padded_.assign(n, 255);
  rows_.resize(n);
  core_.resize(static_cast<size_t>(box.height) * stride_);
  for (int y = y0; y < y1; ++y) {
    std::copy(mask.ptr<uint8_t>(y) + x0, mask.ptr<uint8_t>(y) + x1,
              &padded_[(y - y0) * stride_ + (x0 - (box.x - r))]);
  }
  AlongRowsMin5(static_cast<int>(n) - 2 * r, padded_.data(), rows_.data());
  // Box row y's window: rows y - 2 .. y + 2 of those, where they exist.
  const int top = box.y - y0;  // the row of rows_ that is the box's first
  const int inner_from = std::min(std::max(r - top, 0), box.height);
  const int inner_to = std::max(std::min(box.height, y1 - y0 - r - top), inner_from);
  const auto edge = [&](int y) {
    uint8_t* o = &core_[y * stride_];
    const int from = std::max(y + top - r, 0), to = std::min(y + top + r + 1, y1 - y0);
    std::copy_n(&rows_[from * stride_], w, o);
    for (int k = from + 1; k < to; ++k) {
      const uint8_t* row = &rows_[k * stride_];
      for (int x = 0; x < w; ++x) o[x] = std::min(o[x], row[x]);
    }
  };
  for (int y = 0; y < inner_from; ++y) edge(y);
  if (inner_to > inner_from) {
    DownColumnsMin5((inner_to - inner_from) * stride_, &rows_[(inner_from + top - r) * stride_],
                    stride_, &core_[inner_from * stride_]);
  }
  for (int y = inner_to; y < box.height; ++y) edge(y);
}

}  // namespace handpose
