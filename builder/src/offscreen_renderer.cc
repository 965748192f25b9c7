#include "handpose/builder/offscreen_renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdlib>

#include "handpose/core/error.h"

namespace handpose {
namespace {
// The clipping planes: the hand is always within them.
constexpr double kNearM = 0.05, kFarM = 10.0;
}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height)
    : width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {
  // llvmpipe otherwise starts its own rasteriser threads for every context, which
  // then fight the builder's worker threads: rendering single-threaded per context
  // and parallel across contexts is faster. Must be set before the first context.
  setenv("LP_NUM_THREADS", "0", 0);
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (context_ == nullptr)
    throw EnvironmentError("OSMesa", "cannot create an off-screen GL context");
}

OffscreenRenderer::~OffscreenRenderer() {
  if (context_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OffscreenRenderer::Begin(const PinholeCamera& c) {
  HANDPOSE_CHECK(c.width == width_ && c.height == height_);
  const bool ok = OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(),
                                    GL_UNSIGNED_BYTE, width_, height_);
  if (!ok) throw EnvironmentError("OSMesa", "cannot make the off-screen GL context current");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the image
  glViewport(0, 0, width_, height_);

  // Projection from the pinhole intrinsics (pixel centres at integer coordinates),
  // for the OpenGL eye frame (x right, y up, z backwards).
  const double n = kNearM, f = kFarM;
  const double w = width_, h = height_;
  const GLdouble projection[16] = {2 * c.fx / w,
                                   0,
                                   0,
                                   0,  // column 0
                                   0,
                                   2 * c.fy / h,
                                   0,
                                   0,  // column 1
                                   1 - 2 * (c.cx + 0.5) / w,
                                   2 * (c.cy + 0.5) / h - 1,
                                   -(f + n) / (f - n),
                                   -1,  // column 2
                                   0,
                                   0,
                                   -2 * f * n / (f - n),
                                   0};  // column 3
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection);
  // Model-view: hand frame -> OpenCV camera frame -> OpenGL eye frame (flip y, z).
  Eigen::Matrix4d mv = c.camera_from_hand.matrix();
  mv.row(1) *= -1;
  mv.row(2) *= -1;
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(mv.data());  // Eigen is column-major, as OpenGL expects
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
}

void OffscreenRenderer::RenderMask(const PosedMesh& mesh, const PinholeCamera& camera,
                                   cv::Mat* mask) {
  Begin(camera);
  glDisable(GL_DEPTH_TEST);  // a silhouette needs no depth
  glDisable(GL_LIGHTING);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glColor3f(1, 1, 1);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), mesh.positions.data());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indices.size()), GL_UNSIGNED_INT,
                 mesh.indices.data());
  glDisableClientState(GL_VERTEX_ARRAY);
  glFinish();
  const cv::Mat rgba(height_, width_, CV_8UC4, buffer_.data());
  mask->create(height_, width_, CV_8UC1);
  cv::extractChannel(rgba, *mask, 0);
  End();
}

void OffscreenRenderer::RenderShaded(const PosedMesh& mesh, const PinholeCamera& camera,
                                     const ShadingOptions& s, cv::Mat* bgr, cv::Mat* depth_m) {
  Begin(camera);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearColor(s.background_rgb[0], s.background_rgb[1], s.background_rgb[2], 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  // The light is fixed to the camera: set its direction with an identity model-view.
  glPushMatrix();
  glLoadIdentity();
  const GLfloat light[4] = {s.light_direction[0], -s.light_direction[1], -s.light_direction[2], 0};
  glLightfv(GL_LIGHT0, GL_POSITION, light);
  glPopMatrix();
  const GLfloat white[4] = {1, 1, 1, 1};
  const GLfloat ambient[4] = {s.ambient, s.ambient, s.ambient, 1};
  glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  const GLfloat skin[4] = {s.skin_rgb[0], s.skin_rgb[1], s.skin_rgb[2], 1};
  glMaterialfv(GL_FRONT, GL_AMBIENT_AND_DIFFUSE, skin);
  const bool per_vertex = s.vertex_rgb.size() == mesh.positions.size();
  if (per_vertex) {
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE);
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(3, GL_FLOAT, sizeof(cv::Vec3f), s.vertex_rgb.data());
  }
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), mesh.positions.data());
  glNormalPointer(GL_FLOAT, sizeof(Eigen::Vector3f), mesh.normals.data());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indices.size()), GL_UNSIGNED_INT,
                 mesh.indices.data());
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  if (per_vertex) {
    glDisableClientState(GL_COLOR_ARRAY);
    glDisable(GL_COLOR_MATERIAL);
  }
  glDisable(GL_LIGHTING);
  glFinish();
  const cv::Mat rgba(height_, width_, CV_8UC4, buffer_.data());
  cv::cvtColor(rgba, *bgr, cv::COLOR_RGBA2BGR);
  if (depth_m != nullptr) ReadDepth(depth_m);
  End();
}

void OffscreenRenderer::ReadDepth(cv::Mat* depth_m) const {
  GLint w = 0, h = 0, bytes = 0;
  void* buffer = nullptr;
  if (!OSMesaGetDepthBuffer(static_cast<OSMesaContext>(context_), &w, &h, &bytes, &buffer) ||
      w != width_ || h != height_ || (bytes != 2 && bytes != 4))
    throw EnvironmentError("OSMesa", "the depth buffer cannot be read");
  // Window depth in [0, 1] back to the eye's z, for Begin()'s near and far planes.
  const double n = kNearM, f = kFarM;
  // The cleared value (far, 1.0) is the buffer's largest: 2^16 - 1, or 2^24 - 1
  // or 2^32 - 1 in 4 bytes depending on the driver.
  double scale = 0;
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i) {
    scale = std::max(scale, bytes == 2 ? double(static_cast<const uint16_t*>(buffer)[i])
                                       : double(static_cast<const uint32_t*>(buffer)[i]));
  }
  depth_m->create(height_, width_, CV_32FC1);
  for (int y = 0; y < height_; ++y) {
    // The depth buffer's row 0 is the bottom of the image.
    const int row = height_ - 1 - y;
    float* out = depth_m->ptr<float>(y);
    for (int x = 0; x < width_; ++x) {
      const size_t i = static_cast<size_t>(row) * width_ + x;
      const double d = bytes == 2 ? static_cast<const uint16_t*>(buffer)[i] / scale
                                  : static_cast<const uint32_t*>(buffer)[i] / scale;
      if (d >= 1.0) {
        out[x] = 0;
        continue;
      }
      const double ndc = 2 * d - 1;
      out[x] = static_cast<float>(2 * f * n / (f + n - ndc * (f - n)));
    }
  }
}

void OffscreenRenderer::End() {
  // Unbind, so that the context is current nowhere between calls: a renderer may
  // then be destroyed on any thread (Mesa keeps the current context per thread,
  // and would otherwise touch a destroyed one at the thread's next MakeCurrent).
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
}

}  // namespace handpose
