// The operator's whole arm in the rig frame, for the arm pose of paper section
// 3.4: where the hand model stands (its hand frame, whose forearm runs along -Y
// to the elbow) and the upper arm from the elbow towards the shoulder. The
// builder renders clips of a moving arm from it, with the wrist, elbow and
// shoulder known; the matcher estimates the same joints (arm_pose.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "handpose/hand/hand_model.h"

namespace handpose {

struct ArmPlacement {
  // The hand frame in the rig frame: the wrist joint is at its origin and the
  // forearm runs from there along its -Y axis.
  Eigen::Isometry3d rig_from_hand = Eigen::Isometry3d::Identity();
  Eigen::Vector3d upper_arm_direction{0, -1, 0};  // unit, elbow -> shoulder, rig frame
  double upper_arm_length = 0.30;                 // elbow to shoulder, metres (unscaled)
};

// The arm's joints in the rig frame, metres, for a hand of `shape` (its scale
// applies to the forearm and the upper arm alike).
struct ArmJoints {
  Eigen::Vector3d wrist, elbow, shoulder;
  Eigen::Vector3d wrist_vector;  // unit, wrist -> elbow (the forearm's direction)
  Eigen::Vector3d elbow_vector;  // unit, elbow -> shoulder (the upper arm's)
};
ArmJoints ArmJointsOf(const ArmPlacement& arm, const HandShape& shape);

// Moves a posed hand and forearm (hand frame) into the rig frame and adds the
// upper arm: a tube from the elbow (a ball there closes the bend) that runs on
// 40 cm past the shoulder, standing in for the shoulder and body so that the
// arm leaves the image as a real one does. The added vertices come last, after
// mesh->hand_index_count and the forearm's.
void PlaceArm(const ArmPlacement& arm, const HandShape& shape, PosedMesh* mesh);

// The rotation that turns the hand frame's -Y (the forearm) onto `forearm`
// (unit, wrist -> elbow) along the shortest arc: the hand's placement from a
// measured forearm, without turning it about its own axis.
Eigen::Quaterniond ForearmSwing(const Eigen::Vector3d& forearm);

}  // namespace handpose
