// Off-screen software rendering of the posed hand through OSMesa (llvmpipe):
// silhouettes for the features, shaded colour images for looking and for test clips.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "handpose/hand/hand_model.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

struct ShadingOptions {
  cv::Vec3f skin_rgb{0.86f, 0.66f, 0.54f};
  // Per-vertex colours (RGB, the mesh's vertex order) instead of skin_rgb, e.g.
  // a sleeve over part of the forearm; empty: skin_rgb everywhere.
  std::vector<cv::Vec3f> vertex_rgb;
  cv::Vec3f background_rgb{0.0f, 0.0f, 0.0f};
  // Light direction in the camera frame (x right, y down, z forward), towards the light.
  cv::Vec3f light_direction{-0.3f, -0.5f, -1.0f};
  float ambient = 0.35f;
};

class OffscreenRenderer {
 public:
  // One OSMesa context of the given size. A renderer belongs to one thread at a time:
  // each call makes its context current on the calling thread, and releases it.
  OffscreenRenderer(int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // 255 where the mesh covers a pixel centre, 0 elsewhere (CV_8UC1).
  void RenderMask(const PosedMesh& mesh, const PinholeCamera& camera, cv::Mat* mask);
  // Shaded colour image (CV_8UC3, BGR as OpenCV expects); with `depth_m`, also
  // each pixel's distance along the optical axis (CV_32FC1, metres; 0 where
  // the mesh is not), from the depth buffer.
  void RenderShaded(const PosedMesh& mesh, const PinholeCamera& camera,
                    const ShadingOptions& shading, cv::Mat* bgr, cv::Mat* depth_m = nullptr);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void Begin(const PinholeCamera& camera);
  void ReadDepth(cv::Mat* depth_m) const;
  void End();
  int width_, height_;
  void* context_ = nullptr;  // OSMesaContext
  std::vector<uint8_t> buffer_;
};

}  // namespace handpose
