// The arm pose of paper section 3.4, from the two calibrated cameras' masks:
//  1. per camera, the arm's centre line as the locus of the inscribed circles'
//     centres, with their radii (the bone radius): traced from where the arm
//     enters the image towards the hand, one cross-section a pixel;
//  2. the points of camera 1's line (the reference) matched along their
//     epipolar lines to camera 0's, in order, and triangulated;
//  3. the wrist where the arm's cross-section (the product of the two
//     cameras' radii, in metres) is smallest, searching from the arm's entry
//     towards the hand until it has not fallen for a given distance; the
//     wrist joint lies a little beyond that narrowest section, towards the
//     hand (ArmOptions::wrist_offset);
//  4. the forearm's direction (the wrist vector) as the principal axis of the
//     3D points within the forearm's length, the elbow at the forearm length
//     given in advance along it, and the upper arm's direction (the elbow
//     vector) the same way from the points beyond the elbow.
// The frames must be undistorted (CameraStereoSource does it with the rig),
// so the centre lines are in the ideal pinhole images of the rig's cameras.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "handpose/rig/camera_rig.h"

namespace handpose {

struct ArmOptions {
  double forearm_length = 0.25;  // wrist to elbow, metres: the operator's, measured in advance
  // From the arm's narrowest section to the wrist joint, towards the hand, as
  // a share of forearm_length: 0.11 puts the model hand's wrist joint right
  // (measured on the tuning clip, seed 3: 2.7 cm of its 25 cm forearm); 0 is
  // the paper's rule, the wrist at the narrowest section itself.
  double wrist_offset = 0.11;
  double wrist_stop = 0.04;      // the wrist search ends this far (metres) past the least section
  double smoothing = 0.01;       // cross-sections averaged over +/- this along the arm, metres
  double upper_arm_span = 0.15;  // the elbow vector from this much of the upper arm, metres
  void Check() const;            // throws InputError
};

// One camera's centre line: inscribed circles from the arm's entry inwards.
struct CentreLine {
  std::vector<Eigen::Vector2d> centres;  // pixels
  std::vector<double> radii;             // pixels
};

// Traces the centre line of the largest component of `mask` (CV_8UC1, 255 =
// foreground) from where it crosses the image border; empty when no
// component touches the border.
CentreLine TraceCentreLine(const cv::Mat& mask);

struct ArmEstimate {
  bool found = false;
  std::string note;  // why not, when !found
  // Rig frame, metres; vectors unit.
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist_vector = Eigen::Vector3d::Zero();  // wrist -> elbow
  std::optional<Eigen::Vector3d> elbow_vector;  // elbow -> shoulder, when the upper arm is seen
  // 0..1: the share of camera 1's centre line up to the wrist that found its
  // match in camera 0, times how straight the forearm's points lie
  // (exp(-rms distance from their axis / 1 cm)).
  double confidence = 0;
  int points = 0;  // triangulated centre-line points
};

class ArmEstimator {
 public:
  // `cameras`: the calibrated rig (handmatch calibrate); the frames may be
  // smaller than it was calibrated at (`frame_size`, the same aspect).
  ArmEstimator(const CameraRig& cameras, cv::Size frame_size, const ArmOptions& options);
  ArmEstimate Estimate(const std::array<cv::Mat, 2>& masks) const;

 private:
  struct Section {          // one triangulated cross-section
    Eigen::Vector3d point;  // rig frame
    double area;            // the product of the two radii, square metres
    double arc;             // metres along the 3D centre line from its first point
    int reference;          // the centre of camera 1's line it was matched from
  };
  std::vector<Section> Triangulate(const std::array<CentreLine, 2>& lines) const;

  std::array<PinholeCamera, 2> cameras_;  // at the frame size
  // Per camera, its centre and pixel -> ray direction, rig frame.
  std::array<Eigen::Vector3d, 2> centre_;
  std::array<Eigen::Matrix3d, 2> ray_from_pixel_;
  Eigen::Matrix3d fundamental_;  // camera 1 pixel -> epipolar line in camera 0
  ArmOptions options_;
};

}  // namespace handpose
