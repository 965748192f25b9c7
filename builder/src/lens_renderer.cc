#include "handpose/builder/lens_renderer.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

PinholeCamera LensRenderer::Canvas(const PinholeCamera& camera, cv::Mat* map_x, cv::Mat* map_y) {
  const auto& d = camera.distortion;
  if (std::all_of(d.begin(), d.end(), [](double k) { return k == 0; })) return camera;
  std::vector<cv::Point2f> pixels, rays;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) pixels.emplace_back(x, y);
  }
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  // With P = K the rays come back as the pinhole's pixels.
  cv::undistortPoints(pixels, rays, k, camera.distortion, cv::noArray(), k,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-4));
  float margin = 0;
  for (const cv::Point2f& r : rays) {
    margin = std::max({margin, -r.x, -r.y, r.x - (camera.width - 1), r.y - (camera.height - 1)});
  }
  // A lens that bends rays out past twice the image is no camera's.
  if (!std::isfinite(margin) || margin > 2.0f * std::max(camera.width, camera.height)) {
    throw InputError(camera.name, "the lens distortion bends rays out of all reason");
  }
  const int pad = static_cast<int>(std::ceil(margin)) + 2;
  PinholeCamera canvas = camera;
  canvas.width += 2 * pad;
  canvas.height += 2 * pad;
  canvas.cx += pad;
  canvas.cy += pad;
  canvas.distortion = {};
  map_x->create(camera.height, camera.width, CV_32FC1);
  map_y->create(camera.height, camera.width, CV_32FC1);
  for (int y = 0, i = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x, ++i) {
      map_x->at<float>(y, x) = rays[i].x + pad;
      map_y->at<float>(y, x) = rays[i].y + pad;
    }
  }
  return canvas;
}

LensRenderer::LensRenderer(const PinholeCamera& camera)
    : camera_(camera),
      canvas_(Canvas(camera, &map_x_, &map_y_)),
      renderer_(canvas_.width, canvas_.height) {}

void LensRenderer::Warp(const cv::Mat& drawn, cv::Mat* image) const {
  cv::remap(drawn, *image, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  if (image->type() == CV_8UC1) cv::threshold(*image, *image, 127, 255, cv::THRESH_BINARY);
}

void LensRenderer::RenderMask(const PosedMesh& mesh, cv::Mat* mask) {
  if (!distorted()) return renderer_.RenderMask(mesh, camera_, mask);
  renderer_.RenderMask(mesh, canvas_, &drawn_);
  Warp(drawn_, mask);
}

void LensRenderer::RenderShaded(const PosedMesh& mesh, const ShadingOptions& shading,
                                cv::Mat* bgr) {
  if (!distorted()) return renderer_.RenderShaded(mesh, camera_, shading, bgr);
  renderer_.RenderShaded(mesh, canvas_, shading, &drawn_);
  Warp(drawn_, bgr);
}

}  // namespace handpose
