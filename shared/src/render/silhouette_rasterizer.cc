#include "handpose/render/silhouette_rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "handpose/core/error.h"
#include "handpose/core/vector_clones.h"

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

// Sets n > 0 bytes from p to 255. Most spans are a few pixels (a hand mesh
// has thousands of small triangles): two overlapping stores of 8 or 4 bytes
// cost less than a call of memset.
inline void SetSpan(uint8_t* p, int n) {
  constexpr uint64_t kSet8 = ~uint64_t{0};
  constexpr uint32_t kSet4 = ~uint32_t{0};
  if (n >= 8 && n <= 16) {
    std::memcpy(p, &kSet8, 8);
    std::memcpy(p + n - 8, &kSet8, 8);
  } else if (n >= 4 && n < 8) {
    std::memcpy(p, &kSet4, 4);
    std::memcpy(p + n - 4, &kSet4, 4);
  } else if (n < 4) {
    p[0] = p[n / 2] = p[n - 1] = 255;
  } else {
    std::memset(p, 255, static_cast<size_t>(n));
  }
}

// Fills the pixel centres inside a front face (negative area), a row span at
// a time: on each row every edge bounds x on one side.
inline void FillTriangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                         const Eigen::Vector3f& c, cv::Mat* mask) {
  const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
  const int y1 =
      std::min(mask->rows - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
  const float xmin = std::min({a.x(), b.x(), c.x()}), xmax = std::max({a.x(), b.x(), c.x()});
  const Eigen::Vector3f* edges[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  for (int y = y0; y <= y1; ++y) {
    const float fy = static_cast<float>(y);
    float lo = xmin, hi = xmax;
    // Inside: (q - p) x (X - p) <= 0 for each edge p -> q, that is
    // dy (x - px) >= dx (y - py).
    for (const auto& e : edges) {
      const Eigen::Vector3f &p = *e[0], &q = *e[1];
      const float dx = q.x() - p.x(), dy = q.y() - p.y();
      const float bound = dx * (fy - p.y());
      if (dy > 0) {
        lo = std::max(lo, p.x() + bound / dy);
      } else if (dy < 0) {
        hi = std::min(hi, p.x() + bound / dy);
      } else if (bound > 0) {
        hi = lo - 1;  // a horizontal edge with the row on its outer side
      }
    }
    const int x0 = std::max(0, static_cast<int>(std::ceil(lo)));
    const int x1 = std::min(mask->cols - 1, static_cast<int>(std::floor(hi)));
    if (x0 <= x1) SetSpan(mask->ptr<uint8_t>(y) + x0, x1 - x0 + 1);
  }
}

// Every front face of `indices` over `projected`. Compiled for AVX2 and
// AVX-512 too (vector_clones.h): their rounding instructions take the
// ceilings and floors that the baseline builds from several, and the results
// are the same bits.
HANDPOSE_VECTOR_CLONES
void FillFrontFaces(const std::vector<uint32_t>& indices,
                    const std::vector<Eigen::Vector3f>& projected, cv::Mat* mask) {
  for (size_t i = 0; i + 2 < indices.size(); i += 3) {
    const Eigen::Vector3f &a = projected[indices[i]], &b = projected[indices[i + 1]],
                          &c = projected[indices[i + 2]];
    if (a.z() < 0 || b.z() < 0 || c.z() < 0) continue;  // crosses the near plane: not drawn
    if (Cross(a, b, c) >= 0) continue;                  // a back face (or edge-on)
    FillTriangle(a, b, c, mask);
  }
}

}  // namespace

void SilhouetteRasterizer::Render(const PosedMesh& mesh, const PinholeCamera& camera,
                                  cv::Mat* mask) {
  mask->create(camera.height, camera.width, CV_8UC1);
  mask->setTo(0);
  Draw(mesh, mesh.indices, camera, mask);
}

void SilhouetteRasterizer::Draw(const PosedMesh& mesh, const std::vector<uint32_t>& triangles,
                                const PinholeCamera& camera, cv::Mat* mask) {
  HANDPOSE_CHECK(mask->type() == CV_8UC1 && mask->rows == camera.height &&
                 mask->cols == camera.width);
  const Eigen::Matrix3f r = camera.camera_from_hand.linear().cast<float>();
  const Eigen::Vector3f t = camera.camera_from_hand.translation().cast<float>();
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy),
              cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  projected_.resize(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3f p = r * mesh.positions[i] + t;
    projected_[i] = p.z() > kNear
                        ? Eigen::Vector3f(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy, p.z())
                        : Eigen::Vector3f(0, 0, -1);
  }
  FillFrontFaces(triangles, projected_, mask);
}

}  // namespace handpose
