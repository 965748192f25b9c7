// The room an RGB-D test clip is recorded in (internal to the builder): a wall,
// a table, boxes and balls, and a person standing behind the operator's hand,
// as analytic shapes ray-cast per pixel; and what a Kinect v1 makes of the
// depth it sees. Every function is deterministic from its seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace handpose::internal {

// One view of the room, sensor frame (x right, y down, z forward, metres).
struct SceneView {
  cv::Mat rgb;     // CV_32FC3 linear reflectance x shading, RGB order
  cv::Mat depth;   // CV_32FC1 metres along the optical axis; 0: nothing
  cv::Mat albedo;  // CV_32FC1 infrared reflectance (what the depth sensor needs)
};

struct SceneShape {
  enum Kind { kEllipsoid, kBox } kind = kBox;
  Eigen::Vector3d centre{0, 0, 2};
  Eigen::Vector3d half{0.1, 0.1, 0.1};  // semi-axes or half extents
  cv::Vec3f rgb{0.5f, 0.5f, 0.5f};
  bool skin = false;    // the person's face and hands (skin reflects infrared well)
  bool person = false;  // part of the person, who sways
};

class RgbdScene {
 public:
  // The room for a clip: its layout and the person's skin tone from the seed.
  RgbdScene(uint64_t seed, bool person, bool objects);
  // The room at time t (the person sways) from a camera at `origin` (sensor
  // frame of the colour camera) with the colour camera's intrinsics.
  void Render(double t, const Eigen::Vector3d& origin, double fx, double fy, double cx, double cy,
              cv::Size size, const Eigen::Vector3f& light, SceneView* view) const;

 private:
  std::vector<SceneShape> shapes_;
  double wall_z_ = 4;
  cv::Vec3f wall_rgb_{0.7f, 0.7f, 0.65f};
};

// The Kinect v1's working range (metres): no depth nearer or farther.
constexpr double kKinectNearM = 0.7, kKinectFarM = 6.0;

// The Kinect v1's depth from the true depth seen by its infrared camera:
// nothing outside its range, on dark (low albedo) and oblique surfaces, and at
// half the pixels of depth edges; disparity noise and quantisation (1/8 pixel
// steps: 2.9 mm at 1 m, growing with the square of the distance). In place.
void KinectDepthModel(const cv::Mat& albedo, double fx, uint64_t seed, cv::Mat* depth);

// Depth seen from the infrared camera at `ir_origin` (colour frame) moved onto
// the colour camera's pixels (the registration OpenNI and libfreenect do), z
// buffered; pixels nothing maps to stay 0. Both cameras share the intrinsics.
cv::Mat RegisterDepth(const cv::Mat& ir_depth, const Eigen::Vector3d& ir_origin, double fx,
                      double fy, double cx, double cy);

}  // namespace handpose::internal
