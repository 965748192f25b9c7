// The RGB-D hand sensor of Gil et al. 2014 (sections 2-3): from a colour frame
// and its registered depth to every hand in view, each with its fingertips and
// palm centre in 3D (sensor frame, metres) and in the image. The steps: the
// band-pass on depth as the cloud is made, a voxel grid (PCL's VoxelGrid), skin
// (skin_classifier.h), Euclidean clustering (euclidean_clusters.h: PCL's
// EuclideanClusterExtraction's clusters, by a hash grid rather than its k-d
// tree, which cost 3-6 us a point), per cluster the 2-D convex hull (PCL's
// ConvexHull) as the hand descriptor with the paper's vertex-count and
// semantic rules, and tracking of the hands and fingertips from frame to frame.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "handpose/hand/fingers.h"
#include "handpose/hand/hand_model.h"
#include "handpose/rgbd/rgbd_sequence.h"
#include "handpose/rgbd/skin_classifier.h"

namespace handpose {

struct HandSensorOptions {
  double near_m = 0.7, far_m = 2.0;  // the workspace band-pass (the sensor's 0.7 m and up)
  double voxel_m = 0.003;            // the paper's 3 mm sampling
  // Skin points nearer than this are one cluster: a few voxels, so that a
  // finger stays joined to its palm through the sensor's holes.
  double cluster_tolerance_m = 0.009;
  int min_cluster_points = 150;
  // Hull vertices nearer than this (3-D) are one: a rounded fingertip or a
  // ragged edge gives several (the paper's "false vertices").
  double merge_m = 0.014;
  // The paper's rule on the merged hull: more than 7 and fewer than 15 vertices.
  int min_vertices = 7, max_vertices = 15;
  // A fingertip: a hull vertex at least this many palm radii from the palm
  // centre, whose finger is at most finger_width_m wide just below the tip.
  double tip_palm_radii = 1.2;
  double finger_width_m = 0.032;
  double max_reach_m = 0.15;     // no fingertip is farther from its palm centre
  double curl_height_m = 0.020;  // a curled finger's tip stands this far out of the palm
  SkinMode skin = SkinMode::kAdaptive;
  Handedness hand = Handedness::kRight;  // the operator's (labels thumb and little finger)
  int forget_after_frames = 30;          // lost this long: the skin model starts again
  // While hands are tracked only their surroundings are searched; the whole
  // frame (for new hands) every this many frames.
  int full_search_every = 15;
  void Check() const;  // throws InputError
};

struct SensedPoint {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // sensor frame, metres
  Eigen::Vector2d px = Eigen::Vector2d::Zero();   // colour image, pixels
};

struct SensedHand {
  int track = 0;                                             // the same hand keeps its number
  SensedPoint palm;                                          // the palm centre on its surface
  double palm_radius_m = 0;                                  // the largest circle in the palm
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();        // the palm's, towards the sensor
  std::array<std::optional<SensedPoint>, kNumFingers> tips;  // Finger order; empty: not found
  int hull_vertices = 0;                                     // after merging
  int points = 0;                                            // in the cluster
  double confidence = 0;                                     // [0, 1]: found tips, tracked
  // Tracking's memory: where each fingertip was last seen, relative to the palm.
  std::array<std::optional<Eigen::Vector3d>, kNumFingers> last_seen;
  int found_tips() const;
};

struct SensorTimings {  // milliseconds, this frame
  double cloud = 0, filter = 0, skin = 0, cluster = 0, describe = 0, total = 0;
};

class HandSensor {
 public:
  HandSensor(const HandSensorOptions& options, const RgbdIntrinsics& intrinsics);
  // Every hand in the frame, the tracked ones first.
  std::vector<SensedHand> Process(const RgbdFrame& frame);
  const SensorTimings& timings() const { return timings_; }
  const SkinClassifier& skin() const { return skin_; }

 private:
  struct Impl;
  struct Window {  // where this frame is searched
    cv::Rect box;
    double near_m, far_m;
  };
  Window SearchWindow(cv::Size size);
  std::vector<SensedHand> Track(std::vector<SensedHand> hands);
  HandSensorOptions o_;
  RgbdIntrinsics k_;
  SkinClassifier skin_;
  SensorTimings timings_;
  // Hands lost for at most this many frames keep their tracks and labels.
  static constexpr int kKeepTracks = 10;
  std::vector<SensedHand> previous_;
  int next_track_ = 0;
  int lost_frames_ = 0;
  int frames_since_search_ = 0;
};

}  // namespace handpose
