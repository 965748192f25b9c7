// One camera's renders as its lens shows them. OpenGL draws a pinhole's image;
// a camera with lens distortion (docs/rig.md) sees each pixel along a bent
// ray. So the hand is drawn through a larger pinhole canvas that covers every
// such ray, and each pixel of the camera's image is taken from where its ray
// meets the canvas. Without distortion it is the plain render. Clips (handdb
// clip, testset) and database entries (handdb build) are rendered with it, so
// that a rig's distortion is in its test material and its databases alike.
#pragma once

#include <opencv2/core.hpp>

#include "handpose/builder/offscreen_renderer.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

class LensRenderer {
 public:
  explicit LensRenderer(const PinholeCamera& camera);
  const PinholeCamera& camera() const { return camera_; }
  bool distorted() const { return !map_x_.empty(); }
  // As OffscreenRenderer's, at the camera's size, through its lens. Masks stay
  // binary (sampled bilinearly, then cut at half).
  void RenderMask(const PosedMesh& mesh, cv::Mat* mask);
  void RenderShaded(const PosedMesh& mesh, const ShadingOptions& shading, cv::Mat* bgr);

 private:
  static PinholeCamera Canvas(const PinholeCamera& camera, cv::Mat* map_x, cv::Mat* map_y);
  void Warp(const cv::Mat& drawn, cv::Mat* image) const;

  PinholeCamera camera_;
  cv::Mat map_x_, map_y_;  // CV_32FC1: where each camera pixel's ray meets the canvas
  PinholeCamera canvas_;   // the pinhole drawn (the camera itself without distortion)
  OffscreenRenderer renderer_;
  cv::Mat drawn_;
};

}  // namespace handpose
