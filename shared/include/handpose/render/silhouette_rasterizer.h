// Silhouettes of the posed hand on the CPU, without OpenGL: what a fit to the
// observed masks renders many times a frame, in the core so that the matcher
// needs no GL context. It agrees with the builder's OSMesa silhouettes
// (OffscreenRenderer::RenderMask: the same projection, pixel-centre coverage
// and back faces culled), so that a fit and the database live in one world; a
// test holds it to that.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "handpose/hand/hand_model.h"
#include "handpose/rig/camera_rig.h"

namespace handpose {

class SilhouetteRasterizer {
 public:
  // 255 where a front face of the mesh covers a pixel centre, 0 elsewhere
  // (CV_8UC1 of the camera's size). `mask` is reused between calls. Returns
  // the box of the pixels set (empty: none).
  cv::Rect Render(const PosedMesh& mesh, const PinholeCamera& camera, cv::Mat* mask);
  // Sets to 255 the pixels that the front faces among `triangles` (vertex
  // indices into the mesh, three a triangle) cover, over what `mask` holds
  // (CV_8UC1 of the camera's size): drawing the mesh's triangles in parts
  // onto one mask gives Render()'s mask, bit for bit. Returns the box of the
  // pixels these triangles set (empty: none). `vertices`, when given, holds
  // every vertex the triangles use (and maybe more): only those are
  // projected, where a fit draws a finger of a mesh of thousands.
  cv::Rect Draw(const PosedMesh& mesh, const std::vector<uint32_t>& triangles,
                const PinholeCamera& camera, cv::Mat* mask,
                const std::vector<uint32_t>* vertices = nullptr);

  // Draw's working storage, reused between calls: per pixel row of a front
  // face, its row; its triangle's vertices' x and y, as planes of n floats
  // (silhouette_rasterizer.cc); the row's span of pixels, x0 to x1.
  struct Rows {
    std::vector<int> y;
    std::vector<float> values;
    std::vector<int> x0, x1;
    void Resize(size_t n);
  };
  // A front face to draw: its vertices' pixel x and y (as Rows::values holds
  // them), and its first and last pixel rows.
  struct Face {
    std::array<float, 6> vertices;
    int y0, y1;
  };

 private:
  std::vector<Eigen::Vector3f> projected_;  // per vertex: pixel x, y and depth (<= 0: behind)
  std::vector<Face> faces_;
  Rows rows_;
};

}  // namespace handpose
