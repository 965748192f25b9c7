#include "handpose/render/silhouette_rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "handpose/core/error.h"
#include "handpose/core/vector_clones.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define HANDPOSE_MASKED_SPANS
#endif

namespace handpose {
namespace {

// OffscreenRenderer's near plane: nearer points are not drawn.
constexpr float kNear = 0.05f;

// Twice the signed area of (a, b, c) in image coordinates (y down): negative
// for a triangle counter-clockwise in OpenGL's window coordinates (y up), its
// front faces.
inline float Cross(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Sets the n bytes from p to 255 (none when n <= 0); `end` is the end of p's row.
// Most spans are a few pixels (a hand mesh has thousands of small triangles),
// and many rows of a thin triangle hold no pixel centre: where 16 bytes from
// p are inside the row, they are ORed with n set bytes, without a branch on
// n (which is random from one row to the next); otherwise memset.
inline void SetSpan(uint8_t* p, int n, const uint8_t* end) {
  if (n > 16 || end - p < 16) {
    if (n > 0) std::memset(p, 255, static_cast<size_t>(n));
    return;
  }
  const int k = std::max(n, 0);
  const uint64_t low = k >= 8 ? ~uint64_t{0} : (uint64_t{1} << (8 * k)) - 1;
  const uint64_t high = k >= 16 ? ~uint64_t{0} : k <= 8 ? 0 : (uint64_t{1} << (8 * (k - 8))) - 1;
  uint64_t word[2];
  std::memcpy(word, p, sizeof word);
  word[0] |= low;
  word[1] |= high;
  std::memcpy(p, word, sizeof word);
}

// Each of the n listed rows' span set in `mask` (SetSpan).
void SetSpans(size_t n, const int* y, const int* x0, const int* x1, cv::Mat* mask) {
  uint8_t* const data = mask->data;
  const size_t step = mask->step;
  const int width = mask->cols;
  for (size_t i = 0; i < n; ++i) {
    uint8_t* row = data + y[i] * step;
    SetSpan(row + x0[i], x1[i] - x0[i] + 1, row + width);
  }
}

#ifdef HANDPOSE_MASKED_SPANS
// The same with AVX-512's byte-masked stores: a span of up to 32 pixels in
// one store of exactly its bytes, not a load and a store of 16. Neighbouring
// triangles' spans meet in a row, and a load of bytes that the last store
// wrote in part waits for that store to reach the cache.
[[gnu::target("avx512bw,avx512vl,bmi2")]] void SetSpansMasked(size_t n, const int* y, const int* x0,
                                                              const int* x1, cv::Mat* mask) {
  uint8_t* const data = mask->data;
  const size_t step = mask->step;
  for (size_t i = 0; i < n; ++i) {
    uint8_t* p = data + y[i] * step + x0[i];
    const int count = x1[i] - x0[i] + 1;
    if (count > 32) {
      std::memset(p, 255, static_cast<size_t>(count));
    } else {
      const __mmask32 bytes = _bzhi_u32(~0u, static_cast<unsigned>(std::max(count, 0)));
      _mm256_mask_storeu_epi8(p, bytes, _mm256_set1_epi8(-1));
    }
  }
}
#endif

// A triangle's rows are filled in three passes over all the triangles drawn:
// the rows each front face covers, with its vertices, are listed; the span
// of every listed row, and their box, is computed in one loop that vectorises
// (three divisions a row, which a triangle at a time leaves to the scalar
// divider); the spans are set. Most triangles of a hand mesh cover a pixel row or two, so that a
// triangle at a time spends its time on the divisions' latency. The spans are
// the same to the bit as one triangle's rows computed in turn: the same
// operations on the same floats.

// The planes of SilhouetteRasterizer::Rows::values, each `stride` floats: the
// triangle's vertices' x and y (Face::vertices). What RowSpans derives from
// them (the x range, the edges' steps) it computes in its vector loop, as one
// triangle's rows would, to the bit, rather than listing it with every row.
constexpr int kPlanes = 6;

// The rows of `faces` into `y` and the planes of `values`.
void ListRows(const std::vector<SilhouetteRasterizer::Face>& faces, size_t stride,
              int* __restrict y, float* __restrict values) {
  size_t at = 0;
  for (const SilhouetteRasterizer::Face& f : faces) {
    for (int row = f.y0; row <= f.y1; ++row, ++at) {
      y[at] = row;
      for (int k = 0; k < kPlanes; ++k) values[k * stride + at] = f.vertices[k];
    }
  }
}

// A row's span [lo, hi] cut by the edge p -> q of its triangle (the row at
// y): inside, (q - p) x (X - p) <= 0, that is dy (x - px) >= dx (y - py).
// Without a branch, so that RowSpans vectorises; the choices as selects of a
// minimum or maximum, not as & of two tests (which GCC 12 does not vectorise
// once several edges share their vertices).
[[gnu::always_inline]] inline void CutByEdge(float px, float py, float qx, float qy, float y,
                                             float* lo, float* hi) {
  const float d = qy - py, bound = (qx - px) * (y - py);
  const float at = px + bound / d;
  const float raised = std::max(*lo, at), lowered = std::min(*hi, at);
  *lo = d > 0 ? raised : *lo;
  *hi = d < 0 ? lowered : *hi;
  // A horizontal edge with the row on its outer side: empty.
  *hi = (d == 0) & (bound > 0) ? -std::numeric_limits<float>::infinity() : *hi;
}

// The box of spans set, grown by each row's span without a branch on
// whether it is empty (x1 < x0).
struct SpansBox {
  explicit SpansBox(cv::Size size) : left(size.width), top(size.height) {}
  [[gnu::always_inline]] void Add(int y, int x0, int x1) {
    // An empty row's ends replaced by ones that move nothing, by masks rather
    // than ?:, which the compiler may make a branch, mispredicted at random.
    const int set = -static_cast<int>(x0 <= x1), unset = ~set;
    constexpr int kLeast = std::numeric_limits<int>::min(), kMost = std::numeric_limits<int>::max();
    left = std::min(left, (x0 & set) | (kMost & unset));
    right = std::max(right, (x1 & set) | (kLeast & unset));
    top = std::min(top, (y & set) | (kMost & unset));
    bottom = std::max(bottom, (y & set) | (kLeast & unset));
  }
  cv::Rect Rect() const {
    return right < left ? cv::Rect() : cv::Rect(left, top, right - left + 1, bottom - top + 1);
  }
  int left, right = -1, top, bottom = -1;
};

// Every listed row's span of pixel centres inside its triangle, [x0, x1]
// (empty when x1 < x0), clipped to the image (`size`); returns their box.
HANDPOSE_VECTOR_CLONES
cv::Rect RowSpans(int n, cv::Size size, const int* __restrict y, const float* __restrict values,
                  size_t stride, int* __restrict x0, int* __restrict x1) {
  const float *plane_ax = values, *plane_ay = values + stride, *plane_bx = values + 2 * stride,
              *plane_by = values + 3 * stride, *plane_cx = values + 4 * stride,
              *plane_cy = values + 5 * stride;
  const float right = static_cast<float>(size.width - 1);
  SpansBox box(size);
  for (int i = 0; i < n; ++i) {
    const float fy = static_cast<float>(y[i]);
    const float ax = plane_ax[i], ay = plane_ay[i], bx = plane_bx[i], by = plane_by[i],
                cx = plane_cx[i], cy = plane_cy[i];
    // The triangle's x range, as std::min and std::max of an initializer list.
    float lo = std::min(std::min(ax, bx), cx), hi = std::max(std::max(ax, bx), cx);
    CutByEdge(ax, ay, bx, by, fy, &lo, &hi);
    CutByEdge(bx, by, cx, cy, fy, &lo, &hi);
    CutByEdge(cx, cy, ax, ay, fy, &lo, &hi);
    // Clipped before the conversion, which then holds every value: the same
    // integers as clipping after it.
    x0[i] = static_cast<int>(std::ceil(std::min(std::max(lo, 0.0f), right + 1)));
    x1[i] = static_cast<int>(std::floor(std::max(std::min(hi, right), -1.0f)));
    box.Add(y[i], x0[i], x1[i]);
  }
  return box.Rect();
}

// A camera's projection of the mesh's vertices into its pixels (x, y and
// depth; (0, 0, -1) nearer than the near plane).
struct Projection {
  explicit Projection(const PinholeCamera& camera)
      : r(camera.camera_from_hand.linear().cast<float>()),
        t(camera.camera_from_hand.translation().cast<float>()),
        fx(static_cast<float>(camera.fx)),
        fy(static_cast<float>(camera.fy)),
        cx(static_cast<float>(camera.cx)),
        cy(static_cast<float>(camera.cy)) {}
  Eigen::Vector3f operator()(const Eigen::Vector3f& position) const {
    const Eigen::Vector3f p = r * position + t;
    return p.z() > kNear ? Eigen::Vector3f(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy, p.z())
                         : Eigen::Vector3f(0, 0, -1);
  }
  Eigen::Matrix3f r;
  Eigen::Vector3f t;
  float fx, fy, cx, cy;
};

// Every vertex of the mesh projected, into `projected`.
HANDPOSE_VECTOR_CLONES
void Project(const std::vector<Eigen::Vector3f>& positions, const PinholeCamera& camera,
             std::vector<Eigen::Vector3f>* projected) {
  const Projection projection(camera);
  projected->resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) (*projected)[i] = projection(positions[i]);
}

// The vertices listed projected, into their places of `projected` (the
// others left as they are).
HANDPOSE_VECTOR_CLONES
void ProjectSome(const std::vector<Eigen::Vector3f>& positions,
                 const std::vector<uint32_t>& vertices, const PinholeCamera& camera,
                 std::vector<Eigen::Vector3f>* projected) {
  const Projection projection(camera);
  projected->resize(positions.size());
  for (const uint32_t v : vertices) (*projected)[v] = projection(positions[v]);
}

// The front faces among `triangles` that cover a row of a mask of `height`
// rows, into `faces`; returns the rows they cover. Compiled for AVX2 and
// AVX-512 too: their rounding instructions take the ceilings and floors that
// the baseline builds from several, to the same bits.
HANDPOSE_VECTOR_CLONES
size_t ListFrontFaces(const std::vector<uint32_t>& triangles,
                      const std::vector<Eigen::Vector3f>& projected, int height,
                      std::vector<SilhouetteRasterizer::Face>* faces) {
  faces->clear();
  size_t rows = 0;
  for (size_t i = 0; i + 2 < triangles.size(); i += 3) {
    const Eigen::Vector3f &a = projected[triangles[i]], &b = projected[triangles[i + 1]],
                          &c = projected[triangles[i + 2]];
    if (a.z() < 0 || b.z() < 0 || c.z() < 0) continue;  // crosses the near plane: not drawn
    if (Cross(a, b, c) >= 0) continue;                  // a back face (or edge-on)
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
    const int y1 =
        std::min(height - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
    if (y1 < y0) continue;
    faces->push_back({{a.x(), a.y(), b.x(), b.y(), c.x(), c.y()}, y0, y1});
    rows += static_cast<size_t>(y1 - y0 + 1);
  }
  return rows;
}

}  // namespace

void SilhouetteRasterizer::Rows::Resize(size_t n) {
  for (auto* v : {&y, &x0, &x1}) v->resize(n);
  values.resize(n * kPlanes);
}

cv::Rect SilhouetteRasterizer::Render(const PosedMesh& mesh, const PinholeCamera& camera,
                                      cv::Mat* mask) {
  mask->create(camera.height, camera.width, CV_8UC1);
  mask->setTo(0);
  return Draw(mesh, mesh.indices, camera, mask);
}

cv::Rect SilhouetteRasterizer::Draw(const PosedMesh& mesh, const std::vector<uint32_t>& triangles,
                                    const PinholeCamera& camera, cv::Mat* mask,
                                    const std::vector<uint32_t>* vertices) {
  HANDPOSE_CHECK(mask->type() == CV_8UC1 && mask->rows == camera.height &&
                 mask->cols == camera.width);
  if (vertices != nullptr) {
    ProjectSome(mesh.positions, *vertices, camera, &projected_);
  } else {
    Project(mesh.positions, camera, &projected_);
  }
  const size_t n = ListFrontFaces(triangles, projected_, mask->rows, &faces_);
  rows_.Resize(n);
  ListRows(faces_, n, rows_.y.data(), rows_.values.data());
  const cv::Rect box = RowSpans(static_cast<int>(n), mask->size(), rows_.y.data(),
                                rows_.values.data(), n, rows_.x0.data(), rows_.x1.data());
#ifdef HANDPOSE_MASKED_SPANS
  static const bool masked_stores =
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
  if (masked_stores) {
    SetSpansMasked(n, rows_.y.data(), rows_.x0.data(), rows_.x1.data(), mask);
    return box;
  }
#endif
  SetSpans(n, rows_.y.data(), rows_.x0.data(), rows_.x1.data(), mask);
  return box;
}

}  // namespace handpose
