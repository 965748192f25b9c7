// The two-camera rig: pinhole cameras placed around the hand, as data (a YAML file,
// models/rigs/default.yaml; docs/rig.md) that is saved into every database built
// with it. `handmatch calibrate` measures one.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

namespace handpose {

struct PinholeCamera {
  std::string name;
  int width = 320;
  int height = 240;
  double fx = 600, fy = 600, cx = 159.5, cy = 119.5;
  // Lens distortion, OpenCV's order and model: k1, k2, p1, p2, k3 (radial and
  // tangential, on normalised coordinates). All zero: an ideal pinhole.
  std::array<double, 5> distortion{};
  // Hand frame -> camera frame, OpenCV convention: x right, y down, z forward.
  Eigen::Isometry3d camera_from_hand = Eigen::Isometry3d::Identity();

  // Pixel coordinates of a point in the hand frame (it must be in front), as
  // the ideal pinhole sees it (without the distortion).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_hand) const;
  // Camera pose from a position, a point looked at and an up direction (hand frame).
  static Eigen::Isometry3d LookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target,
                                  const Eigen::Vector3d& up);
};

// The camera at another resolution: `scale` times its width and height (0.5:
// a quarter of the pixels), the same view and lens.
PinholeCamera Scaled(const PinholeCamera& camera, double scale);

struct CameraRig {
  static constexpr int kNumCameras = 2;
  std::array<PinholeCamera, kNumCameras> cameras;

  // Throws InputError naming `source` on a malformed or inconsistent rig.
  static CameraRig Parse(const std::string& yaml_text, const std::string& source);
  static CameraRig Load(const std::string& path);
  // Canonical YAML (the Parse() format with position/look-at expanded into
  // explicit rotation and translation), as stored in databases.
  std::string ToYaml() const;
};

}  // namespace handpose
